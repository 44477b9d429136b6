"""Line plots with gnuplot (pngcairo if present, else png) into bench/plots/."""

import os
import re
import subprocess
import sys
import tempfile

from reporting.engines import ENGINE_COLORS, PALETTE
from reporting.paths import PLOTS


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
    """series: list of (title, [(x, y)], dashed[, color index]); a series without points is
    left out. Returns the PNG path or None."""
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
        lines.append("plot " + ", ".join(series_command(tmp, i, s) for i, s in enumerate(series)))
        script = os.path.join(tmp, "plot.gp")
        with open(script, "w") as f:
            f.write("\n".join(lines) + "\n")
        result = subprocess.run(["gnuplot", script], capture_output=True, text=True)
        if result.returncode != 0:
            print(f"report.py: gnuplot failed for {file}: {result.stderr}", file=sys.stderr)
            return None
    return out


def series_command(tmp, index, series):
    """Writes one series' points into `tmp` and returns its part of gnuplot's plot command."""
    name, points, dashed, color = series
    data = os.path.join(tmp, f"s{index}.dat")
    with open(data, "w") as f:
        for x, y in points:
            f.write(f"{x} {y}\n")
    rgb = ENGINE_COLORS.get(name, PALETTE[color % len(PALETTE)])
    style = f"linespoints lw 2 dt {2 if dashed else 1} lc rgb '{rgb}' pt {color % 13 + 1}"
    return f"'{data}' using 1:2 with {style} title '{name}'"
