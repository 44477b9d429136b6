#!/usr/bin/env python3
"""Writes bench/REPORT.md and bench/plots/*.png from bench/results/*.json.

Sections of the existing REPORT.md that no generator writes (hand-written
measurements) are kept, each after the section it followed.
Python 3 standard library only; plots with gnuplot (pngcairo if present,
else png). Run by bench/run after the benchmarks; can be rerun alone:
    python3 bench/report.py
Benchmark names follow bench/baselines/harness.h:
    BM_<workload>/<engine>/<layout>/<shape>/<part>[/<warm|cold>]
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "results")
PLOTS = os.path.join(HERE, "plots")
REPORT = os.path.join(HERE, "REPORT.md")

ENGINES = ["memcpy", "mocapdb", "mocapdb-verify", "bdb-hash-4k", "bdb-hash-64k",
           "bdb-btree-4k", "bdb-btree-64k", "tc-hash", "lmdb"]
ENGINE_TEXT = {
    "memcpy": "memcpy of the returned bytes, source in memory (the floor; a joint subset is copied joint by joint from a joint-major copy)",
    "mocapdb": "mocapdb Database::Find + Database::Get, checksum verification off",
    "mocapdb-verify": "the same, verification on",
    "bdb-hash-4k": "Berkeley DB 5.3 hash, 4 KB pages (the paper's engine, default page size)",
    "bdb-hash-64k": "Berkeley DB 5.3 hash, 64 KB pages (largest page size)",
    "bdb-btree-4k": "Berkeley DB 5.3 B-tree, 4 KB pages",
    "bdb-btree-64k": "Berkeley DB 5.3 B-tree, 64 KB pages",
    "tc-hash": "Tokyo Cabinet 1.4 hash (the paper's second engine), xmsiz = file size",
    "lmdb": "LMDB 0.9 (pointer into its map; the decoder copies from it)",
}
LAYOUTS = ["FullAccess", "ByFrame:10", "ByFrame:200", "ByJoint", "ByJointAndFrame:200"]
TABLE1 = [  # the paper's Table 1: condition, results, eager ms, iterations, lazy ms, total ms
    ("ForwardD", None, 79, 133, 7, 106, 220),
    ("ForwardD", "Rhand", 52, 3410, 8, 908, 1047),
    ("ForwardD", "Lhand", 27, 3342, 3, 626, 694),
    ("BackwardD", None, 24, 125, 4, 110, 178),
    ("BackwardD", "Rhand", 21, 1150, 4, 339, 438),
    ("BackwardD", "Lhand", 3, 1129, 1, 935, 1052),
    ("StillD", None, 26, 128, 8, 116, 256),
    ("StillD", "Rhand", 24, 1248, 8, 515, 687),
    ("StillD", "Lhand", 2, 1220, 1, 1225, 1235),
]
UNIT_TO_US = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
ENGINE_COLORS = {
    "memcpy": "#000000", "mocapdb": "#d62728", "mocapdb-verify": "#ff9896",
    "bdb-hash-4k": "#1f77b4", "bdb-hash-64k": "#17becf", "bdb-btree-4k": "#2ca02c",
    "bdb-btree-64k": "#98df8a", "tc-hash": "#9467bd", "lmdb": "#ff7f0e",
    "bdb-hash-4k@16MiB": "#8c564b",
}
PALETTE = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#000000"]


# --- loading ----------------------------------------------------------------

def base_name(name):
    """The benchmark name without Google Benchmark's suffixes."""
    return re.sub(r"(/(iterations|min_time|repeats|threads):[^/]+|/real_time|/manual_time)+"
                  r"(_(mean|median|stddev|cv|min))?$", "", name)


def load_results():
    runs, contexts = {}, {}
    if not os.path.isdir(RESULTS):
        return runs, contexts
    for file in sorted(os.listdir(RESULTS)):
        if not file.endswith(".json"):
            continue
        program = file[:-5]
        try:
            with open(os.path.join(RESULTS, file)) as f:
                data = json.load(f)
        except (OSError, json.JSONDecodeError) as error:
            print(f"report.py: skipping {file}: {error}", file=sys.stderr)
            continue
        contexts[program] = data.get("context", {})
        for run in data.get("benchmarks", []):
            # Warm benchmarks of the paper programs run a few repetitions and
            # report aggregates: the least ("min") is the one least disturbed by
            # the other work on the machine. Other aggregates are left out.
            # Cold gets of paper_targets_bench run several repetitions too and
            # report the median one: a cold get waits on a disk the other
            # work shares, so its least is luck and its median the estimate.
            name = base_name(run.get("run_name", run["name"]))
            wanted = "median" if name.endswith("/cold") else "min"
            if run.get("run_type") == "aggregate" and run.get("aggregate_name") != wanted:
                continue
            record = dict(run)
            record["program"] = program
            if run.get("error_occurred"):
                record["us"] = None
            else:
                # Warm runs do no I/O: CPU time leaves out the time the thread waited
                # for one of the two shared cores. Cold runs and imports wait on the
                # disk: wall-clock. Other programs' benchmarks are in-memory: CPU time.
                # basex_query_bench: the work happens in the BaseX server process.
                waits = (name.endswith("/cold") or name.startswith(
                    ("BM_Import/", "BM_ImportFiles/", "BM_ParseOnly/"))
                         or program.startswith("basex_query_bench"))
                clock = "real_time" if waits else "cpu_time"
                record["us"] = run[clock] * UNIT_TO_US.get(run.get("time_unit", "ns"), 1e-3)
            # Names are unique among the paper_* programs; another program's
            # names may repeat ours (BM_Get, BM_View), so they carry its name.
            runs[name if program.startswith("paper_") else f"{program}:{name}"] = record
    return runs, contexts


def split(name):
    parts = name.split("/")
    return parts[0][3:] if parts[0].startswith("BM_") else parts[0], parts[1:]


def us(runs, name):
    record = runs.get(name)
    return None if record is None else record["us"]


def get_name(workload, engine, layout, shape, part, cache="warm"):
    layout = "floor" if engine == "memcpy" else layout
    return f"BM_{workload}/{engine}/{layout}/{shape}/{part}/{cache}"


# --- formatting -------------------------------------------------------------

def fmt_us(value):
    if value is None:
        return "-"
    if value >= 10000:
        return f"{value / 1000:.1f} ms"
    if value >= 100:
        return f"{value:.0f} us"
    if value >= 1:
        return f"{value:.2f} us"
    return f"{value * 1000:.0f} ns"


def fmt_ratio(value):
    if value is None:
        return "-"
    return f"{value:.2f}x" if value < 100 else f"{value:.0f}x"


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def with_ratio(value, floor):
    r = ratio(value, floor)
    return fmt_us(value) + ("" if r is None else f" ({fmt_ratio(r)})")


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n" + "\n".join(lines) + "\n\n"


def error_of(runs, name):
    record = runs.get(name)
    if record and record.get("error_occurred"):
        return record.get("error_message", "error")
    return None


def verdict(ok):
    return "-" if ok is None else ("met" if ok else "**missed**")


# --- plots ------------------------------------------------------------------

