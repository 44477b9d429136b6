"""read_bvh / write_bvh, import_bvh and annotate with progress, and their errors."""

import shutil

import numpy as np
import pytest

import mocapdb


def test_read_bvh(chain_file):
    data = mocapdb.read_bvh(chain_file)
    assert (data.frame_count, data.joint_count, len(data)) == (500, 8, 500)
    assert data.rotations.shape == (500, 8, 4) and not data.rotations.flags.writeable
    np.testing.assert_allclose(np.linalg.norm(data.rotations, axis=2), 1.0, atol=1e-5)
    assert data.translations.shape == (500, 1, 3)
    np.testing.assert_array_equal(data.root, data.translations[:, 0, :])
    assert data.skeleton.names[0] == "Hips" and data.warnings == []
    rotations = data.rotations
    del data
    assert np.isfinite(rotations).all()


def test_write_bvh_round_trip(tmp_path, chain_file, db):
    original = mocapdb.read_bvh(chain_file)
    out = tmp_path / "out.bvh"
    mocapdb.write_bvh(out, original, frames=slice(100, 200))
    again = mocapdb.read_bvh(out)
    assert again.frame_count == 100
    np.testing.assert_allclose(again.rotations, original.rotations[100:200], atol=2e-5)
    stored = tmp_path / "stored.bvh"
    mocapdb.write_bvh(stored, db["chain"])
    np.testing.assert_allclose(mocapdb.read_bvh(stored).rotations, db["chain"].rotations,
                               atol=2e-5)
    read = db["chain"].read(frames=slice(0, 10))
    assert read.frame_count == 10


def test_bad_bvh_raises_with_place(tmp_path):
    path = tmp_path / "bad.bvh"
    path.write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n}\n")
    with pytest.raises(mocapdb.InvalidArgumentError) as error:
        mocapdb.read_bvh(path)
    assert str(path) + ":4:" in str(error.value) or "bad.bvh:" in str(error.value)
    with pytest.raises(mocapdb.Error):
        mocapdb.read_bvh(tmp_path / "absent.bvh")
    with pytest.raises(TypeError):
        mocapdb.write_bvh(tmp_path / "x.bvh", "not a motion")


def test_import_and_annotate_with_progress(tmp_path, corpus, chain_file):
    calls = []
    with mocapdb.open(tmp_path / "db.mocap", writable=True) as db:
        keys = mocapdb.import_bvh(db, [corpus, chain_file], layout="joint-frame:50",
                                  progress=lambda done, total, path: calls.append((done, total)))
        assert sorted(keys) == sorted(db.keys())
        assert calls == [(i, len(keys)) for i in range(1, len(keys) + 1)]
        assert db["chain"].layout == "joint-frame:50"
        eaf = sorted(corpus.glob("*.eaf"))
        seen = []
        assert mocapdb.annotate(db, eaf, progress=lambda d, t, p: seen.append(p)) == len(eaf)
        assert seen == [str(p) for p in eaf]
        assert db.query("Dribble=ForwardD")
        with pytest.raises(mocapdb.InvalidArgumentError, match="already"):
            mocapdb.import_bvh(db, chain_file)
        mocapdb.import_bvh(db, chain_file, replace=True, layout="full")
        old_view = db["chain"].rotations
        assert db["chain"].rotations_is_view
        mocapdb.import_bvh(db, chain_file, replace=True, layout="full", compress="zstd")
        assert db["chain"].layout.startswith("full+zstd")
        assert not db["chain"].rotations_is_view  # the commit dropped the old decision
        np.testing.assert_array_equal(db["chain"].rotations, old_view)
    with mocapdb.open(tmp_path / "db.mocap") as db:
        assert "chain" in db and db.check() == []


def test_import_errors_keep_what_came_before(tmp_path, corpus, chain_file):
    bad = tmp_path / "inputs"
    bad.mkdir()
    shutil.copy(chain_file, bad / "a_good.bvh")
    (bad / "b_bad.bvh").write_text("HIERARCHY\nROOT X\n{\n OFFSET 0 0 0\n CHANNELS 7\n}\n")
    shutil.copy(chain_file, bad / "c_never.bvh")
    with mocapdb.open(tmp_path / "db.mocap", writable=True) as db:
        with pytest.raises(mocapdb.InvalidArgumentError, match="b_bad.bvh:5:"):
            mocapdb.import_bvh(db, bad)
        assert db.keys() == ["a_good"]
        with pytest.raises(mocapdb.InvalidArgumentError):
            mocapdb.import_bvh(db, chain_file, layout="diagonal")
        with pytest.raises(mocapdb.InvalidArgumentError):
            mocapdb.import_bvh(db, chain_file, compress="lz4")
        with pytest.raises(mocapdb.FileNotFoundError):
            mocapdb.import_bvh(db, tmp_path / "absent")
        bad_eaf = tmp_path / "x.eaf"
        bad_eaf.write_text("<ANNOTATION_DOCUMENT><TIER")
        with pytest.raises(mocapdb.Error, match="x.eaf"):
            mocapdb.annotate(db, bad_eaf)
        with pytest.raises(RuntimeError):
            mocapdb.import_bvh(db, chain_file, replace=True,
                               progress=lambda *a: (_ for _ in ()).throw(RuntimeError("stop")))
    with mocapdb.open(tmp_path / "db.mocap") as db:
        assert db.keys() == ["a_good", "chain"]
        with pytest.raises(mocapdb.InvalidArgumentError, match="read-only"):
            mocapdb.import_bvh(db, chain_file)
        with pytest.raises(mocapdb.InvalidArgumentError, match="read-only"):
            mocapdb.annotate(db, sorted(corpus.glob("*.eaf")))
