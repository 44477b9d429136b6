"""Where the report reads and writes, all inside bench/."""

import os

BENCH = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RESULTS = os.path.join(BENCH, "results")
PLOTS = os.path.join(BENCH, "plots")
REPORT = os.path.join(BENCH, "REPORT.md")
