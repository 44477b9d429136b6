"""Sampling a pose at a time (issue 14): ns per sampled pose beside the memcpy floor."""

from reporting.results import us
from reporting.text import data, fmt_us, meets, prose, table, verdict, with_ratio

TARGET = data("targets")["sampling"]
SKELETONS = [("cmu31", "31 (CMU)"), ("nodes38", "38"), ("joints99", "99 (iClone CMU)")]
ORDERS = ["forward", "backward", "random"]
LAYOUTS = ["full", "frame:10", "joint", "joint-frame:10", "full+zstd", "frame:10+zstd",
           "joint-frame:100+zstd"]


def sample_us(runs, rest):
    return us(runs, f"sample_bench:BM_{rest}")


def sampling_section(runs):
    if not any(k.startswith("sample_bench:") for k in runs):
        return ""
    text = [prose("sampling/sampling", target_ns=TARGET["at_most_ns"])]
    for skeleton, label in SKELETONS:
        rows = []
        for order in ORDERS:
            floor = sample_us(runs, f"MemcpyTwoFrames/{skeleton}/{order}")
            rows.append([order, fmt_us(floor)] +
                        [with_ratio(sample_us(runs, f"Sample/{skeleton}/{layout}/{order}"), floor)
                         for layout in LAYOUTS] +
                        [fmt_us(sample_us(runs, f"DatabaseSample/{skeleton}/full/{order}"))])
        text += ["\n", prose("sampling/skeleton", joints=label),
                 table(["order", "memcpy floor"] + [f"`{l}`" for l in LAYOUTS] +
                       ["`Database::Sample` full"], rows)]
    text += ["\n", prose("sampling/target", target_ns=TARGET["at_most_ns"]),
             table(["layout, order", "mocapdb", "memcpy floor", "target"], target_rows(runs)),
             prose("sampling/compressed"), "\n"]
    return "".join(text)


def target_rows(runs):
    skeleton, rule = TARGET["skeleton"], {"at_most": TARGET["at_most_ns"] / 1000}
    rows = []
    for layout in TARGET["layouts"]:
        for order in ORDERS:
            value = sample_us(runs, f"Sample/{skeleton}/{layout}/{order}")
            floor = sample_us(runs, f"MemcpyTwoFrames/{skeleton}/{order}")
            rows.append([f"`{layout}` {order}", fmt_us(value), fmt_us(floor),
                         verdict(meets(value, rule))])
    return rows
