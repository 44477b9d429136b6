"""Issue 7's and issue 14's targets on the 4,000 x 38 motions, and every get beside them."""

from reporting.engines import BASELINES, ENGINES, STORED, TARGET_LAYOUTS
from reporting.results import TARGET_SHAPE, load_of, target_get, us
from reporting.text import (data, fmt_ratio, fmt_us, meets, prose, ratio, table, verdict,
                            with_ratio)

TARGETS = data("targets")
COLD = TARGETS["cold"]
PARTS = COLD["parts"]


def targets_section(runs, contexts):
    if not any(k.startswith("BM_Get/") and f"/{TARGET_SHAPE}/" in k for k in runs):
        return ""
    floor = {p: target_get(runs, "memcpy", "", p) for p in PARTS}
    checks = [check_row(runs, check) for check in TARGETS["issue7"]]
    return "".join([prose("targets/intro"), "\n",
                    table(["workload", "target", "measured", "verdict"],
                          [row for row in checks if row]),
                    cold_targets_text(runs, contexts),
                    every_get_tables(runs, floor), value_copy_text(runs, floor),
                    major_order_text(runs, floor), views_text(runs)])


def check_row(runs, check):
    """One row of the issue 7 table from its entry in targets.toml, or None to leave it out."""
    numerator, denominator = us(runs, check["numerator"]), us(runs, check["denominator"])
    if check.get("only_when_measured") and not (numerator and denominator):
        return None
    r = ratio(numerator, denominator)
    reference = us(runs, check["reference"]) if "reference" in check else None
    fields = dict(ratio=fmt_ratio(r), numerator=fmt_us(numerator),
                  denominator=fmt_us(denominator),
                  denominator_to_reference=fmt_ratio(ratio(denominator, reference)))
    return (check["workload"], check["target"].format(**fields),
            check.get("measured", "{ratio}").format(**fields), verdict(meets(r, check)))


def cold_targets_text(runs, contexts):
    """Issue 14's cold-read targets, each beside the disk's own pread of the same bytes."""
    mine = target_get(runs, "mocapdb", "FullAccess", "all", "cold")
    if disk_read(runs, "all") is None and mine is None:
        return ""
    rows = []
    for part in PARTS:
        for layout in TARGET_LAYOUTS:
            rows.append(cold_row(runs, f"`{part}` cold, {layout}", COLD["same_layout"], part,
                                 target_get(runs, "mocapdb", layout, part, "cold"),
                                 [(e, layout) for e in BASELINES]))
    rows.append(cold_row(runs, COLD["one_joint"]["workload"], COLD["one_joint"], "joint",
                         target_get(runs, "mocapdb", "ByJoint", "joint", "cold"),
                         [(e, layout) for e in BASELINES for layout in TARGET_LAYOUTS]))
    for part in COLD["disk"]["parts"]:
        for layout in TARGET_LAYOUTS:
            rows.append(disk_row(runs, f"`{part}` cold, {layout}, to the disk", part,
                                 target_get(runs, "mocapdb", layout, part, "cold")))
    date = contexts.get("paper_targets_bench", {}).get("date", "at an unrecorded time")
    return "\n" + prose("targets/cold", repetitions=COLD["repetitions"],
                        load=load_of(contexts, "paper_targets_bench"), date=date) + "\n" + table(
        ["workload", "target", "mocapdb", "disk: one pread / 64 KiB preads", "verdict"], rows)


def cold_row(runs, workload, rule, part, mine, candidates):
    """mocapdb's cold get against the fastest of the (engine, layout) candidates; the engine is
    named with its layout when the candidates span layouts."""
    spans_layouts = len({layout for _, layout in candidates}) > 1
    found = [(target_get(runs, e, layout, part, "cold"), f"`{e}` {layout}" if spans_layouts else e)
             for e, layout in candidates if target_get(runs, e, layout, part, "cold")]
    best, engine = min(found) if found else (None, None)
    return (workload, rule["target"].format(engine=engine, best=fmt_us(best)), fmt_us(mine),
            f"{fmt_us(disk_read(runs, part))} / {fmt_us(disk_read(runs, part, '-64k'))}",
            verdict(meets(ratio(mine, best), rule)))