def gnuplot_terminal():
    try:
        out = subprocess.run(["gnuplot", "-e", "set terminal"], capture_output=True, text=True,
                             timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        return None
    text = out.stdout + out.stderr
    if "pngcairo" in text:
        return "pngcairo size 900,560 noenhanced font ',10'"
    if re.search(r"^\s*png\s", text, re.M):
        return "png size 900,560 noenhanced"
    return None


def plot(file, title, xlabel, ylabel, series, logx=True, logy=True):
    """series: list of (title, [(x, y)], dashed[, color]). Returns the PNG path or None."""
    series = [(s[0], s[1], s[2], s[3] if len(s) > 3 else i) for i, s in enumerate(series) if s[1]]
    terminal = gnuplot_terminal()
    if terminal is None or not series:
        return None
    os.makedirs(PLOTS, exist_ok=True)
    out = os.path.join(PLOTS, file)
    with tempfile.TemporaryDirectory() as tmp:
        lines = [f"set terminal {terminal}", f"set output '{out}'", f"set title '{title}'",
                 f"set xlabel '{xlabel}'", f"set ylabel '{ylabel}'", "set key outside right",
                 "set grid", "set autoscale xfix"]
        if logx:
            lines.append("set logscale x")
        if logy:
            lines.append("set logscale y")
        plots = []
        for i, (name, points, dashed, color) in enumerate(series):
            data = os.path.join(tmp, f"s{i}.dat")
            with open(data, "w") as f:
                for x, y in points:
                    f.write(f"{x} {y}\n")
            rgb = ENGINE_COLORS.get(name, PALETTE[color % len(PALETTE)])
            style = f"linespoints lw 2 dt {2 if dashed else 1} lc rgb '{rgb}' pt {color % 13 + 1}"
            plots.append(f"'{data}' using 1:2 with {style} title '{name}'")
        lines.append("plot " + ", ".join(plots))
        script = os.path.join(tmp, "plot.gp")
        with open(script, "w") as f:
            f.write("\n".join(lines) + "\n")
        result = subprocess.run(["gnuplot", script], capture_output=True, text=True)
        if result.returncode != 0:
            print(f"report.py: gnuplot failed for {file}: {result.stderr}", file=sys.stderr)
            return None
    return out


def image(path, alt):
    if path is None:
        return "(plot not drawn: gnuplot or data missing)\n"
    return f"![{alt}](plots/{os.path.basename(path)})\n"


# --- sections ---------------------------------------------------------------

def best_of(runs, names):
    """(engine, us) of the fastest among {engine: benchmark name}, or (None, None)."""
    timed = [(us(runs, n), e) for e, n in names.items() if us(runs, n) is not None]
    return (min(timed)[1], min(timed)[0]) if timed else (None, None)


def summary_section(runs):
    shape = "4000x38"
    get = lambda e, layout, part, cache="warm": us(runs, get_name("Get", e, layout, shape, part, cache))
    baselines = [e for e in ENGINES if e not in ("memcpy", "mocapdb", "mocapdb-verify")]
    layouts = ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200")
    lines = []
    floor = get("memcpy", "floor", "all")
    mine = get("mocapdb", "FullAccess", "all")
    if floor and mine:
        engine, best = best_of(runs, {e: get_name("Get", e, "FullAccess", shape, "all")
                                      for e in baselines})
        lines.append(f"- Whole 4,000 x 38 motion, warm, FullAccess: memcpy {fmt_us(floor)}, mocapdb "
                     f"{fmt_us(mine)} ({fmt_ratio(ratio(mine, floor))}), with verification "
                     f"{fmt_us(get('mocapdb-verify', 'FullAccess', 'all'))}; fastest baseline "
                     f"`{engine}` {fmt_us(best)} ({fmt_ratio(ratio(best, floor))}); the paper "
                     f"quoted ~140 ms.")
    joint = {layout: get("mocapdb", layout, "joint") for layout in layouts}
    joint = {k: v for k, v in joint.items() if v is not None}
    if joint:
        layout = min(joint, key=joint.get)
        engine, best = best_of(runs, {f"{e} {l}": get_name("Get", e, l, shape, "joint")
                                      for e in baselines for l in layouts})
        lines.append(f"- One joint of 38 over 4,000 frames, warm: mocapdb {fmt_us(joint[layout])} "
                     f"({layout}), memcpy of that joint's 64 KB {fmt_us(get('memcpy', 'floor', 'joint'))}; "
                     f"fastest baseline `{engine}` {fmt_us(best)}; Berkeley DB hash FullAccess "
                     f"(the paper's setting) {fmt_us(get('bdb-hash-4k', 'FullAccess', 'joint'))}.")
    cold = get("mocapdb", "FullAccess", "all", "cold")
    if cold:
        engine, best = best_of(runs, {e: get_name("Get", e, "FullAccess", shape, "all", "cold")
                                      for e in baselines})
        lines.append(f"- Whole motion, cold (page cache dropped): mocapdb {fmt_us(cold)}, fastest "
                     f"baseline `{engine}` {fmt_us(best)}.")
    view = us(runs, f"BM_View/mocapdb/ByJoint/{shape}/joint/warm")
    if view:
        lines.append(f"- Zero-copy view of one joint: {fmt_us(view)} "
                     f"({fmt_us(us(runs, f'BM_FindView/mocapdb/ByJoint/{shape}/joint/warm'))} with "
                     f"the key lookup).")
    for corpus in ("cmu-files",):
        plain = runs.get(f"BM_Import/mocapdb/FullAccess/{corpus}/bvh")
        packed = runs.get(f"BM_Import/mocapdb/FullAccess+zstd/{corpus}/bvh")
        if plain and plain.get("db_per_input"):
            lines.append(f"- Database size for the shared CMU BVH files: "
                         f"{plain['db_per_input']:.2f} of the BVH text uncompressed"
                         + (f", {packed['db_per_input']:.2f} with zstd" if packed and
                            packed.get("db_per_input") else "") + ".")
    totals = [r for k, r in runs.items() if k.startswith("select_bench:BM_Table1/") and r["us"]]
    if totals:
        lines.append(f"- Table 1 end to end (query + selection + get): "
                     f"{fmt_us(min(r['us'] for r in totals))} to "
                     f"{fmt_us(max(r['us'] for r in totals))} per query; the paper: 178 to "
                     f"1,235 ms.")
    if not lines:
        return ""
    return "## Summary\n\n" + "\n".join(lines) + "\n\nEvery target is checked in the next sections.\n"


def machine_section(contexts):
    text = ["## Machine\n\n"]
    info = {}
    path = os.path.join(RESULTS, "machine.txt")
    raw = open(path).read() if os.path.exists(path) else ""
    for key in ["date", "commit", "kernel", "compiler", "bench dir filesystem", "build_seconds",
                "bench_seconds"]:
        m = re.search(rf"^{re.escape(key)}: (.*)$", raw, re.M)
        info[key] = m.group(1).strip() if m else "?"
    lscpu = {}
    for line in raw.splitlines():
        if ":" in line:
            k, v = line.split(":", 1)
            lscpu[k.strip()] = v.strip()
    mem = re.search(r"^Mem:\s+(\S+)", raw, re.M)
    caches = {m.group(1): int(m.group(2)) for m in
              re.finditer(r"^(LEVEL\d_(?:D)?CACHE_SIZE)\s+(\d+)", raw, re.M)}
    kib = lambda key, name: (f"{lscpu[name]}" if name in lscpu else
                             f"{caches[key] // 1024} KiB" if caches.get(key) else "?")
    virtual = "hypervisor" in lscpu.get("Flags", "").split()
    rows = [
        ("CPU", f"{lscpu.get('Model name', '?')}, {lscpu.get('CPU(s)', '?')} CPUs, "
                f"{lscpu.get('Thread(s) per core', '?')} thread(s) per core"),
        ("Caches (as the CPU reports them)",
         f"L1d {kib('LEVEL1_DCACHE_SIZE', 'L1d cache')}, L2 {kib('LEVEL2_CACHE_SIZE', 'L2 cache')}, "
         f"L3 {kib('LEVEL3_CACHE_SIZE', 'L3 cache')}"),
        ("Memory", mem.group(1) if mem else "?"),
        ("Kernel", info["kernel"]),
        ("Compiler", info["compiler"]),
        ("Virtual machine", lscpu.get("Hypervisor vendor", "yes (cpuid hypervisor flag)")
         if virtual else "not reported"),
        ("Benchmark files on", info["bench dir filesystem"]),
        ("Run", f"{info['date']}, commit {info['commit']}"),
        ("Time", f"build {info['build_seconds']} s, benchmarks {info['bench_seconds']} s"),
    ]
    loads = [f"{p}: {', '.join(f'{x:.2f}' for x in c.get('load_avg', []))}"
             for p, c in sorted(contexts.items()) if c.get("load_avg")]
    if loads:
        rows.append(("Load average at each program's start", "; ".join(loads)))
    debug = sorted(p for p, c in contexts.items() if c.get("library_build_type") == "debug")
    if debug:
        rows.append(("Google Benchmark library",
                     "Debian's libbenchmark reports itself as a debug build; it only runs the "
                     "timing loop, the code measured is our Release build"))
    text.append(table(["", ""], rows))
    text.append("Full `lscpu` and `free -h` output: `bench/results/machine.txt`.\n")
    return "".join(text)


def engines_section(runs):
    rows = []
    for engine in ENGINES:
        label = ""
        for layout in ("FullAccess", "floor"):
            record = runs.get(get_name("Get", engine, layout, "4000x38", "all"))
            if record:
                label = record.get("label", "")
                break
        page = re.search(r"page=(\d+)B", label)
        cache = re.search(r"cache=(\d+)MiB", label)
        rows.append((f"`{engine}`", ENGINE_TEXT[engine],
                     f"{int(page.group(1)) // 1024} KB" if page else "-",
                     f"{cache.group(1)} MiB" if cache else "-"))
    text = ["## Engines\n\n",
            "Every baseline stores exactly the paper's fragments (Section 3.1.1): one key per "
            "motion (FullAccess: header, bind pose, then every pose as root position + one "
            "quaternion per joint), per frame block (ByFrame:p), per joint (ByJoint; joint 0 "
            "carries the root position) or per joint and block, in a plain float32 "
            "serialization (`bench/baselines/paper_fragments.h`). A get reads the motion's "
            "entry, fetches exactly the fragments holding the requested frames and joints and "
            "deserializes them into the same `PoseBuffer` (frame-major `Quat` rotations and "
            "root positions) that mocapdb's `Database::Get` fills. Every get benchmark first "
            "reads each probe once and compares the numbers with the source motion; a wrong "
            "answer aborts that benchmark.\n\n",
            table(["engine", "what", "page", "cache (effective, as the engine reports it)"], rows),
            "\nBerkeley DB runs without an environment (a private cache in process memory, "
            "asked for twice the data plus 256 bytes per entry plus 64 MiB; BDB raises sizes under 500 MB by 25%, the "
            "table shows the effective size). Tokyo Cabinet's mapped region (xmsiz) is raised "
            "to the file size; LMDB's map is 64 GiB (sparse), its only cache is the OS page "
            "cache, like mocapdb's. Puts are not transactional in any engine (no write-ahead "
            "log); each store syncs at the end of its import.\n"]
    return "".join(text)


def fig4_section(runs):
    frames = [250, 500, 1000, 2000, 4000]
    joints = [1, 5, 10, 20, 38]
    present = [e for e in ENGINES if any(
        us(runs, get_name("Get", e, "FullAccess", f"{f}x{j}", "all")) for f in frames for j in joints)]
    if not present:
        return "## Figure 4\n\nNo results (paper_fig4_bench did not run).\n"
    text = ["## Figure 4: FullAccess get time over joints x frames\n\n",
            "20 motions per cell (generated, `SkeletonWithJoints(n)`), random keys, the whole "
            "motion with root positions into the caller's buffer; warm (every key read once "
            "before timing). Each cell: time per get and its ratio to memcpy of the same bytes in "
            "the same run. The paper (2008 laptop, Berkeley DB / Tokyo Cabinet): **4,000 frames "
            "of 1 joint ~20 ms, of 38 joints ~140 ms**.\n\n"]
    rows = []
    for j in joints:
        for f in frames:
            floor = us(runs, get_name("Get", "memcpy", "", f"{f}x{j}", "all"))
            row = [f"{f} x {j}"]
            for e in present:
                value = us(runs, get_name("Get", e, "FullAccess", f"{f}x{j}", "all"))
                row.append(fmt_us(value) if e == "memcpy" else with_ratio(value, floor))
            rows.append(row)
    text.append(table(["frames x joints"] + [f"`{e}`" for e in present], rows))
    text.append("\nAgainst the paper's two quoted points:\n\n")
    rows = []
    for j, paper_ms in ((1, 20), (38, 140)):
        for e in present:
            value = us(runs, get_name("Get", e, "FullAccess", f"4000x{j}", "all"))
            if value is not None:
                rows.append((f"4000 x {j}", f"`{e}`", fmt_us(value), f"{paper_ms} ms",
                             f"{paper_ms * 1000 / value:,.0f}x faster"))
    text.append(table(["cell", "engine", "here", "paper", "speed-up"], rows))
    cold_rows = []
    for j in joints:
        row = [f"4000 x {j}"]
        for e in present:
            if e == "memcpy":
                continue
            row.append(fmt_us(us(runs, get_name("Get", e, "FullAccess", f"4000x{j}", "all", "cold"))))
        cold_rows.append(row)
    text.append("\nCold (store reopened, its files dropped from the page cache with "
                "posix_fadvise before every get; 5 gets each):\n\n")
    text.append(table(["frames x joints"] + [f"`{e}`" for e in present if e != "memcpy"],
                      cold_rows))
    by_frames = [(e, [(f, us(runs, get_name("Get", e, "FullAccess", f"{f}x38", "all")))
                      for f in frames], False) for e in present]
    by_joints = [(e, [(j, us(runs, get_name("Get", e, "FullAccess", f"4000x{j}", "all")))
                      for j in joints], False) for e in present]
    clean = lambda s: [(t, [(x, y) for x, y in p if y], d) for t, p, d in s]
    text.append("\n" + image(plot("fig4_frames.png", "Figure 4: FullAccess get, 38 joints, warm",
                                  "frames", "microseconds per get", clean(by_frames)),
                             "Figure 4 by frames"))
    text.append(image(plot("fig4_joints.png", "Figure 4: FullAccess get, 4000 frames, warm",
                           "joints", "microseconds per get", clean(by_joints)),
                      "Figure 4 by joints"))
    return "".join(text)


COLD_REPETITIONS = 5
BASELINES = ("bdb-hash-4k", "bdb-hash-64k", "bdb-btree-4k", "bdb-btree-64k", "tc-hash", "lmdb")


def cold_targets_text(runs, shape, contexts):
    """Issue 14's cold-read targets, each beside the disk's own pread of the same bytes."""
    get = lambda e, layout, part: us(runs, get_name("Get", e, layout, shape, part, "cold"))
    disk_one = lambda part: us(runs, f"BM_ColdRead/disk-pread/floor/{shape}/{part}/cold")
    disk_64k = lambda part: us(runs, f"BM_ColdRead/disk-pread-64k/floor/{shape}/{part}/cold")
    disk = lambda part: f"{fmt_us(disk_one(part))} / {fmt_us(disk_64k(part))}"
    if disk_one("all") is None and get("mocapdb", "FullAccess", "all") is None:
        return ""
    rows = []
    layouts = ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200")
    for part in ("all", "joint", "frames:400"):
        for layout in layouts:
            mine = get("mocapdb", layout, part)
            found = [(get(e, layout, part), e) for e in BASELINES if get(e, layout, part)]
            best, engine = min(found) if found else (None, None)
            ok = None if mine is None or best is None else mine <= best
            rows.append((f"`{part}` cold, {layout}",
                         f"no slower than the best baseline (`{engine}`, {fmt_us(best)})",
                         fmt_us(mine), disk(part), verdict(ok)))
    mine = get("mocapdb", "ByJoint", "joint")
    found = [(get(e, layout, "joint"), f"`{e}` {layout}") for e in BASELINES for layout in layouts
             if get(e, layout, "joint")]
    best, which = min(found) if found else (None, None)
    rows.append(("`joint` cold, mocapdb ByJoint", f"faster than every baseline in every layout "
                 f"(fastest: {which}, {fmt_us(best)})", fmt_us(mine), disk("joint"),
                 verdict(None if mine is None or best is None else mine < best)))
    return ("\n### Issue 14 targets: cold reads\n\n"
            "Cold: the store reopened and its files dropped from the page cache before every get; "
            f"median of {COLD_REPETITIONS} repetitions of 5 gets, wall-clock. The floor is the "
            "disk's own speed for the same bytes: `BM_ColdRead/disk-pread`, one `pread` per "
            "contiguous run of a plain file holding them (frame-major rows and root positions, or "
            "one joint-major column), dropped from the page cache the same way, in the same run; "
            "`disk-pread-64k` reads the same runs in 64 KiB preads, the way an engine with 64 KB "
            "pages reads a value (on this virtio disk the kernel's readahead then keeps several "
            "requests in flight, and it is often the faster). "
            "The disk and the two cores may be shared with other work (load average at the "
            f"program's start: {load_of(contexts, 'paper_targets_bench')}; run "
            f"{contexts.get('paper_targets_bench', {}).get('date', 'at an unrecorded time')}, "
            "`build/bench/paper_targets_bench --benchmark_min_time=0.01`).\n\n" +
            table(["workload", "target", "mocapdb", "disk: one pread / 64 KiB preads", "verdict"],
                  rows))


def load_of(contexts, program):
    load = contexts.get(program, {}).get("load_avg")
    return ", ".join(f"{x:.2f}" for x in load) if load else "not recorded"


def targets_section(runs, contexts):
    shape = "4000x38"
    if not any(k.startswith("BM_Get/") and f"/{shape}/" in k for k in runs):
        return ""
    floor = {p: us(runs, get_name("Get", "memcpy", "", shape, p))
             for p in ("all", "joint", "frames:400")}
    get = lambda e, layout, part, cache="warm": us(runs, get_name("Get", e, layout, shape, part, cache))
    text = ["## Issue 7 targets: 4,000 x 38 motions in every mode\n\n",
            "8 generated motions of 4,000 frames x 38 joints (2.5 MB of poses each). "
            "`all`: the whole motion with root positions; `joint`: one random joint (1..37) over "
            "every frame, no root positions (64 KB); `frames:400`: 400 random consecutive "
            "frames, all joints and root positions (248 KB). Ratios are to memcpy of the same "
            "bytes in the same run.\n\n"]
    rows, checks = [], []
    mocapdb_full = get("mocapdb", "FullAccess", "all")
    mocapdb_verify = get("mocapdb-verify", "FullAccess", "all")
    lmdb_full = get("lmdb", "FullAccess", "all")
    r = ratio(mocapdb_full, floor["all"])
    checks.append(("whole motion, verification off", "<= 1.2x memcpy", fmt_ratio(r),
                   verdict(None if r is None else r <= 1.2)))
    r = ratio(mocapdb_verify, floor["all"])
    checks.append(("whole motion, verification on", "<= 1.5x memcpy", fmt_ratio(r),
                   verdict(None if r is None else r <= 1.5)))
    r = ratio(mocapdb_full, lmdb_full)
    checks.append(("whole motion, verification off", "no slower than LMDB (FullAccess get)",
                   f"{fmt_ratio(r)} of LMDB", verdict(None if r is None else r <= 1.0)))
    lmdb_value = us(runs, f"BM_GetValue/lmdb/FullAccess/{shape}/all/warm")
    r = ratio(mocapdb_full, lmdb_value)
    checks.append(("whole motion, verification off",
                   "(for information) vs LMDB's bare copy of the value, no deserialization",
                   f"{fmt_ratio(r)} of it", "-"))
    transpose = us(runs, f"BM_Transpose/floor/{shape}/all/warm")
    for layout in ("FullAccess", "ByJoint"):
        r = ratio(get("mocapdb", layout, "all"), transpose)
        checks.append((f"whole motion, frame-major ({layout}), verification off",
                       "(issue 14) within 5% of the bare transpose of the same bytes "
                       f"(`BM_Transpose`, {fmt_us(transpose)}, "
                       f"{fmt_ratio(ratio(transpose, floor['all']))} memcpy)",
                       f"{fmt_ratio(r)} of it", verdict(None if r is None else r <= 1.05)))
    r = ratio(get("mocapdb", "FullAccess", "all:joint-major"), floor["all"])
    checks.append(("whole motion, joint-major output (mocapdb's column order), verification off",
                   "(for information) <= 1.2x memcpy", fmt_ratio(r),
                   verdict(None if r is None else r <= 1.2)))
    for layout in ("ByJoint", "FullAccess"):
        for workload, what in (("View", "view"), ("FindView", "Find + view")):
            view = us(runs, f"BM_{workload}/mocapdb/{layout}/{shape}/joint/warm")
            bdb = get("bdb-hash-4k", layout, "joint")
            r = ratio(bdb, view)
            checks.append((f"zero-copy {what} of one joint ({layout})",
                           f">= 1000x faster than BDB hash {layout} get of that joint",
                           f"{fmt_ratio(r)} ({fmt_us(view)} vs {fmt_us(bdb)})",
                           verdict(None if r is None else r >= 1000)))
    mocapdb_joint = get("mocapdb", "ByJoint", "joint")
    for engine, need in (("bdb-hash-4k", 10), ("bdb-hash-64k", 10), ("bdb-btree-4k", 10),
                         ("lmdb", 2)):
        for layout in ("ByJoint", "FullAccess"):
            other = get(engine, layout, "joint")
            r = ratio(other, mocapdb_joint)
            checks.append((f"one joint of 38 (mocapdb ByJoint)",
                           f">= {need}x faster than `{engine}` {layout}",
                           fmt_ratio(r), verdict(None if r is None else r >= need)))
    lmdb_joint = get("lmdb", "ByJoint", "joint")
    if floor["joint"] and lmdb_joint:
        checks.append(("one joint of 38: memcpy of exactly that joint's 64 KB",
                       "(for information) the floor of any materializing get",
                       f"{fmt_us(floor['joint'])}; `lmdb` ByJoint is "
                       f"{fmt_ratio(ratio(lmdb_joint, floor['joint']))} of it, so no copying get "
                       f"can be more than {fmt_ratio(ratio(lmdb_joint, floor['joint']))} faster "
                       f"than it", "-"))
    for layout in ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200"):
        r = ratio(get("mocapdb", layout, "frames:400"), floor["frames:400"])
        checks.append((f"400-frame range ({layout})", "<= 1.2x memcpy of the frames returned",
                       fmt_ratio(r), verdict(None if r is None else r <= 1.2)))
    full_joint = get("mocapdb", "FullAccess", "joint")
    r = ratio(full_joint, mocapdb_joint)
    checks.append(("(issue 3) one joint, ByJoint vs FullAccess", ">= 20x faster", fmt_ratio(r),
                   verdict(None if r is None else r >= 20)))
    text.append(table(["workload", "target", "measured", "verdict"], checks))
    text.append(cold_targets_text(runs, shape, contexts))
    disk = {p: us(runs, f"BM_ColdRead/disk-pread/floor/{shape}/{p}/cold")
            for p in ("all", "joint", "frames:400")}
    for cache in ("warm", "cold"):
        for part in ("all", "joint", "frames:400"):
            rows = []
            for layout in ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200"):
                row = [layout]
                for e in ENGINES:
                    if e == "memcpy":
                        continue
                    value = get(e, layout, part, cache)
                    row.append(with_ratio(value, floor[part]) if cache == "warm" else fmt_us(value))
                rows.append(row)
            head = f"\n### `{part}`, {cache}" + (
                f" (memcpy: {fmt_us(floor[part])})" if cache == "warm" else
                " (store reopened and its pages dropped before each get; median of "
                f"{COLD_REPETITIONS} repetitions of 5 gets; the disk's own `pread` of the same "
                f"bytes: {fmt_us(disk[part])})")
            text.append(head + "\n\n")
            text.append(table(["layout"] + [f"`{e}`" for e in ENGINES if e != "memcpy"], rows))
    value_rows = []
    for e in ENGINES:
        v = us(runs, f"BM_GetValue/{e}/FullAccess/{shape}/all/warm")
        if v is not None:
            value_rows.append((f"`{e}`", fmt_us(v), fmt_ratio(ratio(v, floor["all"])),
                               fmt_us(get(e, "FullAccess", "all"))))
    if value_rows:
        text.append("\n### The engines alone: copying one whole FullAccess value\n\n"
                    "`BM_GetValue`: the engine copies the 2.5 MB value into a caller buffer "
                    "(BDB DB_DBT_USERMEM, TC tchdbget3, LMDB mdb_get + memcpy), no "
                    "deserialization; the floor of any design that stores a motion as one value "
                    "in that engine.\n\n")
        text.append(table(["engine", "value copy", "x memcpy", "full get with deserialization"],
                          value_rows))
    major_rows = []
    for layout in ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200"):
        joint_major = get("mocapdb", layout, "all:joint-major")
        if joint_major is not None:
            frame_major = get("mocapdb", layout, "all")
            major_rows.append((layout, with_ratio(frame_major, floor["all"]),
                               with_ratio(joint_major, floor["all"])))
    if major_rows:
        text.append("\n### mocapdb: frame-major against joint-major output (whole motion, warm)\n\n"
                    "The comparison above uses frame-major buffers, the paper's pose layout and "
                    "the only one the baselines' decoder fills; mocapdb stores joints as columns, "
                    "so joint-major output is its natural order.\n\n")
        text.append(table(["layout", "frame-major", "joint-major"], major_rows))
    view_rows = []
    for layout in ("FullAccess", "ByFrame:200", "ByJoint", "ByJointAndFrame:200"):
        cells = [us(runs, f"BM_{w}/mocapdb/{layout}/{shape}/joint/warm")
                 for w in ("View", "FindView", "ViewTouch")]
        if any(c is not None for c in cells):
            bdb = get("bdb-hash-4k", layout, "joint")
            view_rows.append([layout] + [fmt_us(c) for c in cells] +
                             [fmt_us(get("mocapdb", layout, "joint")), fmt_us(bdb),
                              fmt_ratio(ratio(bdb, cells[0]))])
    if view_rows:
        text.append("\n### Zero-copy views (mocapdb)\n\nOne joint over 4,000 frames. `View`: "
                    "`Database::Rotations` from a `MotionRef` found before; `Find + View`: the key "
                    "lookup too; `+ read`: then every quaternion summed. Beside them mocapdb's "
                    "materializing get and Berkeley DB hash's get of the same joint.\n\n")
        text.append(table(["layout", "View", "Find + View", "Find + View + read", "mocapdb Get",
                           "bdb-hash-4k get", "BDB / View"], view_rows))
    return "".join(text)


def range_section(runs):
    keys = [k for k in runs if k.startswith("BM_Range/")]
    if not keys:
        return ""
    shape = split(keys[0])[1][2]
    lengths = sorted({int(split(k)[1][3].split(":")[1]) for k in keys})
    get = lambda e, layout, n, cache: us(runs, get_name("Range", e, layout, shape, f"frames:{n}", cache))
    text = ["## Section 4.1.2: random frame ranges of one long motion\n\n",
            f"One generated motion of {shape.replace('x', ' frames x ')} joints (the paper used "
            "CMU 12_04, tai chi, 18,000+ frames), stored in each layout; each get asks for n "
            "consecutive frames at a random start, all joints and root positions. **First "
            "loads** = cold: the store reopened and its files dropped from the page cache "
            "before each get (the paper: \"the first loads of the motion took more time because "
            "the database cache was filled\"); **later loads** = warm. The paper saw FullAccess "
            "flat in n (the whole motion is rebuilt, then cut) and ByFrame:10 and ByFrame:200 "
            "linear in n.\n\n"]
    for cache, title in (("warm", "Later loads (warm)"), ("cold", "First loads (cold)")):
        rows = []
        for layout in LAYOUTS:
            for n in lengths:
                floor = get("memcpy", "", n, "warm")
                row = [layout, n]
                for e in ENGINES:
                    if e == "memcpy":
                        continue
                    value = get(e, layout, n, cache)
                    row.append(with_ratio(value, floor) if cache == "warm" else fmt_us(value))
                if any(c != "-" for c in row[2:]):
                    rows.append(row)
        text.append(f"\n### {title}\n\n")
        if cache == "warm":
            text.append("memcpy of the same frames: " + ", ".join(
                f"{n}: {fmt_us(get('memcpy', '', n, 'warm'))}" for n in lengths) + "\n\n")
        text.append(table(["layout", "frames"] + [f"`{e}`" for e in ENGINES if e != "memcpy"],
                          rows))
    for engine in ("mocapdb", "bdb-hash-4k", "lmdb"):
        series = []
        for color, layout in enumerate(LAYOUTS):
            for cache, dashed in (("warm", False), ("cold", True)):
                points = [(n, get(engine, layout, n, cache)) for n in lengths]
                series.append((f"{layout} {'first' if dashed else 'later'}",
                               [(x, y) for x, y in points if y], dashed, color))
        series.append(("memcpy", [(n, get("memcpy", "", n, "warm")) for n in lengths
                                  if get("memcpy", "", n, "warm")], False, len(LAYOUTS)))
        path = plot(f"range_{engine}.png",
                    f"Section 4.1.2: {engine}, solid = later loads, dashed = first loads",
                    "frames requested", "microseconds per get", series)
        text.append("\n" + image(path, f"Section 4.1.2 {engine}"))
    return "".join(text)


def table1_section(runs):
    def cond_name(first, hand):
        return f"Dribble={first}" + (f" & Hand={hand}" if hand else "")
    select = {}  # condition -> {variant: record}
    for key, record in runs.items():
        m = re.match(r"select_bench:BM_Table1/(?:(.+?)/)?(Dribble=.*)$", key)
        if m:
            select.setdefault(m.group(2), {})[m.group(1) or "-"] = record
    query = {}  # (workload, condition) -> record
    for key, record in runs.items():
        m = re.match(r"query_bench:BM_(Table1Eager|Table1LazyFirst)/", key)
        if m and record.get("label"):
            query[(m.group(1), record["label"].strip())] = record
    variants = sorted({v for c in select.values() for v in c},
                      key=lambda v: (v != "full", v))
    text = ["## Table 1: PhaseQueries through both databases\n\n",
            "Measured by the query helper (`bench/query_bench.cc`: eager evaluation with every "
            "hit materialized, lazy = open a cursor and take the first hit) and the selection "
            "helper (`bench/select_bench.cc`: parse + lazy cursor + Algorithm 1 + get of the "
            "chosen frames, on the shared CMU subject 6 motions and cmu06 annotations); "
            "collected here. The paper's times are milliseconds on the 2008 laptop, ours "
            "microseconds (or nanoseconds).\n\n"]
    main = variants[0] if variants else None
    rows = []
    for first, hand, results, eager, iterations, lazy, total in TABLE1:
        cond = cond_name(first, hand)
        record = select.get(cond, {}).get(main) if main else None
        counters = record or {}
        stages = {k: counters[k] for k in ("query_us", "dtw_us", "get_us") if k in counters}
        dominant = max(stages, key=stages.get).replace("_us", "") if stages else "-"
        eager_run = query.get(("Table1Eager", cond))
        lazy_run = query.get(("Table1LazyFirst", cond))
        hits = eager_run.get("hits") if eager_run else counters.get("results")
        # select_bench's counter "iterations" (candidates tried) replaces Google
        # Benchmark's own iteration count in the JSON.
        ours_iterations = f"{counters['iterations']:.0f}" if "iterations" in counters else "-"
        rows.append((cond.replace("Dribble=", "").replace(" & Hand=", " & "),
                     f"{results} / {'-' if hits is None else f'{hits:.0f}'}",
                     f"{eager} ms / {fmt_us(eager_run['us']) if eager_run else '-'}",
                     f"{iterations} / {ours_iterations}",
                     f"{lazy} ms / {fmt_us(lazy_run['us']) if lazy_run else '-'}",
                     f"{total} ms / {fmt_us(record['us']) if record else '-'}",
                     " / ".join(fmt_us(stages.get(k)) for k in ("query_us", "dtw_us", "get_us")),
                     dominant))
    text.append(table(["condition", "results (paper / ours)", "eager query", "iterations",
                       "lazy query", "total", f"ours: query / DTW / get ({main or '-'})",
                       "dominant stage"], rows))
    if len(variants) > 1:
        rows = []
        for first, hand, *_ in TABLE1:
            cond = cond_name(first, hand)
            rows.append([cond.replace("Dribble=", "").replace(" & Hand=", " & ")] +
                        [fmt_us(select.get(cond, {}).get(v, {}).get("us")) for v in variants])
        text.append("\nTotal per layout of the raw database (select_bench variants):\n")
        text.append(table(["condition"] + [f"`{v}`" for v in variants], rows))
    if not select and not query:
        text.append("\nNo Table 1 results from query_bench or select_bench in this run.\n")
    return "".join(text)


def basex_section(runs, contexts):
    prefix = "basex_query_bench:"
    mine = {k[len(prefix):]: r for k, r in runs.items() if k.startswith(prefix)}
    if not mine:
        return ""
    get = lambda name: mine.get(name, {}).get("us")
    query = lambda engine, corpus, mode, q: get(f"BM_PhaseQuery/{engine}/{corpus}/{mode}/{q}")
    context = contexts.get("basex_query_bench", {})
    load = context.get("load_avg", [])
    text = ["## Table 1 in an XML database: BaseX against the phase index\n\n",
            "`bench/basex_query_bench.cc`: the same ELAN documents in BaseX 9.7.2 (Debian's "
            "`basex`, its server on 127.0.0.1 started and stopped by the benchmark, queried over "
            "its TCP client protocol from C++: a query is prepared once and each iteration is "
            "one EXECUTE request and its serialized result, so JVM start-up is never timed; the "
            "text, attribute and token indexes on, checked with `INFO DB`) and in mocapdb (the "
            "work of `mocapdb annotate`). Each PhaseQuery is XQuery over the documents "
            "(`bench/baselines/phase_xquery.h`): a condition selects the annotations of one tier "
            "with one value, two conditions join the annotations of one document whose "
            "intervals intersect. `basex`: ELAN's time slots resolved once at load into START/END "
            "attributes (the fair comparison: mocapdb's index resolves them at load too); "
            "`basex-slots`: the documents as ELAN wrote them, slots looked up by the query. "
            "Eager = every hit serialized (BaseX) or materialized (mocapdb); first = BaseX "
            "`head()` of the same FLWOR (BaseX iterates it and can stop at the first item), "
            "mocapdb a `QueryCursor`'s first `Next()`. "
            "Every BaseX result was compared with mocapdb's before timing (same hits, segments "
            "and phase times; the program exits 1 on a difference). All times here are "
            "**wall-clock** (the work runs in another process), least of three repetitions; "
            f"the round trip of an empty prepared query, the floor of any BaseX time, was "
            f"{fmt_us(get('BM_RoundTrip/basex'))}. **The machine was loaded by other engineers' "
            f"builds and tests during this run** ({context.get('date', '?')}, load average "
            f"{', '.join(f'{x:.1f}' for x in load) or '?'} on 2 cores at the start), which "
            "inflates wall-clock times, BaseX's (several JVM threads) most; the ratios are "
            "indicative only.\n\n"]
    rows = []
    for q, (first, hand, results, eager, iterations, lazy, total) in enumerate(TABLE1):
        cond = first + (f" & {hand}" if hand else "")
        hits = mine.get(f"BM_PhaseQuery/mocapdb/cmu06/eager/{q}", {}).get("hits")
        rows.append((cond, "-" if hits is None else f"{hits:.0f}",
                     fmt_us(query("basex", "cmu06", "eager", q)),
                     fmt_us(query("basex", "cmu06", "first", q)),
                     fmt_us(query("basex-slots", "cmu06", "eager", q)),
                     fmt_us(query("basex-slots", "cmu06", "first", q)),
                     fmt_us(query("mocapdb", "cmu06", "eager", q)),
                     fmt_us(query("mocapdb", "cmu06", "first", q)),
                     f"{eager} ms", f"{lazy} ms"))
    text.append(table(["condition", "hits", "BaseX eager", "BaseX first", "BaseX eager, slots "
                       "in query", "BaseX first, slots in query", "mocapdb eager",
                       "mocapdb lazy (first)", "paper eager", "paper lazy"], rows))
    generated = sorted({k.split("/")[2] for k in mine if k.startswith("BM_PhaseQuery/")
                        and k.split("/")[2].startswith("phases:")},
                       key=lambda c: int(c.split(":")[1]))
    if generated:
        rows = []
        for corpus in generated:
            for q in range(3):
                record = mine.get(f"BM_PhaseQuery/mocapdb/{corpus}/eager/{q}")
                if not record:
                    continue
                rows.append((f"{int(corpus.split(':')[1]):,}", record.get("label", "").strip(),
                             f"{record.get('hits', 0):.0f}",
                             fmt_us(query("basex", corpus, "eager", q)),
                             fmt_us(query("basex", corpus, "first", q)),
                             fmt_us(query("mocapdb", corpus, "eager", q)),
                             fmt_us(query("mocapdb", corpus, "first", q))))
        text.append("\nThe generated corpus (query_bench's, one .eaf per motion of 100 phases; "
                    "the scale points are `$MOCAPDB_BASEX_PHASES`, by default 10,000 phases):\n")
        text.append(table(["phases", "query", "hits", "BaseX eager", "BaseX first",
                           "mocapdb eager", "mocapdb lazy (first)"], rows))
    rows = []
    for corpus in ["cmu06"] + generated:
        m = mine.get(f"BM_Load/mocapdb/{corpus}", {})
        if not m:
            continue
        rows.append((corpus, f"{m.get('documents', 0):.0f}", f"{m.get('phases', 0):.0f}",
                     f"{m.get('input_bytes', 0) / 1e6:.2f}",
                     fmt_us(get(f"BM_Load/basex/{corpus}")),
                     fmt_us(get(f"BM_Load/basex-slots/{corpus}")), fmt_us(m.get("us"))))
    text.append("\nLoad: the documents into the database, after one untimed load (JVM "
                "warm-up, files in the page cache). BaseX: `db:create` from the files, with "
                "the slots resolved in memory as each document is stored (`basex`) or not "
                "(`basex-slots`), indexes built; mocapdb: read every .eaf with Xerces, build "
                "the phase index, commit (what `mocapdb annotate DB *.eaf` does):\n")
    text.append(table(["corpus", "documents", "phases", "input MB", "BaseX (slots resolved)",
                       "BaseX (as written)", "mocapdb annotate"], rows))
    return "".join(text)


def basex_large_section(runs, contexts):
    """The opt-in scale points of basex_query_bench (MOCAPDB_BASEX_PHASES=100000,1000000),
    run apart from bench/run (BaseX takes about 25 minutes to load 1M phases) and kept in
    bench/results/basex_query_bench_large.json."""
    prefix = "basex_query_bench_large:"
    mine = {k[len(prefix):]: r for k, r in runs.items() if k.startswith(prefix)}
    if not mine:
        return ""
    get = lambda name: mine.get(name, {}).get("us")
    context = contexts.get("basex_query_bench_large", {})
    load = context.get("load_avg", [])
    corpora = sorted({k.split("/")[2] for k in mine if k.startswith("BM_Load/")},
                     key=lambda c: int(c.split(":")[1]))
    rows = []
    for corpus in corpora:
        for q in range(3):
            record = mine.get(f"BM_PhaseQuery/mocapdb/{corpus}/eager/{q}")
            if not record:
                continue
            basex_eager = get(f"BM_PhaseQuery/basex/{corpus}/eager/{q}")
            mocapdb_eager = record.get("us")
            rows.append((f"{int(corpus.split(':')[1]):,}", record.get("label", "").strip(),
                         f"{record.get('hits', 0):.0f}", fmt_us(basex_eager),
                         fmt_us(get(f"BM_PhaseQuery/basex/{corpus}/first/{q}")),
                         fmt_us(mocapdb_eager),
                         fmt_us(get(f"BM_PhaseQuery/mocapdb/{corpus}/first/{q}")),
                         f"{basex_eager / mocapdb_eager:,.0f}x" if basex_eager and mocapdb_eager
                         else "-"))
    loads = []
    for corpus in corpora:
        m = mine.get(f"BM_Load/mocapdb/{corpus}", {})
        loads.append((f"{int(corpus.split(':')[1]):,}", f"{m.get('documents', 0):.0f}",
                      f"{m.get('input_bytes', 0) / 1e6:.1f}",
                      fmt_us(get(f"BM_Load/basex/{corpus}")), fmt_us(m.get("us"))))
    text = ["\n### The paper's scale and beyond: 100,000 and 1,000,000 phases\n\n",
            "`MOCAPDB_BASEX_PHASES=100000,1000000 build/bench/basex_query_bench "
            "--benchmark_filter=phases:1` (the generated corpus, 100 phases per document; "
            "every BaseX result compared equal to mocapdb's before timing, no mismatch). "
            "Wall-clock; BaseX eager is one execution (seconds each), first and mocapdb the "
            f"least of three. Run {context.get('date', '?')}, load average "
            f"{', '.join(f'{x:.1f}' for x in load) or '?'} at the start, then 6-11 while other "
            "engineers built on the same 2 cores: the mocapdb wall times include waiting for a "
            "core (their CPU times, in the JSON, are 2-10x lower).\n\n",
            table(["phases", "query", "hits", "BaseX eager", "BaseX first", "mocapdb eager",
                   "mocapdb lazy (first)", "BaseX / mocapdb, eager"], rows),
            "\nLoad (the documents into each database):\n",
            table(["phases", "documents", "input MB", "BaseX (slots resolved)",
                   "mocapdb annotate"], loads)]
    return "".join(text)


def counters_text(record):
    skip = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
            "iterations", "real_time", "cpu_time", "time_unit", "family_index",
            "per_family_instance_index", "program", "us", "label", "error_occurred",
            "error_message", "aggregate_name", "aggregate_unit"}
    parts = []
    for key, value in record.items():
        if key in skip or not isinstance(value, (int, float)):
            continue
        if key == "bytes_per_second":
            parts.append(f"{value / 1e9:.2f} GB/s")
        else:
            parts.append(f"{key}={value:.4g}")
    return ", ".join(parts)


