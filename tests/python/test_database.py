"""mocapdb.open and the Database mapping: keys, len, in, [], get, stats, check, close."""

import numpy as np
import pytest

import mocapdb


def test_keys_len_contains_and_lookup(db, corpus_keys):
    expected = sorted(corpus_keys + ["chain"])
    assert db.keys() == expected
    assert list(db) == expected
    assert len(db) == len(expected)
    assert "chain" in db and corpus_keys[0] in db
    assert "absent" not in db and 42 not in db
    motion = db["chain"]
    assert motion.key == "chain"
    assert (motion.frame_count, motion.joint_count) == (500, 8)
    assert len(motion) == 500
    assert motion.frame_time == pytest.approx(0.0083333)  # as written by chain_bvh
    assert motion.layout == "full"
    assert db.get("absent") is None
    assert db.get("absent", 7) == 7
    assert db.get("chain").key == "chain"


def test_missing_key_raises_not_found_which_is_a_key_error(db):
    with pytest.raises(mocapdb.NotFoundError) as error:
        db["absent"]
    assert isinstance(error.value, KeyError) and isinstance(error.value, mocapdb.Error)
    assert "absent" in str(error.value)


def test_stats_and_check(db, corpus_keys):
    stats = db.stats()
    assert stats["motion_count"] == len(corpus_keys) + 1
    assert stats["file_bytes"] >= stats["live_bytes"] > 0
    assert db.check() == []
    assert db.path.endswith(".mocap") and not db.writable


def test_open_missing_file_raises(tmp_path):
    with pytest.raises(mocapdb.Error) as error:
        mocapdb.open(tmp_path / "none.mocap")
    assert "none.mocap" in str(error.value)


def test_open_foreign_file_raises_corruption(tmp_path):
    path = tmp_path / "foreign.mocap"
    path.write_bytes(b"not a database" * 1000)
    with pytest.raises(mocapdb.CorruptionError) as error:
        mocapdb.open(path)
    assert "foreign.mocap" in str(error.value)


def test_damaged_motion_raises_on_verified_get_and_others_stay_readable(db_path, tmp_path):
    data = bytearray(db_path.read_bytes())
    with mocapdb.open(db_path) as db:
        view = db["chain"].joint_rotations(3)
        base = view.__array_interface__["data"][0]
        maps = open("/proc/self/maps").read().splitlines()
        region = next(line for line in maps if line.endswith(str(db_path)) and
                      int(line.split("-")[0], 16) <= base < int(line.split()[0].split("-")[1], 16))
        offset = base - int(region.split("-")[0], 16) + int(region.split()[2], 16) + 100 * 16
    data[offset] ^= 0xFF
    damaged = tmp_path / "damaged.mocap"
    damaged.write_bytes(bytes(data))
    with mocapdb.open(damaged) as db:
        with pytest.raises(mocapdb.CorruptionError) as error:
            db["chain"].get(verify=True)
        assert "damaged.mocap" in str(error.value)
        # Joint-major reads verify column by column (engine/uncompressed_read.cc): the same damage
        # is found, named by its column and frames, and a range without it reads clean.
        with pytest.raises(mocapdb.CorruptionError, match="column 3 block 0 frames 0:256"):
            db["chain"].get(order="joint", verify=True)
        with pytest.raises(mocapdb.CorruptionError, match="column 3"):
            db["chain"].get(frames=slice(90, 110), joints=[0, 3], order="joint")
        clean = db["chain"].get(frames=slice(300, 500), order="joint")
        np.testing.assert_array_equal(clean, db["chain"].get(frames=slice(300, 500),
                                                             order="joint", verify=False))
        unverified = db["chain"].get(verify=False)
        assert unverified.shape == (500, 8, 4)
        others = [key for key in db.keys() if key != "chain"]
        assert db[others[0]].get().shape[0] == 300
        assert any("chain" in problem or "offset" in problem for problem in db.check())


def test_close_and_context_manager(db_path):
    with mocapdb.open(db_path) as db:
        motion = db["chain"]
    with pytest.raises(mocapdb.Error, match="closed"):
        db.keys()
    with pytest.raises(mocapdb.Error, match="closed"):
        db["chain"]
    assert motion.get().shape == (500, 8, 4)
    assert "closed" in repr(db)


def test_second_writer_is_busy(tmp_path):
    path = tmp_path / "busy.mocap"
    with mocapdb.open(path, writable=True):
        with pytest.raises(mocapdb.BusyError):
            mocapdb.open(path, writable=True)


def test_error_hierarchy():
    for name, builtin in [("NotFoundError", KeyError), ("InvalidArgumentError", ValueError),
                          ("IOError", OSError), ("NotSupportedError", NotImplementedError),
                          ("CorruptionError", Exception), ("BusyError", Exception)]:
        cls = getattr(mocapdb, name)
        assert issubclass(cls, mocapdb.Error) and issubclass(cls, builtin)
        assert cls.__doc__
