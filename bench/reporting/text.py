"""Formatting numbers and tables, and filling the prose templates of prose/*.md."""

import functools
import os
import re
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
FRAGMENT_MARKER = re.compile(r"^<!-- ([a-z0-9-]+) -->\n", re.M)


def prose(name, **fields):
    """The fragment "file/fragment" of prose/<file>.md with its {fields} filled in."""
    file, fragment = name.split("/")
    path = os.path.join(HERE, "prose", f"{file}.md")
    texts = fragments(path)
    if fragment not in texts:
        raise KeyError(f"{path}: no fragment <!-- {fragment} -->")
    try:
        return texts[fragment].format(**fields)
    except (KeyError, IndexError, ValueError) as error:
        raise ValueError(f"{path}: fragment <!-- {fragment} -->: {error!r}") from error


@functools.cache
def fragments(path):
    """{name: text} of a prose file. A fragment is every line after its marker line
    `<!-- name -->` up to the next marker, verbatim: its own blank lines are part of it."""
    with open(path) as f:
        parts = FRAGMENT_MARKER.split(f.read())
    if parts[0]:
        raise ValueError(f"{path}:1: text before the first <!-- fragment --> marker")
    names = parts[1::2]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"{path}: fragment <!-- {repeated[0]} --> marked twice")
    return dict(zip(names, parts[2::2]))


def data(name):
    """<name>.toml beside this file: the engines, the paper's numbers, the targets."""
    path = os.path.join(HERE, f"{name}.toml")
    with open(path, "rb") as f:
        try:
            return tomllib.load(f)
        except tomllib.TOMLDecodeError as error:
            raise ValueError(f"{path}: {error}") from error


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


def fmt_load(load, digits=2):
    return ", ".join(f"{x:.{digits}f}" for x in load)


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def with_ratio(value, floor):
    r = ratio(value, floor)
    return fmt_us(value) + ("" if r is None else f" ({fmt_ratio(r)})")


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n" + "\n".join(lines) + "\n\n"


def verdict(ok):
    return "-" if ok is None else ("met" if ok else "**missed**")


def meets(value, rule):
    """Whether `value` keeps a target's rule (at_most, below or at_least: a number), None when
    it was not measured or the row has no rule (for information)."""
    if value is None:
        return None
    if "at_most" in rule:
        return value <= rule["at_most"]
    if "below" in rule:
        return value < rule["below"]
    if "at_least" in rule:
        return value >= rule["at_least"]
    return None


def image(path, alt):
    if path is None:
        return "(plot not drawn: gnuplot or data missing)\n"
    return f"![{alt}](plots/{os.path.basename(path)})\n"
