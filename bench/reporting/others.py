"""The sections without targets: the other programs' results, the skipped benchmarks, the
Python module's benchmarks and its training loader's, what is comparable with the paper and how
to reproduce."""

import os

from reporting.paths import RESULTS
from reporting.text import fmt_us, prose, table

# Programs with sections of their own (pose_search_*: the hand-written "Pose search" section).
OWN_SECTIONS = ("paper_", "import_breakdown_bench", "sample_bench", "basex_query_bench",
                "pose_search_", "remote_read_bench")
NOT_COUNTERS = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
                "iterations", "real_time", "cpu_time", "time_unit", "family_index",
                "per_family_instance_index", "program", "us", "label", "error_occurred",
                "error_message", "aggregate_name", "aggregate_unit"}


def others_section(runs):
    programs = sorted({r["program"] for r in runs.values()
                       if not r["program"].startswith(OWN_SECTIONS)})
    text = []
    for program in programs:
        rows = [(f"`{k.split(':', 1)[1]}`", fmt_us(r["us"]) if r["us"] is not None else
                 "skipped: " + r.get("error_message", ""),
                 " ".join(x for x in (r.get("label", ""), counters_text(r)) if x))
                for k, r in sorted(runs.items()) if r["program"] == program]
        if rows:
            text += ["\n", prose("others/program", program=program), "\n",
                     table(["benchmark", "time", "counters"], rows)]
    if not text:
        return ""
    return prose("others/others") + "\n" + "".join(text)


def counters_text(record):
    parts = []
    for key, value in record.items():
        if key in NOT_COUNTERS or not isinstance(value, (int, float)):
            continue
        if key == "bytes_per_second":
            parts.append(f"{value / 1e9:.2f} GB/s")
        else:
            parts.append(f"{key}={value:.4g}")
    return ", ".join(parts)


def skipped_section(runs):
    rows = [(f"`{k}`", r.get("error_message", "")) for k, r in sorted(runs.items())
            if r.get("error_occurred")]
    if not rows:
        return ""
    return prose("others/skipped") + "\n" + table(["benchmark", "reason"], rows)


def training_section():
    """Training windows through a DataLoader (bench/python/training_loader_bench.py)."""
    path = os.path.join(RESULTS, "training_loader_bench.md")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        return prose("others/training") + "\n" + f.read()


def python_section():
    """The Python module's benchmarks (bench/python/python_bench.py, run by bench/run)."""
    path = os.path.join(RESULTS, "python_bench.md")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        return prose("others/python") + "\n" + f.read()
