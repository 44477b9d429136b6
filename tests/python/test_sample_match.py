"""Database.sample / Sampler (spec/sampling.md) and Database.match / features (spec/features.md)
through the real module, on the generated corpus, checked against the stored frames, a numpy
slerp, and the `mocapdb match --json` command."""

import json
import os
import shutil
import subprocess
import threading
import time

import numpy as np
import pytest

import mocapdb

# ---------------------------------------------------------------- sampling


def slerp(a, b, alpha):
    """Reference slerp along the shorter arc, in float64, per row of (joints, 4)."""
    a = a.astype(np.float64)
    b = b.astype(np.float64)
    dot = np.sum(a * b, axis=1)
    b = np.where(dot[:, None] < 0, -b, b)
    dot = np.abs(dot)
    out = np.empty_like(a)
    for j in range(a.shape[0]):
        if dot[j] > 0.9995:
            q = a[j] + alpha * (b[j] - a[j])
        else:
            theta = np.arccos(min(dot[j], 1.0))
            q = (np.sin((1 - alpha) * theta) * a[j] + np.sin(alpha * theta) * b[j]) / np.sin(theta)
        out[j] = q / np.linalg.norm(q)
    return out


def same_rotation(a, b, atol):
    """q and -q are one rotation: compare up to sign per joint."""
    sign = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -1.0, 1.0)
    np.testing.assert_allclose(a, sign * b, atol=atol)


def test_sample_at_frame_times_is_the_stored_frame_in_every_layout(layout_db):
    _, path = layout_db
    with mocapdb.open(path) as db:
        motion = db["chain"]
        stored = motion.get()
        ft = mocapdb.nominal_frame_time(motion.frame_time)
        sampler = db.sampler("chain", rounding="floor")
        for f in (0, 1, 17, 250, motion.frame_count - 1):
            for rounding in ("floor", "nearest", "interpolate"):
                np.testing.assert_array_equal(db.sample("chain", f * ft, rounding=rounding),
                                              stored[f])
            np.testing.assert_array_equal(sampler.sample(f * ft), stored[f])
        # Floor and nearest between frames 10 and 11.
        np.testing.assert_array_equal(db.sample("chain", 10.3 * ft, rounding="floor"), stored[10])
        np.testing.assert_array_equal(db.sample("chain", 10.3 * ft, rounding="nearest"),
                                      stored[10])
        np.testing.assert_array_equal(db.sample("chain", 10.5 * ft, rounding="nearest"),
                                      stored[11])


def test_interpolate_is_slerp_and_root_is_lerp(db):
    motion = db["chain"]
    stored = motion.get()
    root = motion.get_root()
    ft = mocapdb.nominal_frame_time(motion.frame_time)
    for f, alpha in ((10, 0.25), (123, 0.5), (400, 0.9)):
        root_out = np.full(3, np.nan, dtype=np.float32)
        pose = db.sample("chain", (f + alpha) * ft, root_out=root_out)
        same_rotation(pose, slerp(stored[f], stored[f + 1], alpha), atol=2e-6)
        np.testing.assert_allclose(root_out, (1 - alpha) * root[f] + alpha * root[f + 1],
                                   rtol=1e-6, atol=1e-5)


def test_clamp_and_wrap(db):
    motion = db["chain"]
    stored = motion.get()
    n, ft = motion.frame_count, mocapdb.nominal_frame_time(motion.frame_time)
    np.testing.assert_array_equal(db.sample("chain", -1.0), stored[0])
    np.testing.assert_array_equal(db.sample("chain", n * ft + 5.0), stored[n - 1])
    np.testing.assert_array_equal(db.sample("chain", (n + 7) * ft, looping="wrap"), stored[7])
    np.testing.assert_array_equal(db.sample("chain", -3 * ft, looping="wrap"), stored[n - 3])
    # The seam blends the last frame into the first.
    seam = db.sample("chain", (n - 0.5) * ft, looping="wrap")
    same_rotation(seam, slerp(stored[n - 1], stored[0], 0.5), atol=2e-6)


