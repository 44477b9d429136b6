"""The engines of the paper_* benchmarks and the layouts they store (engines.toml)."""

from reporting.text import data

_ENGINES = data("engines")

ENGINES = [e["name"] for e in _ENGINES["engine"]]
ENGINE_TEXT = {e["name"]: e["what"] for e in _ENGINES["engine"]}
ENGINE_COLORS = {**{e["name"]: e["color"] for e in _ENGINES["engine"]},
                 **_ENGINES["extra_colors"]}
PALETTE = _ENGINES["plots"]["palette"]
FLOOR = "memcpy"
OURS = ("mocapdb", "mocapdb-verify")
BASELINES = tuple(e for e in ENGINES if e != FLOOR and e not in OURS)
STORED = [e for e in ENGINES if e != FLOOR]  # the columns of every get table
LAYOUTS = ["FullAccess", "ByFrame:10", "ByFrame:200", "ByJoint", "ByJointAndFrame:200"]
# The layouts the issue 7 and issue 14 targets compare (ByFrame:10 only in the range run).
TARGET_LAYOUTS = ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200")


def engine_order(engine):
    """The position of `engine` (or of the engine it is a variant of, `name@cache`) in the
    report's column order; unknown engines last."""
    engine = engine.split("@")[0]
    return ENGINES.index(engine) if engine in ENGINES else 99
