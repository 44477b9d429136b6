"""Motion arrays: views into the map (shared memory, read-only, alive after `del db`) where the
layout allows, verified copies elsewhere, and the same numbers in every layout."""

import gc

import numpy as np
import pytest

import mocapdb

# Which layouts give which arrays for an uncompressed motion whose every joint moves (chain)
# and for one with constant joints (the synth corpus): python/motion_binding.cc.
CHAIN_ROTATIONS_VIEW = {"full": True, "frame:64": False, "joint": False,
                        "joint-frame:64": False, "full+zstd": False}
JOINT_VIEW = {"full": True, "frame:64": False, "joint": True, "joint-frame:64": False,
              "full+zstd": False}


def mapped_region(path, address):
    """The line of /proc/self/maps that maps `path` at `address`, or None."""
    for line in open("/proc/self/maps").read().splitlines():
        fields = line.split()
        low, high = (int(x, 16) for x in fields[0].split("-"))
        if line.endswith(str(path)) and low <= address < high:
            return line
    return None


def address_of(array):
    return array.__array_interface__["data"][0]


def test_chain_rotations_view_or_copy_by_layout(layout_db):
    layout, path = layout_db
    db = mocapdb.open(path)
    motion = db["chain"]
    rotations = motion.rotations
    assert rotations.shape == (500, 8, 4) and rotations.dtype == np.float32
    assert not rotations.flags.writeable
    with pytest.raises(ValueError):
        rotations[0, 0, 0] = 2.0
    assert motion.rotations_is_view == CHAIN_ROTATIONS_VIEW[layout]
    again = motion.rotations
    if CHAIN_ROTATIONS_VIEW[layout]:
        assert np.shares_memory(rotations, again)
        assert not rotations.flags.owndata and not isinstance(rotations.base, np.ndarray)
        assert mapped_region(path, address_of(rotations)) is not None
        assert rotations.strides[0] == 16 and rotations.strides[2] == 4
    else:
        assert not np.shares_memory(rotations, again)
        assert mapped_region(path, address_of(rotations)) is None
    np.testing.assert_array_equal(rotations, motion.get())


def test_joint_views_and_constant_joints(layout_db, corpus_keys):
    layout, path = layout_db
    db = mocapdb.open(path)
    motion = db[corpus_keys[0]]
    full = motion.get()
    constant_joints = 0
    for joint in range(motion.joint_count):
        view = motion.joint_rotations(joint)
        assert view.shape == (motion.frame_count, 4) and not view.flags.writeable
        np.testing.assert_array_equal(view, full[:, joint, :])
        in_map = mapped_region(path, address_of(view)) is not None
        assert in_map == JOINT_VIEW[layout]
        if in_map and view.strides[0] == 0:
            constant_joints += 1
    if JOINT_VIEW[layout]:
        assert constant_joints > 0, "the synth corpus keeps hips and fingers constant"
    assert not motion.rotations_is_view  # a constant joint breaks the joint stride
    np.testing.assert_array_equal(motion.rotations, full)


def test_same_numbers_in_every_layout(layout_db, db_path, corpus_keys):
    _, path = layout_db
    with mocapdb.open(path) as db, mocapdb.open(db_path) as reference:
        for key in corpus_keys + ["chain"]:
            np.testing.assert_array_equal(db[key].get(), reference[key].get())
            np.testing.assert_array_equal(db[key].root, reference[key].root)


def test_view_outlives_del_db(db_path):
    db = mocapdb.open(db_path)
    rotations = db["chain"].rotations
    joint = db["chain"].joint_rotations(2)
    root = db["chain"].root
    expected = db["chain"].get()
    del db
    gc.collect()
    assert mapped_region(db_path, address_of(rotations)) is not None
    np.testing.assert_array_equal(rotations, expected)
    np.testing.assert_array_equal(joint, expected[:, 2, :])
    assert float(np.abs(root).sum()) > 0.0
    del rotations, joint, root
    gc.collect()


