"""Import: throughput and database size per engine, and where mocapdb's import time goes."""

from reporting.engines import engine_order
from reporting.results import split
from reporting.text import data, meets, prose, table, verdict

TARGETS = data("targets")
BREAKDOWN_TARGET = TARGETS["import_breakdown"]


def import_section(runs):
    keys = sorted((k for k in runs if k.startswith("BM_Import/")),
                  key=lambda k: (engine_order(split(k)[1][0]), k))
    if not keys:
        return ""
    rows = [import_row(corpus, split(k)[1], runs[k])
            for corpus in ("cmu-files", "generated-2548") for k in keys if split(k)[1][2] == corpus]
    return "".join([prose("imports/import", **TARGETS["import"]), "\n",
                    table(["corpus", "engine, layout", "motions", "input MB", "seconds", "MB/s",
                           "database MB", "database / input"], rows)])


def import_row(corpus, parts, r):
    engine = f"`{parts[0]}` {parts[1]}"
    if r["us"] is None:
        return (corpus, engine, "skipped: " + r.get("error_message", ""), "", "", "", "", "")
    seconds = r["us"] / 1e6
    mb_in = r.get("input_bytes", 0) / 1e6
    return (corpus, engine, f"{r.get('motions', 0):.0f}", f"{mb_in:.1f}", f"{seconds:.2f}",
            f"{mb_in / seconds:.0f}", f"{r.get('db_bytes', 0) / 1e6:.1f}",
            f"{r.get('db_per_input', 0):.3f}")


def import_breakdown_section(runs):
    """Where `mocapdb import` spends its time against parsing alone (issue 13)."""
    rows, target = [], "\n"
    for jobs in (1, 2):
        parse = runs.get(f"import_breakdown_bench:BM_ParseOnly/jobs:{jobs}")
        imp = runs.get(f"import_breakdown_bench:BM_ImportFiles/jobs:{jobs}")
        if not parse or not imp or parse["us"] is None or imp["us"] is None:
            continue
        mb = parse.get("bytes_per_second", 0) * parse["us"] / 1e6 / 1e6
        p_s, i_s = parse["us"] / 1e6, imp["us"] / 1e6
        rows.append((str(jobs), f"{mb:.1f}", f"{p_s:.3f}", f"{mb / p_s:.0f}", f"{i_s:.3f}",
                     f"{mb / i_s:.0f}", f"{i_s / p_s:.2f}x") +
                    tuple(f"{imp.get(k, 0):.3f}" for k in
                          ("read_s", "parse_s", "wait_s", "put_s", "commit_s")))
        if jobs == BREAKDOWN_TARGET["jobs"]:
            target = breakdown_target_text(imp, i_s / p_s, i_s)
    if not rows:
        return ""
    return "".join([prose("imports/breakdown"), "\n",
                    table(["jobs", "BVH MB", "parse only s", "MB/s", "import s", "MB/s",
                           "import / parse", "read s", "parse s", "wait s", "put s", "commit s"],
                          rows),
                    "\n", target])


def breakdown_target_text(imp, import_per_parse, import_s):
    stored = imp.get("put_s", 0) + imp.get("commit_s", 0)
    return prose("imports/breakdown-target", limit=BREAKDOWN_TARGET["at_most"],
                 jobs=BREAKDOWN_TARGET["jobs"], ratio=f"{import_per_parse:.2f}x",
                 verdict=verdict(meets(import_per_parse, BREAKDOWN_TARGET)),
                 stored=f"{stored:.3f}", share=f"{100 * stored / import_s:.0f}",
                 wait=f"{imp.get('wait_s', 0):.3f}")
