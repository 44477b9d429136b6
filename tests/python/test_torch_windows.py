"""mocapdb.torch.WindowDataset, one process: what a window holds (the motion's own frames, for
every field), which windows there are (stride, PhaseQuery hits), the errors naming the source,
and which tensors view the map. Skipped where torch is not installed (python3-torch)."""

import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch")

import mocapdb  # noqa: E402
from mocapdb.torch import WindowDataset, collate  # noqa: E402

QUERY = "Dribble=ForwardD"
NO_HITS = "Action=Walk & Action=Crossover"  # valid, but the corpus never does both at once


@pytest.fixture(scope="module")
def feature_db(tmp_path_factory, corpus) -> str:
    """The generated corpus (one skeleton, features stored), annotated."""
    path = tmp_path_factory.mktemp("windows") / "corpus.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, corpus)
        mocapdb.annotate(db, corpus)
    return str(path)


@pytest.fixture(scope="module")
def chain_db(tmp_path_factory, chain_file) -> str:
    """The motion in which every joint moves: its rotations are one view of the map."""
    path = tmp_path_factory.mktemp("chain") / "chain.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, chain_file, features=False)
    return str(path)


def expected_starts(frames, window, stride, first=0):
    return list(range(first, first + frames - window + 1, stride))


def test_every_field_of_every_window_equals_the_motions_frames(feature_db, corpus):
    dataset = WindowDataset(feature_db, window=24, stride=37, fields=list(mocapdb.torch.FIELDS))
    with mocapdb.open(feature_db) as db:
        # Rotations and root as the BVH reader gives them (uncompressed, so bit-identical).
        parsed = {key: mocapdb.read_bvh(corpus / f"{key}.bvh") for key in db.keys()}
        whole = {key: (parsed[key].rotations, parsed[key].root, db[key].positions(),
                       db.features(key)) for key in db.keys()}
        for index in range(len(dataset)):
            window = dataset[index]
            key = dataset.keys[int(window["motion"])]
            start = int(window["start"])
            assert dataset.location(index) == (key, start)
            frames = slice(start, start + 24)
            rotations, root, positions, features = whole[key]
            np.testing.assert_array_equal(window["rotations"].numpy(), rotations[frames])
            np.testing.assert_array_equal(window["root"].numpy(), root[frames])
            np.testing.assert_array_equal(window["positions"].numpy(), positions[frames])
            np.testing.assert_array_equal(window["features"].numpy(), features[frames])
            assert window["rotations"].shape == (24, db[key].joint_count, 4)
    assert not np.isnan(whole[key][3]).all(), "the corpus stores features"


def test_windows_start_every_stride_frames_and_end_inside_the_motion(feature_db):
    with mocapdb.open(feature_db) as db:
        frames = {key: db[key].frame_count for key in db.keys()}
    for window, stride in ((24, 37), (16, 1), (50, 50), (300, 7), (299, 1)):
        dataset = WindowDataset(feature_db, window=window, stride=stride, fields="root")
        expected = [(key, start) for key in sorted(frames)
                    for start in expected_starts(frames[key], window, stride)]
        assert [dataset.location(i) for i in range(len(dataset))] == expected
        assert len(dataset) == len(expected) > 0
    assert set(frames.values()) == {300}, "the corpus fixture's motions are 300 frames"


def test_query_windows_are_the_windows_of_each_hit(feature_db):
    with mocapdb.open(feature_db) as db:
        hits = db.query(QUERY)
    window, stride = 70, 4
    expected = [(hit.key, start) for hit in hits
                for start in expected_starts(hit.end_frame - hit.start_frame, window, stride,
                                             hit.start_frame)]
    dataset = WindowDataset(feature_db, window=window, stride=stride, query=QUERY)
    assert [dataset.location(i) for i in range(len(dataset))] == expected
    assert 0 < len(dataset) < len(WindowDataset(feature_db, window=window, stride=stride))
    assert any(hit.end_frame - hit.start_frame < window for hit in hits), \
        "some hit is too short for a window, so filtering is exercised"


