"""The report's opening: the summary of the main numbers, the machine and the engines."""

import os
import re

from reporting.engines import BASELINES, ENGINE_TEXT, ENGINES, TARGET_LAYOUTS
from reporting.paths import RESULTS
from reporting.results import TARGET_SHAPE, best_of, get_name, target_get, us
from reporting.text import data, fmt_load, fmt_ratio, fmt_us, prose, ratio, table

PAPER = data("paper")


def summary_section(runs):
    items = [item for item in (whole_motion_item(runs), one_joint_item(runs), cold_item(runs),
                               view_item(runs), size_item(runs), table1_item(runs)) if item]
    return prose("overview/summary", items="".join(items)) if items else ""


def fastest_baseline(runs, layouts, part, cache="warm"):
    """(name, us) of the fastest baseline get of `part` among `layouts`; the name carries the
    layout when there are several."""
    return best_of(runs, {(f"{e} {layout}" if len(layouts) > 1 else e):
                          get_name("Get", e, layout, TARGET_SHAPE, part, cache)
                          for e in BASELINES for layout in layouts})


def whole_motion_item(runs):
    floor = target_get(runs, "memcpy", "floor", "all")
    mine = target_get(runs, "mocapdb", "FullAccess", "all")
    if not (floor and mine):
        return ""
    engine, best = fastest_baseline(runs, ["FullAccess"], "all")
    return prose("overview/summary-whole-motion", memcpy=fmt_us(floor), mocapdb=fmt_us(mine),
                 mocapdb_ratio=fmt_ratio(ratio(mine, floor)),
                 verify=fmt_us(target_get(runs, "mocapdb-verify", "FullAccess", "all")),
                 engine=engine, best=fmt_us(best), best_ratio=fmt_ratio(ratio(best, floor)),
                 paper_ms=next(p["ms"] for p in PAPER["fig4_quoted"] if p["joints"] == 38))


def one_joint_item(runs):
    joint = {layout: target_get(runs, "mocapdb", layout, "joint") for layout in TARGET_LAYOUTS}
    joint = {k: v for k, v in joint.items() if v is not None}
    if not joint:
        return ""
    layout = min(joint, key=joint.get)
    engine, best = fastest_baseline(runs, TARGET_LAYOUTS, "joint")
    return prose("overview/summary-one-joint", mocapdb=fmt_us(joint[layout]), layout=layout,
                 memcpy=fmt_us(target_get(runs, "memcpy", "floor", "joint")), engine=engine,
                 best=fmt_us(best),
                 bdb_hash=fmt_us(target_get(runs, "bdb-hash-4k", "FullAccess", "joint")))


def cold_item(runs):
    cold = target_get(runs, "mocapdb", "FullAccess", "all", "cold")
    if not cold:
        return ""
    engine, best = fastest_baseline(runs, ["FullAccess"], "all", "cold")
    return prose("overview/summary-cold", mocapdb=fmt_us(cold), engine=engine, best=fmt_us(best))


def view_item(runs):
    view = us(runs, f"BM_View/mocapdb/ByJoint/{TARGET_SHAPE}/joint/warm")
    if not view:
        return ""
    find_view = us(runs, f"BM_FindView/mocapdb/ByJoint/{TARGET_SHAPE}/joint/warm")
    return prose("overview/summary-view", view=fmt_us(view), find_view=fmt_us(find_view))


def size_item(runs):
    plain = runs.get("BM_Import/mocapdb/FullAccess/cmu-files/bvh")
    packed = runs.get("BM_Import/mocapdb/FullAccess+zstd/cmu-files/bvh")
    if not (plain and plain.get("db_per_input")):
        return ""
    if packed and packed.get("db_per_input"):
        return prose("overview/summary-size-with-zstd", plain=f"{plain['db_per_input']:.2f}",
                     zstd=f"{packed['db_per_input']:.2f}")
    return prose("overview/summary-size", plain=f"{plain['db_per_input']:.2f}")


