"""Pose search (issue 15): every engine on every corpus, and the plot over frames indexed."""

import re

from reporting.paths import RESULTS
from reporting.plots import plot
from reporting.results import cpu_us, load_pose_search
from reporting.text import data, fmt_load, fmt_us, image, prose, table

_ENGINES = data("engines")
POSE_ENGINES = _ENGINES["pose_search_engine"]
CORPORA = _ENGINES["pose_search_corpus"]
APPROXIMATE = "FaissHnsw"
BOUNDED = "PoseSearch/bounds"


def pose_search_section():
    runs, loads = load_pose_search(RESULTS)
    if not runs:
        return ""
    load_text = "; ".join(f"`{file}` {fmt_load(load)}" for file, load in loads.items() if load)
    rows = [[f"{engine['title']}, k={k}"] +
            [cell(runs.get(f"BM_{engine['benchmark']}/k:{k}/{corpus['name']}"),
                  engine["benchmark"], k) for corpus in CORPORA]
            for engine in POSE_ENGINES for k in (1, 10)]
    text = [prose("pose_search/pose-search", loads=load_text),
            table(["engine"] + [corpus["title"] for corpus in CORPORA], rows)]
    for name, fragment in (("BM_Features", "pose_search/features"),
                           ("BM_PoseIndexBuild/frames:1000000", "pose_search/build")):
        r = runs.get(name)
        if r:
            text.append(prose(fragment, cpu=fmt_us(cpu_us(r)),
                              rate=f"{r['items_per_second'] / 1e6:.2f}"))
    r = runs.get(f"BM_{BOUNDED}/k:1/frames:1000000")
    if r:
        share = r["index_bytes_per_frame"] / r["feature_bytes_per_frame"] * 100
        text.append(prose("pose_search/memory", index_bytes=f"{r['index_bytes_per_frame']:.1f}",
                          feature_bytes=f"{r['feature_bytes_per_frame']:.0f}",
                          share=f"{share:.1f}"))
    text.append("\n" + image(pose_search_plot(runs), "time per 1-NN query against frames"))
    return "".join(text)


def cell(r, benchmark, k):
    """CPU time (wall-clock), with the recall of the approximate engine and the share of rows
    the bounds left to cost."""
    if r is None:
        return "not run"
    text = f"{fmt_us(cpu_us(r))} ({fmt_us(cpu_us(r, 'real_time'))})"
    if benchmark == APPROXIMATE and k == 1:
        text += f", recall@1 {r['recall_at_1']:.4f}, @10 {r['recall_at_10']:.4f}"
    if benchmark == BOUNDED:
        text += f", {r['evaluated_share'] * 100:.3g}% of rows costed"
    return text


def pose_search_plot(runs):
    """CPU time per 1-NN query against the frames indexed, every engine, generated corpora.
    Returns the PNG path or None."""
    series = []
    for i, engine in enumerate(POSE_ENGINES):
        key = engine["benchmark"]
        points = sorted((r["frames"], cpu_us(r)) for name, r in runs.items()
                        if re.fullmatch(rf"BM_{key}/k:1/frames:\d+", name) and "frames" in r)
        series.append((engine["plot_title"], points, key == APPROXIMATE, i))
    return plot("pose_search.png", "Pose search: one 1-NN query, CPU time", "frames indexed",
                "us per query", series)