def test_joint_subset_by_index_and_name(db):
    stored = db["chain"].get()
    ft = mocapdb.nominal_frame_time(db["chain"].frame_time)
    np.testing.assert_array_equal(db.sample("chain", 30 * ft, joints=[3, 0]), stored[30][[3, 0]])
    sampler = db.sampler("chain", joints=["J3", "Hips"])
    assert sampler.joints == [3, 0]
    assert sampler.frame_count == 500 and sampler.nominal_frame_time == ft
    np.testing.assert_array_equal(sampler.sample(30 * ft), stored[30][[3, 0]])
    assert "Sampler 'chain': 2 joints" in repr(sampler)


def test_out_buffers_are_filled_in_place(db):
    stored = db["chain"].get()
    ft = mocapdb.nominal_frame_time(db["chain"].frame_time)
    sampler = db.sampler("chain", rounding="floor")
    out = np.zeros((8, 4), dtype=np.float32)
    root = np.zeros(3, dtype=np.float32)
    for f in (5, 6, 480):
        assert sampler.sample(f * ft, out=out, root_out=root) is out
        np.testing.assert_array_equal(out, stored[f])
        np.testing.assert_array_equal(root, db["chain"].root[f])
    times = np.arange(100) * ft
    many = np.zeros((100, 8, 4), dtype=np.float32)
    many_root = np.zeros((100, 3), dtype=np.float32)
    assert sampler.sample_many(times, out=many, root_out=many_root) is many
    np.testing.assert_array_equal(many, stored[:100])
    np.testing.assert_array_equal(many_root, db["chain"].root[:100])
    np.testing.assert_array_equal(sampler.sample_many(list(times[:3])), stored[:3])


def test_sampler_agrees_with_database_sample_in_every_layout(layout_db):
    layout, path = layout_db
    with mocapdb.open(path) as db:
        key = "synth_0002"
        sampler = db.sampler(key, looping="wrap")
        ft = mocapdb.nominal_frame_time(db[key].frame_time)
        times = np.array([0.0, 3.3 * ft, 150.5 * ft, 299.9 * ft, 1000.25 * ft, -2.5 * ft])
        many = sampler.sample_many(times)
        for i, t in enumerate(times):
            once = db.sample(key, t, looping="wrap")
            np.testing.assert_array_equal(sampler.sample(t), once, err_msg=f"{layout} t={t}")
            np.testing.assert_array_equal(many[i], once, err_msg=f"{layout} t={t}")


def test_sampler_outlives_del_db(db_path):
    db = mocapdb.open(db_path)
    expected = db["chain"].get()[42]
    sampler = db.sampler("chain", rounding="floor")
    ft = mocapdb.nominal_frame_time(db["chain"].frame_time)
    del db
    np.testing.assert_array_equal(sampler.sample(42 * ft), expected)


def test_bad_sample_arguments_raise(db):
    sampler = db.sampler("chain")
    with pytest.raises(mocapdb.InvalidArgumentError, match="NaN|finite|infinite"):
        sampler.sample(float("nan"))
    with pytest.raises(mocapdb.InvalidArgumentError):
        db.sample("chain", float("inf"))
    with pytest.raises(mocapdb.NotFoundError):
        db.sample("nope", 0.0)
    with pytest.raises(mocapdb.NotFoundError, match="no joint named 'Nope'"):
        db.sampler("chain", joints=["Nope"])
    with pytest.raises(IndexError):
        db.sample("chain", 0.0, joints=[8])
    with pytest.raises(ValueError, match="rounding: expected 'floor', 'nearest' or 'interpolate'"):
        db.sample("chain", 0.0, rounding="cubic")
    with pytest.raises(ValueError, match="looping: expected 'clamp' or 'wrap'"):
        db.sampler("chain", looping="bounce")
    with pytest.raises(ValueError, match=r"out: wrong shape, expected \(8, 4\)"):
        sampler.sample(0.0, out=np.zeros((7, 4), dtype=np.float32))
    with pytest.raises(TypeError, match="out: expected a float32 array"):
        sampler.sample(0.0, out=np.zeros((8, 4)))
    with pytest.raises(ValueError, match=r"root_out: wrong shape, expected \(3\)"):
        sampler.sample(0.0, root_out=np.zeros(4, dtype=np.float32))
    with pytest.raises(ValueError, match="times: expected a 1-D array"):
        sampler.sample_many(np.zeros((2, 2)))
    with pytest.raises(mocapdb.InvalidArgumentError):
        sampler.sample_many(np.array([0.0, np.nan]))