def import_section(runs):
    order = lambda k: (ENGINES.index(split(k)[1][0]) if split(k)[1][0] in ENGINES else 99, k)
    keys = sorted((k for k in runs if k.startswith("BM_Import/")), key=order)
    if not keys:
        return ""
    rows = []
    for corpus in ("cmu-files", "generated-2548"):
        for k in keys:
            workload, parts = split(k)
            if parts[2] != corpus:
                continue
            r = runs[k]
            if r["us"] is None:
                rows.append((corpus, f"`{parts[0]}` {parts[1]}", "skipped: " + r.get("error_message", ""),
                             "", "", "", "", ""))
                continue
            seconds = r["us"] / 1e6
            mb_in = r.get("input_bytes", 0) / 1e6
            rows.append((corpus, f"`{parts[0]}` {parts[1]}", f"{r.get('motions', 0):.0f}",
                         f"{mb_in:.1f}", f"{seconds:.2f}", f"{mb_in / seconds:.0f}",
                         f"{r.get('db_bytes', 0) / 1e6:.1f}", f"{r.get('db_per_input', 0):.3f}"))
    text = ["## Import: throughput and size\n\n",
            "`cmu-files`: every BVH file under `../shared/data/bvh/cmu-iclone` and "
            "`cmu-hahne`, parsed (include/mocapdb/bvh_reader.h) and put, input = BVH text bytes; "
            "`generated-2548`: CMU's count of motions (2,548, generated on the CMU skeleton, 40 "
            "to 200 frames each so every engine imports them within the time budget), "
            "pre-generated and put, input = pose bytes. Time includes the final sync. The "
            "paper's database: 2,548 BVH files, 3 GB of text, 5 GB of database (1.67x); issue "
            "3's targets for mocapdb: at most 0.6 of the BVH text uncompressed, at most 0.3 "
            "with zstd.\n\n",
            table(["corpus", "engine, layout", "motions", "input MB", "seconds", "MB/s",
                   "database MB", "database / input"], rows)]
    return "".join(text)