def disk_row(runs, workload, part, mine):
    """mocapdb's cold get against the better of the disk's two reads of the same bytes."""
    floors = [f for f in (disk_read(runs, part), disk_read(runs, part, "-64k")) if f]
    floor = min(floors) if floors else None
    rule = COLD["disk"]
    return (workload, rule["target"].format(floor=fmt_us(floor)), fmt_us(mine),
            f"{fmt_us(disk_read(runs, part))} / {fmt_us(disk_read(runs, part, '-64k'))}",
            verdict(meets(ratio(mine, floor), rule)))


def disk_read(runs, part, reads=""):
    return us(runs, f"BM_ColdRead/disk-pread{reads}/floor/{TARGET_SHAPE}/{part}/cold")


def every_get_tables(runs, floor):
    """One table per part and cache: every engine in every layout, warm with its ratio to
    memcpy of the same bytes."""
    text = []
    for cache in ("warm", "cold"):
        for part in PARTS:
            rows = [[layout] + [get_cell(runs, e, layout, part, cache, floor[part])
                                for e in STORED] for layout in TARGET_LAYOUTS]
            heading = (prose("targets/warm-part", part=part, memcpy=fmt_us(floor[part]))
                       if cache == "warm" else
                       prose("targets/cold-part", part=part, repetitions=COLD["repetitions"],
                             disk=fmt_us(disk_read(runs, part))))
            text += ["\n", heading, "\n", table(["layout"] + [f"`{e}`" for e in STORED], rows)]
    return "".join(text)


def get_cell(runs, engine, layout, part, cache, floor):
    value = target_get(runs, engine, layout, part, cache)
    return with_ratio(value, floor) if cache == "warm" else fmt_us(value)


def value_copy_text(runs, floor):
    rows = []
    for e in ENGINES:
        v = us(runs, f"BM_GetValue/{e}/FullAccess/{TARGET_SHAPE}/all/warm")
        if v is not None:
            rows.append((f"`{e}`", fmt_us(v), fmt_ratio(ratio(v, floor["all"])),
                         fmt_us(target_get(runs, e, "FullAccess", "all"))))
    if not rows:
        return ""
    return "\n" + prose("targets/value-copy") + "\n" + table(
        ["engine", "value copy", "x memcpy", "full get with deserialization"], rows)


def major_order_text(runs, floor):
    rows = []
    for layout in TARGET_LAYOUTS:
        joint_major = target_get(runs, "mocapdb", layout, "all:joint-major")
        if joint_major is not None:
            frame_major = target_get(runs, "mocapdb", layout, "all")
            rows.append((layout, with_ratio(frame_major, floor["all"]),
                         with_ratio(joint_major, floor["all"])))
    if not rows:
        return ""
    return "\n" + prose("targets/major-order") + "\n" + table(
        ["layout", "frame-major", "joint-major"], rows)


def views_text(runs):
    rows = []
    for layout in TARGET_LAYOUTS:
        cells = [us(runs, f"BM_{w}/mocapdb/{layout}/{TARGET_SHAPE}/joint/warm")
                 for w in ("View", "FindView", "ViewTouch")]
        if any(c is not None for c in cells):
            bdb = target_get(runs, "bdb-hash-4k", layout, "joint")
            rows.append([layout] + [fmt_us(c) for c in cells] +
                        [fmt_us(target_get(runs, "mocapdb", layout, "joint")), fmt_us(bdb),
                         fmt_ratio(ratio(bdb, cells[0]))])
    if not rows:
        return ""
    return "\n" + prose("targets/views") + "\n" + table(
        ["layout", "View", "Find + View", "Find + View + read", "mocapdb Get", "bdb-hash-4k get",
         "BDB / View"], rows)