def test_sample_many_releases_the_gil(db):
    """While one thread samples 2M times, the main thread keeps running Python."""
    sampler = db.sampler("chain", joints=[1])
    times = np.linspace(0.0, 4.0, 2_000_000)
    out = np.empty((len(times), 1, 4), dtype=np.float32)
    span = {}

    def work():
        span["start"] = time.perf_counter()
        sampler.sample_many(times, out=out)
        span["end"] = time.perf_counter()

    thread = threading.Thread(target=work)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())
    thread.join()
    during = [t for t in ticks if span["start"] < t < span["end"]]
    # Holding the GIL, the call would let the main thread run only at the
    # interpreter's 5 ms switch points around it, not thousands of times inside.
    assert len(during) > 1000, (len(during), span["end"] - span["start"])
    np.testing.assert_array_equal(out[0, 0], db["chain"].get()[0, 1])


# ---------------------------------------------------------------- matching


@pytest.fixture(scope="session")
def match_db_path(tmp_path_factory, corpus):
    """The generated corpus alone (its motions all have features), annotated."""
    path = tmp_path_factory.mktemp("match") / "match.mocap"
    with mocapdb.open(path, writable=True) as db:
        mocapdb.import_bvh(db, corpus)
        mocapdb.annotate(db, corpus)
    return path


@pytest.fixture()
def mdb(match_db_path):
    with mocapdb.open(match_db_path) as db:
        yield db


def command_matches(path, *args):
    result = subprocess.run([os.environ["MOCAPDB_BIN"], "match", str(path), *args, "--json"],
                            check=True, capture_output=True, text=True)
    return json.loads(result.stdout)


def as_records(result):
    return [(m.key, m.frame, m.cost, m.segment) for m in result]


def test_match_after_is_the_match_command(mdb, match_db_path):
    result = mdb.match(after=("synth_0001", 60), k=4)
    expected = command_matches(match_db_path, "--after", "synth_0001@60", "--k", "4")
    assert [(m.key, m.frame) for m in result] == \
        [(m["key"], m["frame"]) for m in expected["matches"]]
    np.testing.assert_allclose([m.cost for m in result],
                               [m["cost"] for m in expected["matches"]], rtol=1e-6)
    assert len(result) == 4 and result[0].cost <= result[3].cost
    assert all(m.segment is None for m in result)
    assert not any(m.key == "synth_0001" and 50 <= m.frame <= 70 for m in result)
    assert result.candidate_frames == expected["candidate_frames"]
    assert not result.budget_exhausted and result.evaluated_frames <= result.candidate_frames
    assert "Match 'synth_000" in repr(result[0])
    assert as_records([result[-1]]) == as_records([result.matches[-1]])


def test_match_with_a_query_names_the_hit(mdb, match_db_path):
    result = mdb.match(after=("synth_0001", 60), k=3, query="Dribble=ForwardD", exclude_near=0)
    expected = command_matches(match_db_path, "--after", "synth_0001@60", "--k", "3",
                               "--query", "Dribble=ForwardD", "--exclude-near", "0")
    assert as_records(result) == [
        (m["key"], m["frame"], pytest.approx(m["cost"], rel=1e-6),
         (m["segment"]["index"], m["segment"]["start_frame"], m["segment"]["end_frame"]))
        for m in expected["matches"]]
    for m in result:
        index, start, end = m.segment
        assert start <= m.frame < end