def test_errors_name_the_source(feature_db, tmp_path):
    with pytest.raises(ValueError, match=f"{feature_db}: window of 301 frames is longer than "
                       "every motion of 4 .the longest has 300 frames."):
        WindowDataset(feature_db, window=301)
    with pytest.raises(ValueError, match=f"{feature_db}: fields .'rotations', 'speed'.: "
                       "choose one or more of rotations, root, positions, features"):
        WindowDataset(feature_db, window=8, fields=("rotations", "speed"))
    with pytest.raises(ValueError, match=f"{feature_db}: fields"):
        WindowDataset(feature_db, window=8, fields=())
    with pytest.raises(mocapdb.InvalidArgumentError, match=f"{feature_db}: query 'Dribble=': "):
        WindowDataset(feature_db, window=8, query="Dribble=")
    with pytest.raises(ValueError, match=f"{feature_db}: no windows: query '{NO_HITS}' has no "
                       "hits"):
        WindowDataset(feature_db, window=8, query=NO_HITS)
    with pytest.raises(ValueError, match=f"{feature_db}: window of 300 frames is longer than "
                       "every hit of the .* of query 'Dribble=ForwardD'"):
        WindowDataset(feature_db, window=300, query=QUERY)
    for name, value in (("window", 0), ("window", 2.5), ("stride", -1), ("stride", True)):
        with pytest.raises(ValueError, match=f"{feature_db}: {name} {value!r}: expected a whole"):
            WindowDataset(feature_db, **{"window": 8, name: value})
    missing = tmp_path / "missing.mocap"
    with pytest.raises(FileNotFoundError, match=str(missing)):
        WindowDataset(missing, window=8)
    dataset = WindowDataset(feature_db, window=8)
    with pytest.raises(IndexError, match=f"{feature_db}: window {len(dataset)} of {len(dataset)}"):
        dataset[len(dataset)]


def test_features_of_a_motion_without_them_name_source_and_window(chain_db):
    dataset = WindowDataset(chain_db, window=8, fields="features")
    for read in (lambda: dataset[0], lambda: dataset.__getitems__([0, 1])):
        with pytest.raises(mocapdb.NotFoundError,
                           match=f"{chain_db}: window 0 .chain frames 0 to 7."):
            read()


def mapped_file(address: int) -> str:
    """The file mapped at `address` in this process ('' when the memory is not a file's)."""
    for line in pathlib.Path("/proc/self/maps").read_text().splitlines():
        fields = line.split(maxsplit=5)
        low, high = (int(bound, 16) for bound in fields[0].split("-"))
        if low <= address < high:
            return fields[5] if len(fields) == 6 else ""
    return ""


def test_a_window_of_a_viewable_motion_is_the_mapped_bytes(chain_db, chain_file):
    dataset = WindowDataset(chain_db, window=64, stride=100, fields=("rotations", "root"),
                            views=True)
    motion = dataset.database["chain"]
    assert motion.rotations_is_view
    window = dataset[3]
    assert int(window["start"]) == 300
    parsed = mocapdb.read_bvh(chain_file)
    for field, view, frames in (("rotations", motion.rotations, parsed.rotations),
                                ("root", motion.root, parsed.root)):
        address = window[field].data_ptr()
        assert address == view[300:364].__array_interface__["data"][0]
        assert mapped_file(address) == chain_db, field
        np.testing.assert_array_equal(window[field].numpy(), frames[300:364])


