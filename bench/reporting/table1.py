"""The paper's Table 1: the nine PhaseQueries through mocapdb, and through BaseX (XML)."""

import re

from reporting.text import data, fmt_load, fmt_us, prose, table

TABLE1 = data("paper")["table1"]
STAGES = ("query_us", "dtw_us", "get_us")


def condition(row):
    return f"Dribble={row['first']}" + (f" & Hand={row['hand']}" if "hand" in row else "")


def short_condition(row):
    return row["first"] + (f" & {row['hand']}" if "hand" in row else "")


def table1_section(runs):
    select = {}  # condition -> {select_bench variant: record}
    query = {}  # (workload, condition) -> record of query_bench
    for key, record in runs.items():
        m = re.match(r"select_bench:BM_Table1/(?:(.+?)/)?(Dribble=.*)$", key)
        if m:
            select.setdefault(m.group(2), {})[m.group(1) or "-"] = record
        m = re.match(r"query_bench:BM_(Table1Eager|Table1LazyFirst)/", key)
        if m and record.get("label"):
            query[(m.group(1), record["label"].strip())] = record
    variants = sorted({v for c in select.values() for v in c}, key=lambda v: (v != "full", v))
    main = variants[0] if variants else None
    rows = [table1_row(row, select.get(condition(row), {}).get(main) if main else None, query)
            for row in TABLE1]
    text = [prose("table1/table1"), "\n",
            table(["condition", "results (paper / ours)", "eager query", "iterations",
                   "lazy query", "total", f"ours: query / DTW / get ({main or '-'})",
                   "dominant stage"], rows)]
    if len(variants) > 1:
        rows = [[short_condition(row)] +
                [fmt_us(select.get(condition(row), {}).get(v, {}).get("us")) for v in variants]
                for row in TABLE1]
        text += ["\n", prose("table1/table1-variants"),
                 table(["condition"] + [f"`{v}`" for v in variants], rows)]
    if not select and not query:
        text += ["\n", prose("table1/table1-not-run")]
    return "".join(text)


def table1_row(paper, record, query):
    """The paper's numbers for one PhaseQuery beside ours (`record`: its select_bench run)."""
    counters = record or {}
    stages = {k: counters[k] for k in STAGES if k in counters}
    dominant = max(stages, key=stages.get).replace("_us", "") if stages else "-"
    eager_run = query.get(("Table1Eager", condition(paper)))
    lazy_run = query.get(("Table1LazyFirst", condition(paper)))
    hits = eager_run.get("hits") if eager_run else counters.get("results")
    # select_bench's counter "iterations" (candidates tried) replaces Google
    # Benchmark's own iteration count in the JSON.
    ours_iterations = f"{counters['iterations']:.0f}" if "iterations" in counters else "-"
    return (short_condition(paper),
            f"{paper['results']} / {'-' if hits is None else f'{hits:.0f}'}",
            f"{paper['eager_ms']} ms / {fmt_us(eager_run['us']) if eager_run else '-'}",
            f"{paper['iterations']} / {ours_iterations}",
            f"{paper['lazy_ms']} ms / {fmt_us(lazy_run['us']) if lazy_run else '-'}",
            f"{paper['total_ms']} ms / {fmt_us(record['us']) if record else '-'}",
            " / ".join(fmt_us(stages.get(k)) for k in STAGES), dominant)


def program_runs(runs, program):
    """{benchmark name: record} of one program's results."""
    prefix = f"{program}:"
    return {k[len(prefix):]: r for k, r in runs.items() if k.startswith(prefix)}


def time_of(mine, name):
    return mine.get(name, {}).get("us")


def phase_query(mine, engine, corpus, mode, q):
    return time_of(mine, f"BM_PhaseQuery/{engine}/{corpus}/{mode}/{q}")


def phases_corpora(mine, workload):
    """The generated corpora ("phases:N") among `workload`'s benchmarks, smallest first."""
    corpora = {k.split("/")[2] for k in mine if k.startswith(f"BM_{workload}/")}
    return sorted((c for c in corpora if c.startswith("phases:")),
                  key=lambda c: int(c.split(":")[1]))