def test_features_and_a_feature_vector_query(mdb):
    names = mdb.feature_names()
    raw = mdb.features("synth_0003")
    assert raw.shape == (300, len(names)) and raw.dtype == np.float32
    complete = ~np.isnan(raw).any(axis=1)
    # 300 frames at 120 fps: the schema's samples 1 s ahead reach past the end from frame 180.
    assert complete[:180].all() and not complete[180:].any()
    normalised = mdb.features("synth_0003", normalised=True)
    assert np.isnan(normalised[~complete]).all() and np.isfinite(normalised[complete]).all()
    # A stored frame's own raw features find that frame at cost 0 (nothing is excluded).
    found = mdb.match(features=raw[42], k=1)
    assert (found[0].key, found[0].frame) == ("synth_0003", 42)
    assert found[0].cost == pytest.approx(0.0, abs=1e-6)
    # Excluding it finds the same as after= with no exclusion radius.
    excluded = mdb.match(features=raw[42], k=2, exclude=[("synth_0003", 42, 43)])
    after = mdb.match(after=("synth_0003", 42), k=2, exclude_near=0)
    assert [(m.key, m.frame) for m in excluded] == [(m.key, m.frame) for m in after]


def test_bad_match_arguments_raise(mdb):
    with pytest.raises(TypeError, match="exactly one of"):
        mdb.match()
    with pytest.raises(TypeError, match="exactly one of"):
        mdb.match(after=("synth_0001", 10), features=np.zeros(27, np.float32))
    with pytest.raises(TypeError, match=r"\(key, frame\)"):
        mdb.match(after="synth_0001@10")
    with pytest.raises(TypeError, match="a str and an int"):
        mdb.match(after=("synth_0001", "10"))
    with pytest.raises(ValueError, match="frame -1 out of range"):
        mdb.match(after=("synth_0001", -1))
    with pytest.raises(ValueError, match="k: must be >= 1"):
        mdb.match(after=("synth_0001", 10), k=0)
    with pytest.raises(mocapdb.InvalidArgumentError, match="frame 250 of 'synth_0001' is incomplete"):
        mdb.match(after=("synth_0001", 250))
    with pytest.raises(mocapdb.NotFoundError, match="nope"):
        mdb.match(after=("nope", 10))
    with pytest.raises(mocapdb.InvalidArgumentError, match="5 values given, the schema has 27"):
        mdb.match(features=np.zeros(5, np.float32))
    with pytest.raises(mocapdb.InvalidArgumentError, match="query:1:"):
        mdb.match(after=("synth_0001", 10), query="Dribble=(")
    with pytest.raises(ValueError, match="end before start"):
        mdb.match(after=("synth_0001", 10), exclude=[("synth_0002", 9, 3)])


def test_a_motion_without_features_is_named(tmp_path, corpus, chain_file):
    path = tmp_path / "mixed.mocap"
    with mocapdb.open(path, writable=True) as db:
        with pytest.warns(UserWarning, match="1 motion.*without pose features.*'chain'"):
            mocapdb.import_bvh(db, [corpus, chain_file])
    with mocapdb.open(path) as db:
        # The others stay searchable; 'chain' is left out, saying why (spec/features.md 4.3).
        result = db.match(after=("synth_0001", 10), k=10_000)
        matches = list(result)
        assert matches and all(m.key != "chain" for m in matches)
        assert [key for key, _ in result.left_out] == ["chain"]
        assert "chain: no joint for role 'left_foot'" in result.left_out[0][1]
        with pytest.raises(mocapdb.NotFoundError, match="left out: chain: no joint for role"):
            db.match(after=("chain", 1))
    plain = tmp_path / "plain.mocap"
    with mocapdb.open(plain, writable=True) as db:
        mocapdb.import_bvh(db, corpus, features=False)
    with mocapdb.open(plain) as db:
        with pytest.raises(mocapdb.NotFoundError, match="no features"):
            db.features("synth_0001")


def test_match_sees_a_refresh(tmp_path, corpus):
    """The pose index is reopened after a commit: a motion imported later is found."""
    path = tmp_path / "grow.mocap"
    bvhs = sorted(corpus.glob("*.bvh"))
    with mocapdb.open(path, writable=True) as writer:
        mocapdb.import_bvh(writer, bvhs[:2])
        reader = mocapdb.open(path)
        keys_before = {m.key for m in reader.match(after=(bvhs[0].stem, 60), k=10_000)}
        mocapdb.import_bvh(writer, bvhs[2:])
        reader.refresh()
        keys_after = {m.key for m in reader.match(after=(bvhs[0].stem, 60), k=10_000)}
        reader.close()
    assert keys_before <= {bvhs[0].stem, bvhs[1].stem}
    assert keys_after & {b.stem for b in bvhs[2:]}