def test_an_item_is_the_callers_to_write_unless_views_are_asked_for(chain_db):
    # Written in a child interpreter: writing a tensor over the read-only map kills the process.
    script = (
        "import sys, mocapdb.torch as t\n"
        "item = t.WindowDataset(sys.argv[1], window=64, stride=100, fields=('rotations', "
        "'root'))[3]\n"
        "item['rotations'] += 1.0\n"
        "item['root'] += 1.0\n"
        "print(float(item['rotations'][0, 0, 0]))\n")
    child = subprocess.run([sys.executable, "-c", script, chain_db], capture_output=True,
                           text=True, env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)),
                           timeout=120)
    assert child.returncode == 0, child.stderr
    parsed = WindowDataset(chain_db, window=64, stride=100, fields=("rotations",))[3]
    assert float(child.stdout) == pytest.approx(float(parsed["rotations"][0, 0, 0]) + 1.0)
    # The database still holds what it held.
    with mocapdb.open(chain_db) as db:
        np.testing.assert_array_equal(parsed["rotations"].numpy(), db["chain"].rotations[300:364])


def test_a_batch_is_one_new_writable_copy(chain_db, feature_db):
    for source in (chain_db, feature_db):
        dataset = WindowDataset(source, window=32, stride=50, fields=("rotations", "root"))
        windows = [dataset[i] for i in range(3)]
        batch = collate(windows)
        for field in ("rotations", "root", "motion", "start"):
            np.testing.assert_array_equal(batch[field].numpy(),
                                          np.stack([np.asarray(w[field]) for w in windows]))
        assert mapped_file(batch["rotations"].data_ptr()) != source
        batch["rotations"] += 1.0  # the batch is the caller's: writing it is safe


def test_a_batched_read_gives_the_same_windows_as_rows_of_one_batch(chain_db, feature_db):
    for source in (chain_db, feature_db):
        fields = mocapdb.torch.FIELDS if source == feature_db else ("rotations", "root")
        dataset = WindowDataset(source, window=32, stride=20, fields=fields)
        indices = [len(dataset) - 1, 0, 5, 2]
        rows = dataset.__getitems__(indices)
        singles = [dataset[i] for i in indices]
        for row, single in zip(rows, singles):
            assert (row["motion"], row["start"]) == (single["motion"], single["start"])
            for field in fields:
                np.testing.assert_array_equal(row[field].numpy(), single[field].numpy())
        batch = collate(rows)
        for field in fields:
            assert batch[field].data_ptr() == rows[0][field].data_ptr(), "handed on, no copy"
            np.testing.assert_array_equal(batch[field].numpy(), collate(singles)[field].numpy())
        shuffled = collate(rows[::-1])
        assert shuffled["rotations"].data_ptr() != rows[0]["rotations"].data_ptr()
        np.testing.assert_array_equal(shuffled["rotations"].numpy(),
                                      batch["rotations"].numpy()[::-1])


def test_a_batched_read_of_viewed_and_copied_windows_of_one_skeleton(tmp_path, chain_file):
    path = tmp_path / "two_layouts.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, chain_file, features=False, key_prefix="full/")
        mocapdb.import_bvh(db, chain_file, features=False, layout="frame:64", key_prefix="p64/")
        assert db["full/chain"].rotations_is_view and not db["p64/chain"].rotations_is_view
    dataset = WindowDataset(path, window=40, stride=100, fields=("rotations", "root"))
    indices = list(range(0, len(dataset), 2))
    assert {dataset.location(i)[0] for i in indices} == {"full/chain", "p64/chain"}
    batch = collate(dataset.__getitems__(indices))
    expected = collate([dataset[i] for i in indices])
    for field in ("rotations", "root", "motion", "start"):
        np.testing.assert_array_equal(batch[field].numpy(), expected[field].numpy())


def test_collate_refuses_windows_of_two_skeletons(tmp_path, corpus, chain_file):
    path = tmp_path / "mixed.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, [sorted(corpus.glob("*.bvh"))[0], chain_file], features=False)
    dataset = WindowDataset(path, window=100, stride=1000)
    assert len(dataset) == 2
    with pytest.raises(ValueError, match=r"collate: rotations of window 1 \(motion 1\) has shape "
                       r"\(100, 31, 4\), of window 0 \(motion 0\) \(100, 8, 4\)"):
        collate([dataset[0], dataset[1]])
    with pytest.raises(ValueError, match=r"collate: rotations of window 1 \(motion 1\)"):
        collate(dataset.__getitems__([0, 1]))
