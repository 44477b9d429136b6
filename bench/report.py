#!/usr/bin/env python3
"""Writes bench/REPORT.md and bench/plots/*.png from bench/results/*.json.

Run by bench/run after the benchmarks; can be rerun alone:
    python3 bench/report.py
Python 3.11 standard library only; plots with gnuplot (pngcairo if present, else png).
This file only joins the sections, in the report's order. The sections are written by the
modules of bench/reporting/ from the targets and the paper's numbers in
bench/reporting/*.toml and the prose in bench/reporting/prose/*.md. Sections of the existing
REPORT.md that no generator writes (hand-written measurements) are kept, each after the
section it followed.
"""

import os

from reporting import (figures, imports, lossy, others, overview, pose_search, remote, sampling, scale,
                       table1, targets)
from reporting.merge import with_hand_written
from reporting.paths import REPORT, RESULTS
from reporting.results import load_results
from reporting.text import prose


def sections(runs, contexts):
    """Every generated section, in the report's order; an empty one is left out."""
    return [
        prose("overview/header"),
        overview.summary_section(runs),
        overview.machine_section(contexts),
        overview.engines_section(runs),
        targets.targets_section(runs, contexts),
        figures.fig4_section(runs),
        figures.range_section(runs),
        table1.table1_section(runs),
        table1.basex_section(runs, contexts),
        table1.basex_large_section(runs, contexts),
        imports.import_section(runs),
        imports.import_breakdown_section(runs),
        scale.scale_section(runs, contexts),
        sampling.sampling_section(runs),
        lossy.lossy_section(),
        remote.remote_section(runs, contexts),
        others.others_section(runs),
        others.skipped_section(runs),
        others.python_section(),
        others.training_section(),
        pose_search.pose_search_section(),
        prose("others/comparability"),
        prose("others/reproduce"),
    ]


def main():
    runs, contexts = load_results(RESULTS)
    text = "\n".join(s for s in sections(runs, contexts) if s)
    if os.path.exists(REPORT):
        with open(REPORT) as f:
            text = with_hand_written(text, f.read())
    with open(REPORT, "w") as f:
        f.write(text)
    print(f"report.py: wrote {REPORT} from {len(runs)} benchmark results")


if __name__ == "__main__":
    main()