def test_match_cost_parts_sum_to_the_cost_as_the_command_gives_them(mdb, match_db_path):
    result = mdb.match(after=("synth_0002", 60), k=3, exclude_near=0, bias=0.25)
    expected = command_matches(match_db_path, "--after", "synth_0002@60", "--k", "3",
                               "--exclude-near", "0", "--bias", "0.25")
    for match, shown in zip(result, expected["matches"]):
        parts = shown["cost_parts"]
        assert [name for name, _ in match.cost_parts] == [f["feature"] for f in parts["features"]]
        np.testing.assert_allclose([cost for _, cost in match.cost_parts],
                                   [f["cost"] for f in parts["features"]], rtol=1e-12)
        assert match.continuation_bias == parts["continuation_bias"]
        total = sum(cost for _, cost in match.cost_parts) + match.continuation_bias
        np.testing.assert_allclose(total, match.cost, rtol=1e-5, atol=1e-5)
    continuing = [m for m in result if m.key == "synth_0002" and m.frame == 61]
    assert continuing and continuing[0].continuation_bias == -0.25


def test_match_cost_groups_sum_to_the_cost_as_the_command_gives_them(tmp_path, match_db_path):
    # The default schema's features with two named groups (spec/features.md 2.6): no feature
    # is recomputed, and the groups with the bias sum to the cost.
    path = tmp_path / "grouped.mocap"
    shutil.copyfile(match_db_path, path)
    schema = tmp_path / "grouped.schema"
    schema.write_text(
        "feature left_foot_position position left_foot 0 1\n"
        "feature right_foot_position position right_foot 0 1\n"
        "feature left_foot_velocity velocity left_foot 0 1\n"
        "feature right_foot_velocity velocity right_foot 0 1\n"
        "feature hip_velocity velocity hips 0 1\n"
        "feature trajectory_position_0.33 trajectory hips 0.333333 1\n"
        "feature trajectory_position_0.67 trajectory hips 0.666667 1\n"
        "feature trajectory_position_1.00 trajectory hips 1 1\n"
        "feature trajectory_direction_0.33 direction - 0.333333 1\n"
        "feature trajectory_direction_0.67 direction - 0.666667 1\n"
        "feature trajectory_direction_1.00 direction - 1 1\n"
        "group feet left_foot_position right_foot_position\n"
        "group trajectory trajectory_position_0.33 trajectory_direction_1.00\n")
    stored = subprocess.run([os.environ["MOCAPDB_BIN"], "features", str(path), "--schema",
                             str(schema)], check=True, capture_output=True, text=True)
    assert "features of 0 motions computed" in stored.stdout
    with mocapdb.open(path) as db:
        result = db.match(after=("synth_0002", 60), k=3, exclude_near=0, bias=0.25)
    expected = command_matches(path, "--after", "synth_0002@60", "--k", "3",
                               "--exclude-near", "0", "--bias", "0.25")
    for match, shown in zip(result, expected["matches"]):
        groups = shown["cost_parts"]["groups"]
        assert [name for name, _ in match.cost_groups] == ["feet", "trajectory", "other"]
        assert [name for name, _ in match.cost_groups] == [g["group"] for g in groups]
        np.testing.assert_allclose([cost for _, cost in match.cost_groups],
                                   [g["cost"] for g in groups], rtol=1e-12)
        total = sum(cost for _, cost in match.cost_groups) + match.continuation_bias
        np.testing.assert_allclose(total, match.cost, rtol=1e-5, atol=1e-5)


def test_an_exclusion_past_the_last_frame_leaves_out_the_whole_motion(mdb):
    # frame + exclude_near + 1 wrapped in 32 bits: the frame searched from was its own best match.
    result = mdb.match(after=("synth_0001", 60), k=20, exclude_near=2**32 - 1)
    assert result.matches
    assert all(m.key != "synth_0001" for m in result.matches)