def basex_section(runs, contexts):
    mine = program_runs(runs, "basex_query_bench")
    if not mine:
        return ""
    context = contexts.get("basex_query_bench", {})
    rows = []
    for q, paper in enumerate(TABLE1):
        hits = mine.get(f"BM_PhaseQuery/mocapdb/cmu06/eager/{q}", {}).get("hits")
        rows.append([short_condition(paper), "-" if hits is None else f"{hits:.0f}"] +
                    [fmt_us(phase_query(mine, engine, "cmu06", mode, q))
                     for engine in ("basex", "basex-slots", "mocapdb")
                     for mode in ("eager", "first")] +
                    [f"{paper['eager_ms']} ms", f"{paper['lazy_ms']} ms"])
    generated = phases_corpora(mine, "PhaseQuery")
    text = [prose("table1/basex", round_trip=fmt_us(time_of(mine, "BM_RoundTrip/basex")),
                  date=context.get("date", "?"),
                  load=fmt_load(context.get("load_avg", []), 1) or "?"), "\n",
            table(["condition", "hits", "BaseX eager", "BaseX first", "BaseX eager, slots "
                   "in query", "BaseX first, slots in query", "mocapdb eager",
                   "mocapdb lazy (first)", "paper eager", "paper lazy"], rows)]
    if generated:
        text += ["\n", prose("table1/basex-generated"),
                 table(["phases", "query", "hits", "BaseX eager", "BaseX first",
                        "mocapdb eager", "mocapdb lazy (first)"],
                       generated_rows(mine, generated))]
    text += ["\n", prose("table1/basex-load"), basex_load_table(mine, ["cmu06"] + generated)]
    return "".join(text)


def generated_rows(mine, corpora, basex_per_mocapdb=False):
    """Rows of the three generated-corpus queries per corpus, optionally with BaseX's eager
    time over mocapdb's."""
    rows = []
    for corpus in corpora:
        for q in range(3):
            record = mine.get(f"BM_PhaseQuery/mocapdb/{corpus}/eager/{q}")
            if not record:
                continue
            basex_eager = phase_query(mine, "basex", corpus, "eager", q)
            mocapdb_eager = record.get("us")
            row = [f"{int(corpus.split(':')[1]):,}", record.get("label", "").strip(),
                   f"{record.get('hits', 0):.0f}", fmt_us(basex_eager),
                   fmt_us(phase_query(mine, "basex", corpus, "first", q)), fmt_us(mocapdb_eager),
                   fmt_us(phase_query(mine, "mocapdb", corpus, "first", q))]
            if basex_per_mocapdb:
                row.append(f"{basex_eager / mocapdb_eager:,.0f}x" if basex_eager and mocapdb_eager
                           else "-")
            rows.append(row)
    return rows


def basex_load_table(mine, corpora):
    rows = []
    for corpus in corpora:
        m = mine.get(f"BM_Load/mocapdb/{corpus}", {})
        if m:
            rows.append((corpus, f"{m.get('documents', 0):.0f}", f"{m.get('phases', 0):.0f}",
                         f"{m.get('input_bytes', 0) / 1e6:.2f}",
                         fmt_us(time_of(mine, f"BM_Load/basex/{corpus}")),
                         fmt_us(time_of(mine, f"BM_Load/basex-slots/{corpus}")),
                         fmt_us(m.get("us"))))
    return table(["corpus", "documents", "phases", "input MB", "BaseX (slots resolved)",
                  "BaseX (as written)", "mocapdb annotate"], rows)


def basex_large_section(runs, contexts):
    """The opt-in scale points of basex_query_bench (MOCAPDB_BASEX_PHASES=100000,1000000),
    run apart from bench/run (BaseX takes about 25 minutes to load 1M phases) and kept in
    bench/results/basex_query_bench_large.json."""
    mine = program_runs(runs, "basex_query_bench_large")
    if not mine:
        return ""
    context = contexts.get("basex_query_bench_large", {})
    corpora = phases_corpora(mine, "Load")
    loads = []
    for corpus in corpora:
        m = mine.get(f"BM_Load/mocapdb/{corpus}", {})
        loads.append((f"{int(corpus.split(':')[1]):,}", f"{m.get('documents', 0):.0f}",
                      f"{m.get('input_bytes', 0) / 1e6:.1f}",
                      fmt_us(time_of(mine, f"BM_Load/basex/{corpus}")), fmt_us(m.get("us"))))
    return "".join([
        "\n", prose("table1/basex-large", date=context.get("date", "?"),
                    load=fmt_load(context.get("load_avg", []), 1) or "?"), "\n",
        table(["phases", "query", "hits", "BaseX eager", "BaseX first", "mocapdb eager",
               "mocapdb lazy (first)", "BaseX / mocapdb, eager"],
              generated_rows(mine, corpora, basex_per_mocapdb=True)),
        "\n", prose("table1/basex-large-load"),
        table(["phases", "documents", "input MB", "BaseX (slots resolved)", "mocapdb annotate"],
              loads)])
