"""The paper's Figure 4 (get time over joints x frames) and Section 4.1.2 (frame ranges)."""

from reporting.engines import ENGINES, LAYOUTS, STORED
from reporting.plots import plot
from reporting.results import get_name, split, us
from reporting.text import data, fmt_us, image, prose, table, with_ratio

FRAMES = [250, 500, 1000, 2000, 4000]
JOINTS = [1, 5, 10, 20, 38]
QUOTED = {p["joints"]: p["ms"] for p in data("paper")["fig4_quoted"]}


def full_get(runs, engine, frames, joints, cache="warm"):
    return us(runs, get_name("Get", engine, "FullAccess", f"{frames}x{joints}", "all", cache))


def fig4_section(runs):
    present = [e for e in ENGINES if any(full_get(runs, e, f, j) for f in FRAMES for j in JOINTS)]
    if not present:
        return prose("figures/fig4-not-run")
    return "".join([prose("figures/fig4", one_joint_ms=QUOTED[1], all_joints_ms=QUOTED[38]), "\n",
                    fig4_warm_table(runs, present),
                    "\n", prose("figures/fig4-paper"), "\n", fig4_paper_table(runs, present),
                    "\n", prose("figures/fig4-cold"), "\n", fig4_cold_table(runs, present),
                    "\n", fig4_plots(runs, present)])


def fig4_warm_table(runs, present):
    rows = []
    for j in JOINTS:
        for f in FRAMES:
            floor = full_get(runs, "memcpy", f, j)
            rows.append([f"{f} x {j}"] + [fmt_us(full_get(runs, e, f, j)) if e == "memcpy" else
                                          with_ratio(full_get(runs, e, f, j), floor)
                                          for e in present])
    return table(["frames x joints"] + [f"`{e}`" for e in present], rows)


def fig4_paper_table(runs, present):
    rows = []
    for joints, paper_ms in QUOTED.items():
        for e in present:
            value = full_get(runs, e, 4000, joints)
            if value is not None:
                rows.append((f"4000 x {joints}", f"`{e}`", fmt_us(value), f"{paper_ms} ms",
                             f"{paper_ms * 1000 / value:,.0f}x faster"))
    return table(["cell", "engine", "here", "paper", "speed-up"], rows)


def fig4_cold_table(runs, present):
    stored = [e for e in present if e != "memcpy"]
    rows = [[f"4000 x {j}"] + [fmt_us(full_get(runs, e, 4000, j, "cold")) for e in stored]
            for j in JOINTS]
    return table(["frames x joints"] + [f"`{e}`" for e in stored], rows)


def fig4_plots(runs, present):
    def measured(points):
        return [(x, y) for x, y in points if y]

    by_frames = [(e, measured([(f, full_get(runs, e, f, 38)) for f in FRAMES]), False)
                 for e in present]
    by_joints = [(e, measured([(j, full_get(runs, e, 4000, j)) for j in JOINTS]), False)
                 for e in present]
    return (image(plot("fig4_frames.png", "Figure 4: FullAccess get, 38 joints, warm", "frames",
                       "microseconds per get", by_frames), "Figure 4 by frames") +
            image(plot("fig4_joints.png", "Figure 4: FullAccess get, 4000 frames, warm", "joints",
                       "microseconds per get", by_joints), "Figure 4 by joints"))


def range_section(runs):
    keys = [k for k in runs if k.startswith("BM_Range/")]
    if not keys:
        return ""
    shape = split(keys[0])[1][2]
    lengths = sorted({int(split(k)[1][3].split(":")[1]) for k in keys})

    def get(engine, layout, n, cache):
        return us(runs, get_name("Range", engine, layout, shape, f"frames:{n}", cache))

    frames, joints = shape.split("x")
    text = [prose("figures/range", frames=frames, joints=joints), "\n"]
    for cache in ("warm", "cold"):
        rows = []
        for layout in LAYOUTS:
            for n in lengths:
                floor = get("memcpy", "", n, "warm")
                cells = [with_ratio(get(e, layout, n, cache), floor) if cache == "warm" else
                         fmt_us(get(e, layout, n, cache)) for e in STORED]
                if any(c != "-" for c in cells):
                    rows.append([layout, n] + cells)
        text += ["\n", prose(f"figures/range-{cache}"), "\n"]
        if cache == "warm":
            text += [prose("figures/range-memcpy", lengths=", ".join(
                f"{n}: {fmt_us(get('memcpy', '', n, 'warm'))}" for n in lengths)), "\n"]
        text.append(table(["layout", "frames"] + [f"`{e}`" for e in STORED], rows))
    for engine in ("mocapdb", "bdb-hash-4k", "lmdb"):
        text += ["\n", range_plot(engine, lengths, get)]
    return "".join(text)


def range_plot(engine, lengths, get):
    """One engine's ranges in every layout, later loads solid and first loads dashed."""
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
    return image(path, f"Section 4.1.2 {engine}")
