"""Motion files out and world positions from Python (spec/interchange.md): motion.positions,
motion.export / mocapdb.write, mocapdb.read, and the BVH -> npz -> numpy round trip."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import mocapdb
from conftest import _cli, shared_data


def geodesic(a, b):
    """Angle in radians between unit quaternions (w, x, y, z), q and -q equal: 2 atan2(|vec r|,
    |w r|) with r = a conj(b), in float64 (arccos of a dot product loses 1e-4 rad near 1)."""
    a, b = a.astype(np.float64), b.astype(np.float64)
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    rw = aw * bw + ax * bx + ay * by + az * bz
    rx = -aw * bx + ax * bw - ay * bz + az * by
    ry = -aw * by + ax * bz + ay * bw - az * bx
    rz = -aw * bz - ax * by + ay * bx + az * bw
    return 2 * np.arctan2(np.sqrt(rx * rx + ry * ry + rz * rz), np.abs(rw))


def validate_gltf(path):
    """The Khronos glTF Validator (tests/interchange/gltf_validate.js): no error, no warning;
    skips the calling test when node or the validator is absent."""
    script = pathlib.Path(os.environ.get("MOCAPDB_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
    script = script / "tests" / "interchange" / "gltf_validate.js"
    if shutil.which("node") is None:
        pytest.skip("node is not installed: glTF validation skipped")
    run = subprocess.run(["node", str(script), str(path)], capture_output=True, text=True)
    if run.returncode == 77:
        pytest.skip(run.stderr.strip())
    assert run.returncode == 0, run.stdout + run.stderr


def test_positions_of_a_subset_and_range_equal_the_whole(db):
    motion = db["chain"]
    everything = motion.positions()
    assert everything.dtype == np.float32
    assert everything.shape == (motion.frame_count, motion.joint_count, 3)
    names = motion.skeleton.names
    part = motion.positions(frames=slice(10, 20), joints=[names[5], 0])
    assert part.shape == (10, 2, 3)
    np.testing.assert_array_equal(part[:, 0], everything[10:20, 5])
    np.testing.assert_array_equal(part[:, 1], everything[10:20, 0])


def test_stored_and_in_memory_positions_agree(db, chain_file):
    data = mocapdb.read(chain_file)
    np.testing.assert_array_equal(data.positions(), db["chain"].positions())


def test_npz_round_trip_equals_the_stored_motion(db, tmp_path):
    motion = db["chain"]
    path = tmp_path / "chain.npz"
    motion.export(path, positions=True)
    with np.load(path, allow_pickle=False) as npz:
        assert set(npz.files) >= {"rotations", "root_positions", "offsets", "parents", "names",
                                  "frame_time", "positions"}
        assert npz["rotations"].dtype == np.float32
        assert geodesic(npz["rotations"], motion.get()).max() <= 1e-6
        np.testing.assert_array_equal(npz["root_positions"], motion.root)
        np.testing.assert_array_equal(npz["positions"], motion.positions())
        assert list(npz["names"]) == list(motion.skeleton.names)
        np.testing.assert_array_equal(npz["parents"], motion.skeleton.parents)
        np.testing.assert_array_equal(npz["offsets"], motion.skeleton.offsets)
        assert float(npz["frame_time"]) == motion.frame_time


def test_bvh_to_npz_by_convert_equals_the_import_on_shared_files(tmp_path):
    files = [shared_data() / "bvh" / "cmu-hahne" / "02_01.bvh",
             shared_data() / "bvh" / "cmu-iclone" / "006" / "006_01.bvh"]
    if not all(f.exists() for f in files):
        pytest.skip("the shared data is absent")
    subprocess.run([_cli(), "convert", *map(str, files), "--to", "npz", "--positions", "--out",
                    str(tmp_path)], check=True, capture_output=True)
    db_path = tmp_path / "db.mocap"
    with mocapdb.open(db_path, writable=True) as db:
        mocapdb.import_bvh(db, files, features=False)
    with mocapdb.open(db_path) as db:
        for f in files:
            stored = db[f.stem]
            with np.load(tmp_path / (f.stem + ".npz"), allow_pickle=False) as npz:
                assert geodesic(npz["rotations"], stored.get()).max() <= 1e-6
                np.testing.assert_array_equal(npz["root_positions"], stored.root)
                np.testing.assert_array_equal(npz["positions"], stored.positions())


def test_write_chooses_the_format_and_refuses_unknown_extensions(db, tmp_path):
    mocapdb.write(tmp_path / "c.csv", db["chain"], frames=slice(0, 3))
    lines = (tmp_path / "c.csv").read_text().splitlines()
    assert lines[0].startswith("frame,time,")
    assert len(lines) == 4
    with pytest.raises(mocapdb.InvalidArgumentError, match="bvh, gltf, glb, npz, csv"):
        db["chain"].export(tmp_path / "c.fbx")
    assert not (tmp_path / "c.fbx").exists()
    db["chain"].export(tmp_path / "c.glb", unit="cm")
    assert (tmp_path / "c.glb").read_bytes()[:4] == b"glTF"
    with pytest.raises(mocapdb.Error, match="--force"):
        db["chain"].export(tmp_path / "c.glb", unit="cm")
    db["chain"].export(tmp_path / "c.glb", unit="cm", force=True)
    validate_gltf(tmp_path / "c.glb")


def test_read_names_the_file_of_an_unreadable_extension(tmp_path):
    path = tmp_path / "walk.xyz"
    path.write_text("nothing")
    with pytest.raises(mocapdb.InvalidArgumentError, match="walk.xyz"):
        mocapdb.read(path)


def test_read_takes_a_glb_through_the_scene_reader(db, tmp_path):
    stored = db["chain"]
    stored.export(tmp_path / "c.glb", unit="cm")
    read = mocapdb.read(tmp_path / "c.glb")
    assert read.frame_count == stored.frame_count
    # The scene reader gives metres; the glb was written from centimetres.
    np.testing.assert_allclose(read.positions()[:, 0, :] * 100.0,
                               stored.positions()[:, 0, :], atol=1e-3)