def import_breakdown_section(runs):
    """Where `mocapdb import` spends its time against parsing alone (issue 13)."""
    def run(kind, jobs):
        return runs.get(f"import_breakdown_bench:BM_{kind}/jobs:{jobs}")
    rows, verdicts = [], []
    for jobs in (1, 2):
        parse, imp = run("ParseOnly", jobs), run("ImportFiles", jobs)
        if not parse or not imp or parse["us"] is None or imp["us"] is None:
            continue
        mb = parse.get("bytes_per_second", 0) * parse["us"] / 1e6 / 1e6
        p_s, i_s = parse["us"] / 1e6, imp["us"] / 1e6
        rows.append((str(jobs), f"{mb:.1f}", f"{p_s:.3f}", f"{mb / p_s:.0f}", f"{i_s:.3f}",
                     f"{mb / i_s:.0f}", f"{i_s / p_s:.2f}x",
                     f"{imp.get('read_s', 0):.3f}", f"{imp.get('parse_s', 0):.3f}",
                     f"{imp.get('wait_s', 0):.3f}", f"{imp.get('put_s', 0):.3f}",
                     f"{imp.get('commit_s', 0):.3f}"))
        if jobs == 2:
            stored = imp.get("put_s", 0) + imp.get("commit_s", 0)
            verdicts.append(f"Target (issue 13): import within 1.5x of the parse time on 2 cores: "
                            f"{i_s / p_s:.2f}x, {verdict(i_s / p_s <= 1.5)}. Put and commit take "
                            f"{stored:.3f} s ({100 * stored / i_s:.0f}% of the import); the storing "
                            f"thread waits for parsed files {imp.get('wait_s', 0):.3f} s, so the "
                            "import is bound by the parse. Compare the MB/s with the load average "
                            "of this program in the Machine section: on two shared cores every "
                            "thread competes with the other work.")
    if not rows:
        return ""
    text = ["## Import breakdown: where import time goes, against parsing alone\n\n",
            "`import_breakdown_bench`, every BVH file under `../shared/data/bvh/cmu-iclone` and "
            "`cmu-hahne`, wall-clock seconds per pass (mean of 3). `parse only`: the importer's "
            "parallel parser (read + BVH parse on J threads, in order, results dropped). "
            "`import`: `ImportFiles` into a fresh database (FullAccess, uncompressed): the same "
            "parser, then Put, batched commits and the final fdatasync. The last five columns "
            "are the import's `ImportTimes` (also printed by `mocapdb import --stats`): read and "
            "parse summed over the parser threads; wait (for the next parsed file), put and "
            "commit on the storing thread.\n\n",
            table(["jobs", "BVH MB", "parse only s", "MB/s", "import s", "MB/s", "import / parse",
                   "read s", "parse s", "wait s", "put s", "commit s"], rows),
            "\n" + " ".join(verdicts) + "\n"]
    return "".join(text)


