"""Issue 27's lossy encoding: the tables `build/bench/lossy_bench` printed into
bench/results/lossy_bench.txt (one run; the machine's load before it in lossy_bench.load) and
the first answers of bench/lossy/first_answers.sh (bench/results/lossy_first_answers.txt)."""

import os

from reporting.paths import RESULTS
from reporting.text import prose


def read(name):
    path = os.path.join(RESULTS, name)
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return f.read().strip()


def lossy_section():
    tables = read("lossy_bench.txt")
    if tables is None:
        return prose("lossy/not-run")
    load = (read("lossy_bench.load") or "").splitlines()
    answers = (read("lossy_first_answers.txt") or "not run").splitlines()
    return prose("lossy/section", tables=tables, load=load[0].strip() if load else "unknown",
                 answers="\n".join(answers[:-1]), answers_summary=answers[-1])
