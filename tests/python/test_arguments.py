"""Bad Python arguments raise TypeError or ValueError (spec/python.md, "Errors"), never
RuntimeError, and the limits the command and HTTP apply hold here too (issue 29)."""

import math

import pytest

import mocapdb


@pytest.fixture(scope="module")
def match_path(tmp_path_factory, corpus):
    path = tmp_path_factory.mktemp("arguments") / "features.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, corpus)
        mocapdb.annotate(db, corpus)
    return path


def test_joint_indices_must_be_integers(db):
    motion = db["chain"]
    with pytest.raises(TypeError, match="joints: expected an int, not float"):
        motion.get(joints=[1.5])
    with pytest.raises(TypeError, match="joints"):
        motion.get(joints=[None])
    with pytest.raises(IndexError, match="joint 18446744073709551616 out of range"):
        motion.get(joints=[2**64])
    assert motion.get(joints=[True, 2]).shape == (500, 2, 4)  # bool is an int, as in numpy


def test_match_frames_out_of_range_are_value_errors(match_path):
    with mocapdb.open(match_path) as db:
        key = db.keys()[0]
        with pytest.raises(ValueError, match="after: frame 18446744073709551616 out of range"):
            db.match(after=(key, 2**64))
        with pytest.raises(ValueError, match="after: frame 4294967296 out of range"):
            db.match(after=(key, 2**32))
        with pytest.raises(ValueError, match="exclude: end 18446744073709551616 out of range"):
            db.match(after=(key, 60), exclude=[(key, 0, 2**64)])
        with pytest.raises(TypeError, match="exclude: start: expected an int, not float"):
            db.match(after=(key, 60), exclude=[(key, 0.5, 3)])
        with pytest.raises(TypeError, match=r"exclude: expected \(key, start, end\)"):
            db.match(after=(key, 60), exclude=[(key, 1)])


@pytest.mark.parametrize("bias", [math.nan, math.inf, -math.inf, 1e30, -2e6])
def test_match_refuses_a_non_finite_or_huge_bias(match_path, bias):
    with mocapdb.open(match_path) as db:
        with pytest.raises(ValueError, match="bias: the continuation bias must be a finite"):
            db.match(after=(db.keys()[0], 60), bias=bias)


def test_match_with_the_largest_budget_is_no_limit(match_path):
    with mocapdb.open(match_path) as db:
        result = db.match(after=(db.keys()[0], 60), k=3, bias=1e6, budget_us=2**64 - 1)
        assert len(result) == 3 and not result.budget_exhausted


def test_select_refuses_a_window_over_1000(match_path):
    with mocapdb.open(match_path) as db:
        key = db.keys()[0]
        with pytest.raises(ValueError, match="between 1 and 1000 frames, not 1000000000"):
            db.select(key, "Dribble=ForwardD", window=10**9)
        assert db.select(key, "Dribble=ForwardD", window=1000) is not None
