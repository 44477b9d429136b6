"""A lossy motion from Python (spec/python.md, spec/format.md 5.3): its layout says so,
`lossy` gives its bound and measured error, its arrays are decoded copies, never views."""

import numpy as np

import mocapdb


def test_lossy_motion_shows_its_bound_and_reads_as_decoded_copies(tmp_path, chain_file):
    path = tmp_path / "lossy.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, [chain_file], compress="lossy:0.001u:1u", features=False)
        mocapdb.import_bvh(db, [chain_file], layout="joint", compress="none", features=False,
                           key_prefix="exact/")
    with mocapdb.open(path) as db:
        lossy = db["chain"]
        exact = db["exact/chain"]
        assert lossy.layout == "full+lossy"
        assert exact.lossy is None
        info = lossy.lossy
        assert info["bound"] == np.float32(0.001)
        assert info["shell"] == 1.0
        assert 0 <= info["p99_error"] <= info["max_error"] <= info["bound"]
        assert info["metres_per_unit"] is None
        assert info["inherited"] is False
        assert not lossy.rotations_is_view
        rotations = lossy.rotations
        assert rotations.shape == exact.rotations.shape
        # Unit quaternions near the exact ones; not the same bits.
        assert np.allclose(np.linalg.norm(rotations, axis=2), 1, atol=1e-5)
        assert np.abs(rotations - exact.rotations).max() < 0.01
