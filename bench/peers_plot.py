#!/usr/bin/env python3
"""Log-log plot (SVG, standard library only) of the SCALE_FD benchmarks of
fulcrum_bench_peers: forward dynamics time per call against the number of
bodies, chains (solid) and binary trees (dashed), one colour per engine.

    python3 bench/peers_plot.py peers.json docs/peers_scaling.svg
"""
import json
import math
import statistics
import sys
from collections import defaultdict

COLORS = {"fulcrum": "#d62728", "mujoco": "#1f77b4", "mujoco-fused": "#17becf", "dart": "#2ca02c", "bullet": "#ff7f0e",
          "simbody": "#9467bd"}


def main(src, dst):
    runs = defaultdict(list)
    for b in json.load(open(src))["benchmarks"]:
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        if not name.startswith("SCALE_FD/"):
            continue
        _, eng, case = name.split("/")
        shape = case.rstrip("0123456789")
        n = int(case[len(shape):])
        runs[(eng, shape, n)].append(b["cpu_time"])  # ns
    series = defaultdict(list)
    for (eng, shape, n), v in runs.items():
        series[(eng, shape)].append((n, statistics.median(v)))
    xs = [n for s in series.values() for n, _ in s]
    ys = [t for s in series.values() for _, t in s]
    x0, x1 = math.log10(min(xs)), math.log10(max(xs))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    W, H, L, R, T, B = 720, 480, 70, 150, 30, 50
    px = lambda n: L + (math.log10(n) - x0) / (x1 - x0) * (W - L - R)
    py = lambda t: H - B - (math.log10(t) - y0) / (y1 - y0) * (H - T - B)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2 - 60}" y="18">forward dynamics, fixed base</text>']
    for e in range(y0, y1 + 1):
        y = py(10 ** e)
        out.append(f'<line x1="{L}" y1="{y:.1f}" x2="{W - R}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{L - 8}" y="{y + 4:.1f}" text-anchor="end">1e{e - 9} s</text>')
    for n in sorted(set(xs)):
        x = px(n)
        out.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#eee"/>')
        out.append(f'<text x="{x:.1f}" y="{H - B + 16}" text-anchor="middle">{n}</text>')
    out.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">bodies</text>')
    legend_y = T + 10
    for (eng, shape), pts in sorted(series.items()):
        pts.sort()
        c = COLORS.get(eng, "black")
        d = " ".join(f"{px(n):.1f},{py(t):.1f}" for n, t in pts)
        dash = ' stroke-dasharray="5,4"' if shape == "tree" else ""
        out.append(f'<polyline points="{d}" fill="none" stroke="{c}" stroke-width="2"{dash}/>')
        out.append(f'<line x1="{W - R + 10}" y1="{legend_y}" x2="{W - R + 40}" y2="{legend_y}" stroke="{c}" stroke-width="2"{dash}/>')
        out.append(f'<text x="{W - R + 45}" y="{legend_y + 4}">{eng} {shape}</text>')
        legend_y += 18
    out.append("</svg>")
    open(dst, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