def scale_section(runs, contexts):
    keys = [k for k in runs if k.startswith("BM_Scale/")]
    if not keys:
        return ""
    counts = sorted({int(split(k)[1][2].split(":")[1]) for k in keys})
    engines = []
    for k in sorted(keys, key=lambda k: (ENGINES.index(split(k)[1][0].split("@")[0])
                                         if split(k)[1][0].split("@")[0] in ENGINES else 99, k)):
        e = split(k)[1][0]
        if e not in engines:
            engines.append(e)
    shape = split(keys[0])[1][3]
    name = lambda e, n, cache: get_name("Scale", e, "FullAccess", f"motions:{n}", shape, cache)
    text = ["## Scale: 100 to 100,000 motions\n\n",
            f"Random whole-motion gets (FullAccess) over every key of a database of n small "
            f"generated motions ({shape.replace('x', ' frames x ')} joints), up to 16,384 "
            "distinct keys probed. `bdb-hash-4k@16MiB` has a 16 MiB cache: at 10,000 motions "
            "and more the database (and the data probed) is larger than its cache.\n\n"]
    for cache in ("warm", "cold"):
        rows = []
        for n in counts:
            rows.append([f"{n:,}"] + [fmt_us(us(runs, name(e, n, cache))) for e in engines
                                     if not (cache == "cold" and e == "memcpy")])
        text.append(f"\n### {cache}\n\n")
        text.append(table(["motions"] + [f"`{e}`" for e in engines
                                         if not (cache == "cold" and e == "memcpy")], rows))
    text.append(scale_targets(runs, counts, engines, name, contexts.get("paper_scale_bench", {})))
    series = [(e, [(n, us(runs, name(e, n, "warm"))) for n in counts
                   if us(runs, name(e, n, "warm"))], False) for e in engines]
    text.append("\n" + image(plot("scale.png", "Scale: random whole-motion get, warm", "motions",
                                  "microseconds per get", series), "Scale"))
    return "".join(text)


