"""Scale: a small get from databases of 100 to 100,000 motions, and issue 14's targets there."""

from reporting.engines import FLOOR, OURS, engine_order
from reporting.plots import plot
from reporting.results import get_name, split, us
from reporting.text import data, fmt_load, fmt_us, image, meets, prose, table, verdict

TARGETS = data("targets")["scale"]


def scale_section(runs, contexts):
    keys = [k for k in runs if k.startswith("BM_Scale/")]
    if not keys:
        return ""
    counts = sorted({int(split(k)[1][2].split(":")[1]) for k in keys})
    engines = list(dict.fromkeys(split(k)[1][0] for k in
                                 sorted(keys, key=lambda k: (engine_order(split(k)[1][0]), k))))
    shape = split(keys[0])[1][3]

    def get(engine, n, cache):
        return us(runs, get_name("Scale", engine, "FullAccess", f"motions:{n}", shape, cache))

    frames, joints = shape.split("x")
    text = [prose("scale/scale", frames=frames, joints=joints), "\n"]
    for cache in ("warm", "cold"):
        shown = [e for e in engines if not (cache == "cold" and e == FLOOR)]
        rows = [[f"{n:,}"] + [fmt_us(get(e, n, cache)) for e in shown] for n in counts]
        text += ["\n", prose("scale/cache", cache=cache), "\n",
                 table(["motions"] + [f"`{e}`" for e in shown], rows)]
    text.append(scale_targets(counts, engines, get, contexts.get("paper_scale_bench", {})))
    series = [(e, [(n, get(e, n, "warm")) for n in counts if get(e, n, "warm")], False)
              for e in engines]
    text.append("\n" + image(plot("scale.png", "Scale: random whole-motion get, warm", "motions",
                                  "microseconds per get", series), "Scale"))
    return "".join(text)


def scale_targets(counts, engines, get, context):
    """Issue 14: a small get no slower than LMDB warm, and no slower than the best baseline
    cold, at every scale."""
    baselines = [e for e in engines if e != FLOOR and e not in OURS]
    rows = []
    for n in counts:
        ours_warm, lmdb_warm = get("mocapdb", n, "warm"), get("lmdb", n, "warm")
        cold = {e: get(e, n, "cold") for e in baselines}
        cold = {e: v for e, v in cold.items() if v}
        ours_cold = get("mocapdb", n, "cold")
        best = min(cold, key=cold.get) if cold else None
        rows.append([f"{n:,}", fmt_us(ours_warm), fmt_us(lmdb_warm),
                     target_cell(ours_warm, lmdb_warm, TARGETS["warm"]), fmt_us(ours_cold),
                     f"{fmt_us(cold[best])} (`{best}`)" if best else "-",
                     target_cell(ours_cold, cold[best] if best else None, TARGETS["cold"])])
    return "".join([
        "\n", prose("scale/targets"), "\n",
        table(["motions", "mocapdb warm", "lmdb warm", "warm target", "mocapdb cold",
               "best baseline cold", "cold target"], rows),
        "\n", prose("scale/targets-load", load=fmt_load(context.get("load_avg", [])) or "?")])


def target_cell(ours, other, rule):
    if not (ours and other):
        return "-"
    return verdict(meets(ours / other, rule)) + f" ({ours / other:.2f}x)"
