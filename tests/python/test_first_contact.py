"""What a new user of the module meets first (issue 31): the version, a missing file, reprs,
slicing, phases, and import_bvh keying files as `mocapdb import` does."""

import os
import subprocess

import numpy as np
import pytest

import mocapdb
from bvh_text import chain_bvh


def test_version_is_the_commands():
    command = subprocess.run([os.environ["MOCAPDB_BIN"], "--version"], capture_output=True,
                             text=True, check=True)
    assert command.stdout == f"mocapdb {mocapdb.__version__}\n"


def test_a_missing_file_is_file_not_found_and_a_mocapdb_error(tmp_path):
    for call in (lambda: mocapdb.open(tmp_path / "absent.mocap"),
                 lambda: mocapdb.read_bvh(tmp_path / "absent.bvh")):
        with pytest.raises(FileNotFoundError) as error:
            call()
        assert isinstance(error.value, mocapdb.Error)
        assert error.value.filename.startswith(str(tmp_path / "absent"))
    with mocapdb.open(tmp_path / "db.mocap", writable=True) as db:
        with pytest.raises(mocapdb.FileNotFoundError):
            mocapdb.import_bvh(db, tmp_path / "absent.bvh")


def test_reports_print_what_they_found(tmp_path, corpus, corpus_keys):
    db = mocapdb.open(tmp_path / "db.mocap", writable=True)
    mocapdb.import_bvh(db, corpus)
    mocapdb.annotate(db, corpus)
    report = db.select(corpus_keys[0], "Dribble=ForwardD")
    choice = report.choices[0]
    assert repr(report).startswith(f"<mocapdb.SelectionReport '{choice.key}' "
                                   f"{choice.start_frame}:{choice.end_frame} distance ")
    assert f"of {report.iterations} compared" in repr(report)
    matches = db.match(after=(corpus_keys[0], 60), k=2)
    assert repr(matches).startswith(f"<mocapdb.MatchResult 2 matches, best '{matches[0].key}'@")


def test_select_defaults_to_best_without_a_threshold_and_first_with_one(db, corpus_keys):
    query = "Dribble=ForwardD"
    best = db.select(corpus_keys[0], query, pick="best").choices[0]
    assert db.select(corpus_keys[0], query).choices[0].distance == best.distance
    huge = db.select(corpus_keys[0], query, threshold=1e9)
    assert huge.choices[0].iteration == 1 and huge.iterations == 1


def test_a_slice_is_a_view_where_the_layout_allows(db):
    motion = db["chain"]
    assert motion.rotations_is_view
    part = motion[10:20]
    assert (part.start_frame, part.end_frame, len(part)) == (10, 20, 10)
    assert np.shares_memory(part.rotations, motion.rotations)
    np.testing.assert_array_equal(part.rotations, motion.rotations[10:20])
    np.testing.assert_array_equal(part.root, motion.root[10:20])
    np.testing.assert_array_equal(motion[-5:].joint_rotations(2), motion.joint_rotations(2)[-5:])
    assert repr(part) == "<mocapdb.MotionSlice 'chain' frames 10:20>"
    assert part.read().frame_count == 10


def test_a_slice_of_a_copied_layout_copies_only_its_frames(db, corpus_keys):
    motion = db[corpus_keys[0]]
    assert not motion.rotations_is_view
    np.testing.assert_array_equal(motion[5:8].rotations, motion.rotations[5:8])
    assert not motion[5:8].rotations.flags.writeable


def test_channels_and_phases_are_the_phase_index(db, corpus_keys):
    channels = db.channels()
    listed = subprocess.run([os.environ["MOCAPDB_BIN"], "phases", str(db.path)],
                            capture_output=True, text=True, check=True).stdout
    first = listed.splitlines()[0]
    name, _, values = first.partition(":")
    assert channels[name] == {value: int(count) for value, count in
                              zip(values.split()[::2], values.split()[1::2])}
    phases = db.phases(corpus_keys[0])
    assert phases == sorted(phases, key=lambda p: (p[2], p[0], p[1], p[3]))
    hits = db.query(f"Dribble=ForwardD & key={corpus_keys[0]}")
    forward = [p for p in phases if p[:2] == ("Dribble", "ForwardD")]
    assert [(p[2], p[3]) for p in forward] == [(h.start_ms, h.end_ms) for h in hits]
    with pytest.raises(mocapdb.NotFoundError, match="no phases for motion key 'chain'"):
        db.phases("chain")


def test_import_keys_files_as_the_command_does(tmp_path):
    tree = tmp_path / "tree"
    (tree / "s01").mkdir(parents=True)
    (tree / "s02").mkdir()
    (tree / "s01" / "walk.bvh").write_text(chain_bvh(3, 20))
    (tree / "s02" / "walk.bvh").write_text(chain_bvh(3, 30, seed=2))
    with mocapdb.open(tmp_path / "db.mocap", writable=True) as db:
        keys = mocapdb.import_bvh(db, tree, features=False)
        assert keys == ["s01/walk", "s02/walk"]
        assert db["s02/walk"].frame_count == 30
        # Named directly, both are "walk": an error naming both files, nothing written.
        with pytest.raises(mocapdb.InvalidArgumentError) as error:
            mocapdb.import_bvh(db, [tree / "s01" / "walk.bvh", tree / "s02" / "walk.bvh"],
                               replace=True, features=False)
        assert "s01/walk.bvh" in str(error.value) and "s02/walk.bvh" in str(error.value)
        db.refresh()
        assert sorted(db.keys()) == ["s01/walk", "s02/walk"]
        with pytest.raises(mocapdb.InvalidArgumentError, match="s02/walk.bvh.*s01/walk.bvh"):
            mocapdb.import_bvh(db, tree, key_from="stem", features=False)
        assert mocapdb.import_bvh(db, tree, key_prefix="x/", features=False) == \
            ["x/s01/walk", "x/s02/walk"]


def test_reader_warnings_are_raised_and_stored(tmp_path):
    short = tmp_path / "short.bvh"
    text = chain_bvh(3, 20).replace("Frames: 20", "Frames: 25")
    short.write_text(text)
    db_path = tmp_path / "db.mocap"
    with mocapdb.open(db_path, writable=True) as db:
        with pytest.warns(UserWarning, match="short.bvh"):
            mocapdb.import_bvh(db, short, features=False)
    info = subprocess.run([os.environ["MOCAPDB_BIN"], "info", str(db_path), "short"],
                          capture_output=True, text=True, check=True).stdout
    assert "warnings: 1\n" in info
