"""Benchmarks of the mocapdb Python module (issue 16), timed with time.perf_counter.

  PYTHONPATH=build/python /usr/bin/python3 bench/python/python_bench.py [--data ../shared/data]

1. A 4,000 x 38 motion as a numpy view from its key: db[key].rotations (target <= 5 us).
2. A verified copy of it (Motion.get) against a numpy copy of the same 2.4 MB (target <= 1.5x),
   split into the copy and the checksum, in cache and out of it (40 such motions in turn).
3. All of CMU subject 6 (shared data) into numpy from the database against parsing the same
   BVH files with bvh_numpy_loader.py (target >= 100x faster). Skipped without the data.

Each case runs `repeat` rounds of `number` calls; the report gives the per-call minimum and
median over rounds. The 4,000 x 38 motion is generated (tests/python/bvh_text.py) so that every
joint moves: a motion with a constant joint gives per-joint views, not one strided array."""

import argparse
import os
import pathlib
import statistics
import sys
import tempfile
import time

import numpy as np

import mocapdb

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[1] / "tests" / "python"))
sys.path.insert(0, str(HERE))
from bvh_numpy_loader import load_bvh  # noqa: E402
from bvh_text import chain_bvh  # noqa: E402


def timed(fn, number, repeat):
    """(min, median) seconds per call over `repeat` rounds of `number` calls."""
    rounds = []
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        rounds.append((time.perf_counter() - start) / number)
    return min(rounds), statistics.median(rounds)


def row(name, result, unit=1e-6, suffix="us"):
    low, median = result
    print(f"| {name} | {low / unit:,.2f} {suffix} | {median / unit:,.2f} {suffix} |")


def big_motion(directory):
    path = directory / "big.bvh"
    path.write_text(chain_bvh(38, 4000))
    db_path = directory / "big.mocap"
    with mocapdb.open(db_path, writable=True) as db:
        mocapdb.import_bvh(db, path, features=False)
    return db_path


def view_and_copy(directory, repeat):
    db = mocapdb.open(big_motion(directory))
    motion = db["big"]
    assert motion.rotations_is_view and motion.rotations.shape == (4000, 38, 4)
    print("| case | min | median |\n|---|---|---|")
    row("`db['big']` (lookup, Motion object)", timed(lambda: db["big"], 20000, repeat))
    row("`db['big'].rotations` (4,000 x 38 view from the key)",
        timed(lambda: db["big"].rotations, 20000, repeat))
    row("`motion.rotations` (view, Motion already found)",
        timed(lambda: motion.rotations, 20000, repeat))
    row("`motion.joint_rotations(5)` (one-joint view)",
        timed(lambda: motion.joint_rotations(5), 20000, repeat))
    source = np.ascontiguousarray(motion.rotations)
    floor = timed(source.copy, 300, repeat)
    row("numpy copy of the same 2.4 MB (`contiguous.copy()`)", floor)
    target = np.empty_like(source)
    floor_into = timed(lambda: np.copyto(target, source), 300, repeat)
    row("numpy copy into an existing array (`np.copyto`)", floor_into)
    cases = [("`motion.get()` verified, frame-major", lambda: motion.get()),
             ("`motion.get(verify=False)` frame-major", lambda: motion.get(verify=False)),
             ("`motion.get(order='joint')` verified, joint-major",
              lambda: motion.get(order="joint")),
             ("`motion.rotations.copy()` (numpy copy of the strided view)",
              lambda: motion.rotations.copy())]
    for name, fn in cases:
        result = timed(fn, 300, repeat)
        row(name + f" ({result[0] / floor[0]:.2f}x / {result[1] / floor[1]:.2f}x the copy)",
            result)
    # Where a verified copy's time goes: the same bytes copied by numpy straight from the map,
    # the engine's copy without the checksum, and the checksum alone (db.check() hashes every
    # stored byte, these 2.4 MB and a few hundred bytes of tables, and copies nothing).
    joint_major = motion.rotations.transpose(1, 0, 2)  # the map's own order, contiguous
    assert joint_major.flags.c_contiguous
    target_joint = target.reshape(38, 4000, 4)
    from_map = timed(lambda: np.copyto(target_joint, joint_major), 300, repeat)
    row("numpy copy from the map into an existing array (`np.copyto`, joint-major view)", from_map)
    row("checksum alone: `db.check()` (hashes the 2.4 MB, copies nothing)",
        timed(db.check, 300, repeat))
    into = [("`motion.get(out=buffer)` verified, frame-major", lambda: motion.get(out=target)),
            ("`motion.get(order='joint', out=buffer)` verified, joint-major",
             lambda: motion.get(order="joint", out=target_joint)),
            ("`motion.get(order='joint', verify=False, out=buffer)` (the engine's copy alone)",
             lambda: motion.get(order="joint", verify=False, out=target_joint))]
    for name, fn in into:
        result = timed(fn, 300, repeat)
        row(name + f" ({result[0] / floor_into[0]:.2f}x / {result[1] / floor_into[1]:.2f}x "
            "np.copyto)", result)