def scale_targets(runs, counts, engines, name, context):
    """Issue 14: a small get no slower than LMDB warm, and no slower than the best baseline
    cold, at every scale."""
    baselines = [e for e in engines if e not in ("memcpy", "mocapdb", "mocapdb-verify")]
    rows = []
    for n in counts:
        ours_warm, lmdb_warm = us(runs, name("mocapdb", n, "warm")), us(runs, name("lmdb", n, "warm"))
        cold = {e: us(runs, name(e, n, "cold")) for e in baselines}
        cold = {e: v for e, v in cold.items() if v}
        ours_cold = us(runs, name("mocapdb", n, "cold"))
        best = min(cold, key=cold.get) if cold else None
        warm_cell = (verdict(ours_warm <= lmdb_warm) + f" ({ours_warm / lmdb_warm:.2f}x)"
                     if ours_warm and lmdb_warm else "-")
        cold_cell = (verdict(ours_cold <= cold[best]) + f" ({ours_cold / cold[best]:.2f}x)"
                     if ours_cold and best else "-")
        rows.append([f"{n:,}", fmt_us(ours_warm), fmt_us(lmdb_warm), warm_cell, fmt_us(ours_cold),
                     f"{fmt_us(cold[best])} (`{best}`)" if best else "-", cold_cell])
    load = ", ".join(f"{x:.2f}" for x in context.get("load_avg", []))
    return ("\n### Issue 14 targets: a small get no slower than LMDB (warm) and than the best "
            "baseline (cold) at every scale\n\n" +
            table(["motions", "mocapdb warm", "lmdb warm", "warm target", "mocapdb cold",
                   "best baseline cold", "cold target"], rows) +
            f"\nLoad average at the program's start: {load or '?'} (two cores shared with other "
            "engineers' builds and benchmarks). Warm: CPU time, least of five repetitions; cold: "
            "wall-clock, mean of five gets, each after a reopen and a page-cache drop, so a "
            "loaded disk queue enters it directly.\n")


