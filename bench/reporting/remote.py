"""Reading a database by URL (issue 30): requests, bytes, round trips and time per operation."""

from reporting.results import UNIT_TO_US, load_of
from reporting.text import fmt_us, prose, table

PROGRAM = "remote_read_bench"
OPERATIONS = [("open", "open"), ("find", "Find"), ("get_one_joint", "Find + one joint's view"),
              ("get_motion", "Find + whole motion")]
COUNTS = [100, 10000, 100000]
DELAYS = [0, 20]


def run_of(runs, operation, motions, delay):
    return runs.get(f"{PROGRAM}:remote/{operation}/motions:{motions}/delay_ms:{delay}")


def clock_us(run, key):
    return None if run is None else run[key] * UNIT_TO_US.get(run.get("time_unit", "ns"), 1e-3)


def counters(run):
    if run is None:
        return "-", "-", "-"
    return (f"{run['requests']:.1f}", f"{run['round_trips']:.1f}", f"{run['KiB']:.0f}")


def remote_section(runs, contexts):
    if not any(k.startswith(f"{PROGRAM}:") for k in runs):
        return ""
    rows = []
    for operation, label in OPERATIONS:
        for motions in COUNTS:
            rows.append(row(label, f"{motions:,}", [run_of(runs, operation, motions, d)
                                                    for d in DELAYS]))
    for operation, label in [("phase_query", "PhaseQuery (open the index + evaluate)"),
                             ("match", "match (open the pose index + search)")]:
        rows.append(row(label, "100 (annotated)",
                        [run_of(runs, operation, 100, d) for d in DELAYS]))
    return "".join([prose("remote/remote", load=load_of(contexts, PROGRAM)),
                    table(["operation", "motions", "requests", "round trips", "KiB received",
                           "real time, 0 ms added", "CPU time, 0 ms", "real time, 20 ms added"],
                          rows),
                    prose("remote/notes"), "\n"])


def row(label, motions, by_delay):
    requests, round_trips, kib = counters(by_delay[0])
    return [label, motions, requests, round_trips, kib, fmt_us(clock_us(by_delay[0], "real_time")),
            fmt_us(clock_us(by_delay[0], "cpu_time")), fmt_us(clock_us(by_delay[1], "real_time"))]