def test_view_outlives_close(db_path):
    db = mocapdb.open(db_path)
    motion = db["chain"]
    rotations = motion.rotations
    db.close()
    del motion
    gc.collect()
    assert np.isfinite(rotations).all()
    norms = np.linalg.norm(rotations, axis=2)
    np.testing.assert_allclose(norms, 1.0, atol=1e-5)


def test_get_frames_joints_order_and_verify(db):
    motion = db["chain"]
    full = motion.get()
    assert full.flags.writeable and full.flags.c_contiguous
    part = motion.get(frames=slice(10, 20), joints=[3, 0])
    np.testing.assert_array_equal(part, full[10:20][:, [3, 0], :])
    named = motion.get(frames=slice(10, 20), joints=["J3", "Hips"], verify=False)
    np.testing.assert_array_equal(named, part)
    joint_major = motion.get(frames=slice(-5, None), order="joint")
    np.testing.assert_array_equal(joint_major, np.transpose(full[-5:], (1, 0, 2)))
    assert motion.get(frames=slice(7, 7)).shape == (0, 8, 4)
    buffer = np.full((10, 2, 4), np.nan, dtype=np.float32)
    assert motion.get(frames=slice(10, 20), joints=[3, 0], out=buffer) is not None
    np.testing.assert_array_equal(buffer, part)
    with pytest.raises(ValueError):
        motion.get(frames=slice(10, 21), joints=[3, 0], out=buffer)
    with pytest.raises(ValueError):
        motion.get(frames=slice(0, 10), joints=[3, 0], out=np.zeros((2, 10, 4), np.float32).T)
    with pytest.raises(TypeError):
        motion.get(frames=slice(0, 10), joints=[3, 0], out=np.zeros((10, 2, 4)))
    np.testing.assert_array_equal(motion.get_root(frames=slice(0, 3)), motion.root[0:3])
    assert (motion.rotations[:, :, 0] >= 0).all()


def test_root_view(db):
    motion = db["chain"]
    root = motion.root
    assert root.shape == (500, 3) and not root.flags.writeable
    assert mapped_region(db.path, address_of(root)) is not None
    np.testing.assert_allclose(root[:, 1], 90.0)
    np.testing.assert_allclose(root[120, 2], 20.0, rtol=1e-4)


def test_bad_arguments_raise(db):
    motion = db["chain"]
    with pytest.raises(ValueError):
        motion.get(frames=slice(0, 10, 2))
    with pytest.raises(IndexError):
        motion.get(joints=[8])
    with pytest.raises(IndexError):
        motion.get(joints=[-1])
    with pytest.raises(mocapdb.NotFoundError):
        motion.get(joints=["NoSuchJoint"])
    with pytest.raises(TypeError):
        motion.get(joints="J1")
    with pytest.raises(TypeError):
        motion.get(frames=3)
    with pytest.raises(ValueError):
        motion.get(order="diagonal")
    with pytest.raises(IndexError):
        motion.joint_rotations(8)


def test_skeleton(db):
    skeleton = db["chain"].skeleton
    assert skeleton.joint_count == len(skeleton) == 8
    assert skeleton.names == ["Hips"] + [f"J{j}" for j in range(1, 8)]
    np.testing.assert_array_equal(skeleton.parents, [-1, 0, 1, 2, 3, 4, 5, 6])
    assert skeleton.offsets.shape == (8, 3) and skeleton.offsets[1, 1] == pytest.approx(2.5)
    assert skeleton.channels[0] == ["Xposition", "Yposition", "Zposition", "Zrotation",
                                    "Yrotation", "Xrotation"]
    assert skeleton.channels[1] == ["Zrotation", "Yrotation", "Xrotation"]
    assert skeleton.translated_joints == [0]
    assert skeleton.end_sites[0][0] == 7
    assert skeleton.index("J4") == 4
    with pytest.raises(mocapdb.NotFoundError):
        skeleton.index("nope")
    assert skeleton == db["chain"].skeleton