def sampling_section(runs):
    """Issue 14: ns per sampled pose (bench/sample_bench), beside the memcpy floor."""
    name = lambda rest: f"sample_bench:BM_{rest}"
    if not any(k.startswith("sample_bench:") for k in runs):
        return ""
    skeletons = [("cmu31", "31 (CMU)"), ("nodes38", "38"), ("joints99", "99 (iClone CMU)")]
    orders = ["forward", "backward", "random"]
    layouts = ["full", "frame:10", "joint", "joint-frame:10", "full+zstd", "frame:10+zstd",
               "joint-frame:100+zstd"]
    text = ["## Sampling a pose at a time (issue 14)\n\n",
            "`build/bench/sample_bench`: `Sampler::Sample`, interpolated (slerp/lerp, clamp), one "
            "pose of every joint per call, at 60 fps times between the 120 fps frames of a 4,000-frame "
            "motion, in three orders; the floor is a memcpy of the two frames a sample reads "
            "(2 x joints x 16 bytes from a frame-major array, same frames, same order). CPU time, "
            "least of five repetitions. Target: an interpolated 38-joint pose in <= 300 ns warm, "
            "any order. For context only (not measured here): ACL publishes 0.9 us for one "
            "CMU pose, cold, on a tablet. The machine was shared while this ran (load average in "
            "the machine table, `sample_bench`): the same arithmetic in four uncompressed layouts "
            "gives the spread of one run.\n"]
    for skeleton, label in skeletons:
        rows = []
        for order in orders:
            floor = us(runs, name(f"MemcpyTwoFrames/{skeleton}/{order}"))
            row = [order, fmt_us(floor)]
            for layout in layouts:
                row.append(with_ratio(us(runs, name(f"Sample/{skeleton}/{layout}/{order}")), floor))
            row.append(fmt_us(us(runs, name(f"DatabaseSample/{skeleton}/full/{order}"))))
            rows.append(row)
        text.append(f"\n### {label} joints\n")
        text.append(table(["order", "memcpy floor"] + [f"`{l}`" for l in layouts] +
                          ["`Database::Sample` full"], rows))
    rows = []
    for layout in layouts[:4]:
        for order in orders:
            value = us(runs, name(f"Sample/nodes38/{layout}/{order}"))
            floor = us(runs, name(f"MemcpyTwoFrames/nodes38/{order}"))
            rows.append([f"`{layout}` {order}", fmt_us(value), fmt_us(floor),
                         verdict(None if value is None else value <= 0.300)])
    text.append("\n### Target: 38 joints, interpolated, warm, <= 300 ns in any order\n")
    text.append(table(["layout, order", "mocapdb", "memcpy floor", "target"], rows))
    text.append("Compressed motions decode whole frame blocks (spec/sampling.md section 5): the "
                "zstd columns show what a seek costs, one block decode per block change "
                "(`frame:10+zstd`: 10 frames of every joint; `joint-frame:100+zstd`: 38 fragments "
                "of 100 frames), while `full+zstd` decodes the whole motion once into the Sampler "
                "(outside the timed loop, as every Sampler's first sample is) and then samples at "
                "the uncompressed cost. `Database::Sample` (no Sampler) "
                "resolves the entry and every column per call.\n\n")
    return "".join(text)


def others_section(runs):
    # pose_search_*: the hand-written "Pose search" section and its plot.
    mine = ("paper_", "import_breakdown_bench", "sample_bench", "basex_query_bench",
            "pose_search_")
    programs = sorted({r["program"] for r in runs.values() if not r["program"].startswith(mine)})
    text = []
    for program in programs:
        rows = [(f"`{k.split(':', 1)[1]}`", fmt_us(r["us"]) if r["us"] is not None else
                 "skipped: " + r.get("error_message", ""),
                 " ".join(x for x in (r.get("label", ""), counters_text(r)) if x))
                for k, r in sorted(runs.items()) if r["program"] == program]
        if rows:
            text.append(f"\n### `{program}`\n\n")
            text.append(table(["benchmark", "time", "counters"], rows))
    if not text:
        return ""
    return "## Other benchmark programs\n\n" + "".join(text)


def skipped_section(runs):
    rows = [(f"`{k}`", r.get("error_message", "")) for k, r in sorted(runs.items())
            if r.get("error_occurred")]
    if not rows:
        return ""
    return "## Skipped benchmarks\n\n" + table(["benchmark", "reason"], rows)


def python_section():
    """The Python module's benchmarks (bench/python/python_bench.py, run by bench/run)."""
    path = os.path.join(HERE, "results", "python_bench.md")
    if not os.path.exists(path):
        return ""
    with open(path) as f:
        body = f.read()
    return (
        "## Python: the database as numpy arrays (issue 16)\n\n"
        "`PYTHONPATH=build/python /usr/bin/python3 bench/python/python_bench.py --data "
        "../shared/data` (run by `bench/run`), timed with `time.perf_counter` in the Python "
        "process, wall-clock: per call, least and median over rounds. Targets: a 4,000 x 38 "
        "motion as a numpy view from the key <= 5 us; a verified copy <= 1.5x a numpy copy of "
        "the same bytes; CMU subject 6 from the database >= 100x faster than parsing its BVH "
        "files with a straightforward Python + numpy loader (`bench/python/bvh_numpy_loader.py`, "
        "whose numbers are checked against the database's). The 4,000 x 38 motion is generated "
        "with every joint moving, which gives one strided view; CMU motions have constant "
        "joints, so their `.rotations` is a verified copy and `joint_rotations` gives the "
        "views.\n\n" + body)


COMPARABILITY = """## What is and is not comparable with the paper

- **Hardware.** The paper ran on a 2008 MacBook Pro (dual-core 2.4 GHz Core 2 Duo, 4 GB,
  a laptop hard disk, Mac OS X 10.5). This run: the machine above, a virtual machine with a
  virtual disk. Memory bandwidth is roughly 5-10x higher and a cached page is far cheaper;
  the ratios between engines in the same run are the comparable quantity, not absolute times.
- **Data.** The paper used the whole CMU database (2,548 files, 3 GB of BVH, a 5 GB database)
  and real motions; Figure 4 and Section 4.1.2 here use generated motions of the same shapes
  (joint and frame counts, CMU skeleton), the import uses the shared CMU files plus a
  generated corpus of 2,548 short motions. Get times depend on bytes, not on the numbers, so
  the shapes are what matters; database sizes of generated data are not CMU's.
- **Joints.** The paper's "38 joints" are 31 CMU joints plus 7 End Sites; Figure 4 and the
  targets use 38 real joints (38 quaternions per pose), the conservative reading; Section
  4.1.2 uses the CMU skeleton's 31 joints.
- **Engines.** Berkeley DB 5.3 and Tokyo Cabinet 1.4.48 are the Debian packages, newer than
  the paper's; the serialization of the fragments is ours (the paper's was not published),
  a plain one a 2008 implementation would plausibly use. The paper's caches are unknown; here
  they hold everything for warm runs (sizes above), and `bdb-hash-4k@16MiB` shows a cache
  smaller than the database.
- **Cold runs.** "First loads" in the paper filled the database's cache; whether the OS cache
  was warm is not said. Here cold means both empty (store reopened, posix_fadvise DONTNEED
  on its files, checked to work with mincore on this file system); on a virtual disk a miss
  costs tens to hundreds of microseconds, on the paper's laptop disk ~10 ms per seek.
- **Table 1.** Same nine PhaseQueries and the same phase counts (the shared cmu06
  annotations were generated to match Table 1's counts), but the annotation boundaries are
  generated, not the authors'; the selection threshold is ours.
- **Noise.** Two shared cores; every benchmark runs briefly (`--benchmark_min_time` 0.01 s
  per repetition, the least of five repetitions for warm runs, 5 gets for cold runs), so
  differences under ~20% between engines are within the noise of one run; the load average at
  each program's start is in the machine table.
"""