def cold_copies(directory, repeat, count=40):
    """The verified copy when the bytes come from memory, not the cache: `count` 4,000 x 38
    motions (97 MB, more than a CCD's L3) read in turn, against numpy copying the same bytes
    from the map in the same turn."""
    text = chain_bvh(38, 4000)
    files = []
    for i in range(count):
        path = directory / f"cold_{i:02d}.bvh"
        path.write_text(text)
        files.append(path)
    db_path = directory / "cold.mocap"
    with mocapdb.open(db_path, writable=True) as db:
        mocapdb.import_bvh(db, files, features=False)
    db = mocapdb.open(db_path)
    motions = [db[f.stem] for f in files]
    views = [m.rotations.transpose(1, 0, 2) for m in motions]
    assert all(v.flags.c_contiguous for v in views)
    target = np.empty((38, 4000, 4), np.float32)

    def each(fn):
        return lambda: [fn(i) for i in range(count)]

    numpy_copy = timed(each(lambda i: np.copyto(target, views[i])), 5, repeat)
    verified = timed(each(lambda i: motions[i].get(order="joint", out=target)), 5, repeat)
    unverified = timed(each(lambda i: motions[i].get(order="joint", verify=False, out=target)),
                       5, repeat)
    rows = target.reshape(4000, 38, 4)
    frame_verified = timed(each(lambda i: motions[i].get(out=rows)), 5, repeat)
    frame_unverified = timed(each(lambda i: motions[i].get(verify=False, out=rows)), 5, repeat)
    per = 1e-6 * count
    print(f"\nOut of cache: {count} motions of 4,000 x 38 ({count * 2.432:.0f} MB) read in turn, "
          "per motion:")
    print("| case | min | median |\n|---|---|---|")
    row("numpy copy from the map (`np.copyto`, joint-major view)", numpy_copy, per)
    row(f"`get(order='joint', out=buffer)` verified ({verified[0] / numpy_copy[0]:.2f}x / "
        f"{verified[1] / numpy_copy[1]:.2f}x)", verified, per)
    row(f"`get(order='joint', verify=False, out=buffer)` ({unverified[0] / numpy_copy[0]:.2f}x / "
        f"{unverified[1] / numpy_copy[1]:.2f}x)", unverified, per)
    row(f"`get(out=buffer)` verified, frame-major ({frame_verified[0] / numpy_copy[0]:.2f}x / "
        f"{frame_verified[1] / numpy_copy[1]:.2f}x)", frame_verified, per)
    row(f"`get(verify=False, out=buffer)` frame-major ({frame_unverified[0] / numpy_copy[0]:.2f}x"
        f" / {frame_unverified[1] / numpy_copy[1]:.2f}x)", frame_unverified, per)


def subject_6(directory, data, repeat):
    subject = data / "bvh" / "cmu-iclone" / "006"
    files = sorted(subject.glob("*.bvh"))
    if not files:
        print(f"\n(CMU subject 6 absent at {subject}: skipped)")
        return
    db_path = directory / "cmu06.mocap"
    with mocapdb.open(db_path, writable=True) as db:
        mocapdb.import_bvh(db, subject, features=False)
    db = mocapdb.open(db_path)
    keys = db.keys()
    frames = sum(db[k].frame_count for k in keys)
    megabytes = sum(f.stat().st_size for f in files) / 1e6
    print(f"\nCMU subject 6: {len(files)} files, {megabytes:.1f} MB of BVH, {frames:,} frames, "
          f"{db[keys[0]].joint_count} joints")
    for f in files[:2]:  # the baseline computes the same numbers
        _, _, _, _, rotations, root = load_bvh(f)
        np.testing.assert_allclose(rotations, db[f.stem].rotations, atol=2e-4)
        np.testing.assert_allclose(root, db[f.stem].root, atol=1e-3)

    def from_database_arrays():
        return [(db[k].rotations, db[k].root) for k in keys]

    def from_database_joint_views():
        return [[m.joint_rotations(j) for j in range(m.joint_count)]
                for m in (db[k] for k in keys)]

    def parse_in_python():
        return [load_bvh(f) for f in files]

    print("| case | min | median |\n|---|---|---|")
    arrays = timed(from_database_arrays, 20, repeat)
    views = timed(from_database_joint_views, 20, repeat)
    parsed = timed(parse_in_python, 1, max(3, repeat // 2))
    row("database: `.rotations` + `.root` of every motion (verified copies: constant joints)",
        arrays, 1e-3, "ms")
    row("database: every joint as a `joint_rotations` view", views, 1e-3, "ms")
    row("Python + numpy BVH loader (bvh_numpy_loader.py)", parsed, 1e-3, "ms")
    print(f"\nspeedup, min/min: arrays {parsed[0] / arrays[0]:,.0f}x, "
          f"joint views {parsed[0] / views[0]:,.0f}x")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=pathlib.Path,
                        default=HERE.parents[2] / "shared" / "data")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"Module `{pathlib.Path(mocapdb.__file__).name}`, python {sys.version.split()[0]}, "
          f"numpy {np.__version__}, {args.repeat} rounds per case, load average at start "
          f"{load} (2 cores).\n")
    with tempfile.TemporaryDirectory() as directory:
        view_and_copy(pathlib.Path(directory), args.repeat)
        cold_copies(pathlib.Path(directory), args.repeat)
        subject_6(pathlib.Path(directory), args.data, args.repeat)


if __name__ == "__main__":
    main()