def table1_item(runs):
    totals = [r["us"] for k, r in runs.items()
              if k.startswith("select_bench:BM_Table1/") and r["us"]]
    if not totals:
        return ""
    paper = [row["total_ms"] for row in PAPER["table1"]]
    return prose("overview/summary-table1", fastest=fmt_us(min(totals)),
                 slowest=fmt_us(max(totals)), paper_fastest=f"{min(paper):,}",
                 paper_slowest=f"{max(paper):,}")


def machine_section(contexts):
    path = os.path.join(RESULTS, "machine.txt")
    raw = open(path).read() if os.path.exists(path) else ""
    rows = machine_rows(raw) + context_rows(contexts)
    return prose("overview/machine", table=table(["", ""], rows))


def machine_rows(raw):
    """The rows of bench/results/machine.txt (bench/run's record of the machine)."""
    info = {}
    for key in ["date", "commit", "kernel", "compiler", "bench dir filesystem", "build_seconds",
                "bench_seconds"]:
        m = re.search(rf"^{re.escape(key)}: (.*)$", raw, re.M)
        info[key] = m.group(1).strip() if m else "?"
    lscpu = dict((k.strip(), v.strip()) for k, v in
                 (line.split(":", 1) for line in raw.splitlines() if ":" in line))
    mem = re.search(r"^Mem:\s+(\S+)", raw, re.M)
    caches = {m.group(1): int(m.group(2)) for m in
              re.finditer(r"^(LEVEL\d_(?:D)?CACHE_SIZE)\s+(\d+)", raw, re.M)}

    def cache(key, name):
        return (lscpu[name] if name in lscpu else
                f"{caches[key] // 1024} KiB" if caches.get(key) else "?")

    virtual = "hypervisor" in lscpu.get("Flags", "").split()
    return [
        ("CPU", f"{lscpu.get('Model name', '?')}, {lscpu.get('CPU(s)', '?')} CPUs, "
                f"{lscpu.get('Thread(s) per core', '?')} thread(s) per core"),
        ("Caches (as the CPU reports them)",
         f"L1d {cache('LEVEL1_DCACHE_SIZE', 'L1d cache')}, "
         f"L2 {cache('LEVEL2_CACHE_SIZE', 'L2 cache')}, "
         f"L3 {cache('LEVEL3_CACHE_SIZE', 'L3 cache')}"),
        ("Memory", mem.group(1) if mem else "?"),
        ("Kernel", info["kernel"]),
        ("Compiler", info["compiler"]),
        ("Virtual machine", lscpu.get("Hypervisor vendor", "yes (cpuid hypervisor flag)")
         if virtual else "not reported"),
        ("Benchmark files on", info["bench dir filesystem"]),
        ("Run", f"{info['date']}, commit {info['commit']}"),
        ("Time", f"build {info['build_seconds']} s, benchmarks {info['bench_seconds']} s"),
    ]


def context_rows(contexts):
    """The rows from the benchmark programs' own JSON contexts."""
    rows = []
    loads = [f"{p}: {fmt_load(c['load_avg'])}" for p, c in sorted(contexts.items())
             if c.get("load_avg")]
    if loads:
        rows.append(("Load average at each program's start", "; ".join(loads)))
    if any(c.get("library_build_type") == "debug" for c in contexts.values()):
        rows.append(("Google Benchmark library",
                     prose("overview/machine-debug-library").rstrip("\n")))
    return rows


def engines_section(runs):
    rows = []
    for engine in ENGINES:
        label = next((record.get("label", "") for record in
                      (runs.get(get_name("Get", engine, layout, TARGET_SHAPE, "all"))
                       for layout in ("FullAccess", "floor")) if record), "")
        page = re.search(r"page=(\d+)B", label)
        cache = re.search(r"cache=(\d+)MiB", label)
        rows.append((f"`{engine}`", ENGINE_TEXT[engine],
                     f"{int(page.group(1)) // 1024} KB" if page else "-",
                     f"{cache.group(1)} MiB" if cache else "-"))
    return prose("overview/engines", table=table(
        ["engine", "what", "page", "cache (effective, as the engine reports it)"], rows))