REPRODUCE = """## How to reproduce

```
scripts/install-deps --bench  # Debian packages, including libdb5.3++-dev, libtokyocabinet-dev, liblmdb-dev, gnuplot-nox, and (--bench) basex + default-jre-headless
bench/run                     # the same install, Release build, every bench program, this report (5-10 minutes on 2 cores)
```

`build/bench/basex_query_bench` alone: about 2 minutes on the loaded machine (BaseX loads
dominate); `MOCAPDB_BASEX_PHASES=100000,1000000` adds the larger scale points (BaseX took 16 s to
load 100,000 phases and 25 minutes for 1,000,000, so they are not in the default run; their
results are kept in `bench/results/basex_query_bench_large.json`).

`bench/run` writes raw Google Benchmark JSON to `bench/results/<program>.json` (with each
program's console output in `.txt`), the machine to `bench/results/machine.txt`, then runs
`python3 bench/report.py`, which writes this file and `bench/plots/*.png`. One program alone:
`build/bench/paper_targets_bench --benchmark_filter='mocapdb|lmdb' --benchmark_min_time=0.1`.
Set `MOCAPDB_BENCH_DIR` to put the benchmark databases elsewhere (on a disk: cold runs skip
with a reason on tmpfs), `BENCH_MIN_TIME` for longer runs, `MOCAPDB_DATA` for the shared data.
"""


POSE_FILES = ("pose_search_bench.json", "pose_search_large.json")


def load_pose_search():
    """(name -> run, file -> load average at its start) of pose_search_bench.json (the default
    run and the shared CMU set) and pose_search_large.json (MOCAPDB_BENCH_LARGE=1: 10M frames,
    HNSW at 1M; it wins on a name in both)."""
    runs, loads = {}, {}
    for file in POSE_FILES:
        try:
            with open(os.path.join(RESULTS, file)) as f:
                data = json.load(f)
        except (OSError, json.JSONDecodeError):
            continue
        loads[file] = data.get("context", {}).get("load_avg")
        for run in data.get("benchmarks", []):
            if run.get("run_type") != "aggregate":
                runs[run["name"]] = run
    return runs, loads


def cpu_us(run, key="cpu_time"):
    return run[key] * {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[run["time_unit"]]


POSE_ENGINES = [  # (benchmark, table title, plot title)
    ("PoseSearch/bounds", "mocapdb PoseIndex::Search (exact)", "mocapdb (exact)"),
    ("PoseSearch/plain_scan", "plain scan of the same rows (exact, the floor without bounds)",
     "plain scan (exact)"),
    ("FaissFlat", "FAISS IndexFlatL2 (exact)", "FAISS flat (exact)"),
    ("FaissHnsw", "FAISS IndexHNSWFlat, M 32, efConstruction 64, efSearch 64 (approximate)",
     "FAISS HNSW (approximate)"),
    ("Nanoflann", "nanoflann kd-tree, leaf 16 (exact)", "nanoflann kd-tree (exact)"),
]
POSE_CORPORA = [("cmu_iclone:1", "CMU iClone (real), 16,492 frames"),
                ("frames:50000", "50,760 frames"), ("frames:1000000", "1,000,160 frames"),
                ("frames:10000000", "10,001,600 frames")]


def pose_search_plot(runs):
    """Issue 15: CPU time per 1-NN query against the frames indexed, every engine, generated
    corpora. Returns the PNG path or None."""
    series = []
    for i, (key, _, title) in enumerate(POSE_ENGINES):
        points = sorted((r["frames"], cpu_us(r)) for name, r in runs.items()
                        if re.fullmatch(rf"BM_{key}/k:1/frames:\d+", name) and "frames" in r)
        series.append((title, points, key == "FaissHnsw", i))
    return plot("pose_search.png", "Pose search: one 1-NN query, CPU time", "frames indexed",
                "us per query", series)


def pose_search_section():
    """Issue 15: the table of every engine on every corpus, and the plot."""
    runs, loads = load_pose_search()
    if not runs:
        return ""
    load_text = "; ".join(f"`{file}` {', '.join(f'{x:.2f}' for x in load)}"
                          for file, load in loads.items() if load)
    rows = []
    for key, title, _ in POSE_ENGINES:
        for k in (1, 10):
            cells = []
            for corpus, _ in POSE_CORPORA:
                r = runs.get(f"BM_{key}/k:{k}/{corpus}")
                if r is None:
                    cells.append("not run")
                    continue
                cell = f"{fmt_us(cpu_us(r))} ({fmt_us(cpu_us(r, 'real_time'))})"
                if key == "FaissHnsw" and k == 1:
                    cell += f", recall@1 {r['recall_at_1']:.4f}, @10 {r['recall_at_10']:.4f}"
                if key == "PoseSearch/bounds":
                    cell += f", {r['evaluated_share'] * 100:.3g}% of rows costed"
                cells.append(cell)
            rows.append([f"{title}, k={k}"] + cells)
    text = ["## Pose search: every engine on every corpus (issue 15)\n\n",
            "CPU time per query (wall-clock in brackets), from `bench/results/pose_search_bench.json` "
            "(`build/bench/pose_search_bench`) and `pose_search_large.json` (the same with "
            "`MOCAPDB_BENCH_LARGE=1`: 10M frames, HNSW at 1M); load average at each run's "
            f"start (1, 5, 15 min): {load_text}; the analysis is in the next section. "
            "Every engine indexes the same "
            "normalised, weighted 27-value rows; queries are frames of motions held out of the "
            "database.\n",
            table(["engine"] + [title for _, title in POSE_CORPORA], rows)]
    for name, what in (("BM_Features", "feature extraction (one 20,000-frame motion)"),
                       ("BM_PoseIndexBuild/frames:1000000",
                        "PoseIndex::Build over 1M frames of stored features (what Open adds)")):
        r = runs.get(name)
        if r:
            text.append(f"- {what}: {fmt_us(cpu_us(r))} CPU, "
                        f"{r['items_per_second'] / 1e6:.2f}M frames/s\n")
    r = runs.get("BM_PoseSearch/bounds/k:1/frames:1000000")
    if r:
        share = r["index_bytes_per_frame"] / r["feature_bytes_per_frame"] * 100
        text.append(f"- index memory: {r['index_bytes_per_frame']:.1f} bytes per frame of bounds "
                    f"and tree against {r['feature_bytes_per_frame']:.0f} of normalised "
                    f"features ({share:.1f}%)\n")
    text.append("\n" + image(pose_search_plot(runs), "time per 1-NN query against frames"))
    return "".join(text)


def level2_chunks(text):
    """[(heading or None, chunk)] split before each "## " line."""
    chunks, heading, lines = [], None, []
    for line in text.splitlines(keepends=True):
        if line.startswith("## "):
            chunks.append((heading, "".join(lines)))
            heading, lines = line.strip(), []
        lines.append(line)
    chunks.append((heading, "".join(lines)))
    return chunks


def with_hand_written(generated, previous):
    """`generated` with the "## " sections of `previous` that no generator writes (the
    engineers' measurements and analyses, e.g. pose search), each kept after the generated
    section it followed before."""
    new = level2_chunks(generated)
    written = {heading for heading, _ in new}
    after, anchor = {}, None
    for heading, chunk in level2_chunks(previous):
        if heading in written:
            anchor = heading
        elif heading is not None:
            after.setdefault(anchor, []).append(chunk)
    out = []
    for heading, chunk in new:
        out.append(chunk)
        if heading is None and None in after:
            continue
        out.extend(after.pop(heading, []))
    preamble_extra = after.pop(None, [])
    if preamble_extra:
        out[1:1] = preamble_extra
    for chunks in after.values():  # anchors no longer written: at the end
        out.extend(chunks)
    return "".join(out)


def main():
    runs, contexts = load_results()
    sections = [
        "# mocapdb benchmarks: the paper's experiments against Berkeley DB, Tokyo Cabinet and LMDB\n",
        "Generated by `bench/report.py` from `bench/results/*.json` (written by `bench/run`). "
        "Times are per operation: for warm (in-memory) runs the CPU time of the one benchmark thread (they "
        "do no I/O, and on two shared cores CPU time leaves out the time the thread waited for "
        "a core), for cold runs and imports the wall-clock time (they wait on the disk). "
        "Each warm benchmark runs five short repetitions and the least is reported (the "
        "machine's two cores are shared with other work; the least disturbed repetition is the "
        "best estimate of the cost). "
        "`(1.23x)` is the ratio to memcpy of the same bytes in the same run (lower is better, "
        "1.00x is the floor).\n",
        summary_section(runs),
        machine_section(contexts),
        engines_section(runs),
        targets_section(runs, contexts),
        fig4_section(runs),
        range_section(runs),
        table1_section(runs),
        basex_section(runs, contexts),
        basex_large_section(runs, contexts),
        import_section(runs),
        import_breakdown_section(runs),
        scale_section(runs, contexts),
        sampling_section(runs),
        others_section(runs),
        skipped_section(runs),
        python_section(),
        pose_search_section(),
        COMPARABILITY,
        REPRODUCE,
    ]
    text = "\n".join(s for s in sections if s)
    if os.path.exists(REPORT):
        with open(REPORT) as f:
            text = with_hand_written(text, f.read())
    with open(REPORT, "w") as f:
        f.write(text)
    print(f"report.py: wrote {REPORT} from {len(runs)} benchmark results")


if __name__ == "__main__":
    main()
