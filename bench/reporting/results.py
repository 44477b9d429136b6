"""Reading bench/results/*.json: one record per benchmark, its time in microseconds.

Benchmark names follow bench/baselines/harness.h:
    BM_<workload>/<engine>/<layout>/<shape>/<part>[/<warm|cold>]
"""

import json
import os
import re
import sys

UNIT_TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
POSE_SEARCH_FILES = ("pose_search_bench.json", "pose_search_large.json")
TARGET_SHAPE = "4000x38"  # frames x joints


def base_name(name):
    """The benchmark name without Google Benchmark's suffixes."""
    return re.sub(r"(/(iterations|min_time|repeats|threads):[^/]+|/real_time|/manual_time)+"
                  r"(_(mean|median|stddev|cv|min))?$", "", name)


def load_results(results_dir):
    """({key: record with "us" and "program"}, {program: its JSON context}) of every result file;
    the key is the benchmark name for the paper_* programs, else "<program>:<name>"."""
    runs, contexts = {}, {}
    if not os.path.isdir(results_dir):
        return runs, contexts
    for file in sorted(os.listdir(results_dir)):
        if not file.endswith(".json"):
            continue
        program = file[:-5]
        data = read_json(os.path.join(results_dir, file), file)
        if data is None:
            continue
        contexts[program] = data.get("context", {})
        for run in data.get("benchmarks", []):
            name = base_name(run.get("run_name", run["name"]))
            if is_unwanted_aggregate(run, name):
                continue
            record = dict(run)
            record["program"] = program
            record["us"] = None if run.get("error_occurred") else time_us(run, name, program)
            # Names are unique among the paper_* programs; another program's
            # names may repeat ours (BM_Get, BM_View), so they carry its name.
            runs[name if program.startswith("paper_") else f"{program}:{name}"] = record
    return runs, contexts


def read_json(path, file):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as error:
        print(f"report.py: skipping {file}: {error}", file=sys.stderr)
        return None


def is_unwanted_aggregate(run, name):
    # Warm benchmarks of the paper programs run a few repetitions and report
    # aggregates: the least ("min") is the one least disturbed by the other work
    # on the machine. Cold gets run several repetitions too and report the median
    # one: a cold get waits on a disk the other work shares, so its least is luck
    # and its median the estimate. Other aggregates are left out.
    wanted = "median" if name.endswith("/cold") else "min"
    return run.get("run_type") == "aggregate" and run.get("aggregate_name") != wanted


def time_us(run, name, program):
    # Warm runs do no I/O: CPU time leaves out the time the thread waited for
    # one of the two shared cores. Cold runs and imports wait on the disk:
    # wall-clock. Other programs' benchmarks are in-memory: CPU time.
    # basex_query_bench: the work happens in the BaseX server process.
    waits = (name.endswith("/cold") or name.startswith(("BM_Import/", "BM_ImportFiles/",
                                                        "BM_ParseOnly/"))
             or program.startswith("basex_query_bench"))
    clock = "real_time" if waits else "cpu_time"
    return run[clock] * UNIT_TO_US.get(run.get("time_unit", "ns"), 1e-3)


def load_pose_search(results_dir):
    """(name -> run, file -> load average at its start) of pose_search_bench.json (the default
    run and the shared CMU set) and pose_search_large.json (MOCAPDB_BENCH_LARGE=1: 10M frames,
    HNSW at 1M; it wins on a name in both)."""
    runs, loads = {}, {}
    for file in POSE_SEARCH_FILES:
        try:
            with open(os.path.join(results_dir, file)) as f:
                data = json.load(f)
        except (OSError, json.JSONDecodeError):
            continue
        loads[file] = data.get("context", {}).get("load_avg")
        for run in data.get("benchmarks", []):
            if run.get("run_type") != "aggregate":
                runs[run["name"]] = run
    return runs, loads


def cpu_us(run, key="cpu_time"):
    return run[key] * UNIT_TO_US[run["time_unit"]]


def split(name):
    """("Get", ["mocapdb", "FullAccess", ...]) of "BM_Get/mocapdb/FullAccess/..."."""
    parts = name.split("/")
    return parts[0][3:] if parts[0].startswith("BM_") else parts[0], parts[1:]


def us(runs, name):
    record = runs.get(name)
    return None if record is None else record["us"]


def get_name(workload, engine, layout, shape, part, cache="warm"):
    layout = "floor" if engine == "memcpy" else layout
    return f"BM_{workload}/{engine}/{layout}/{shape}/{part}/{cache}"


def target_get(runs, engine, layout, part, cache="warm"):
    """The time of one get of the 4,000 x 38 motions the issue 7 and 14 targets are about."""
    return us(runs, get_name("Get", engine, layout, TARGET_SHAPE, part, cache))


def best_of(runs, names):
    """(engine, us) of the fastest among {engine: benchmark name}, or (None, None)."""
    timed = [(us(runs, n), e) for e, n in names.items() if us(runs, n) is not None]
    return (min(timed)[1], min(timed)[0]) if timed else (None, None)


def load_of(contexts, program):
    load = contexts.get(program, {}).get("load_avg")
    return ", ".join(f"{x:.2f}" for x in load) if load else "not recorded"
