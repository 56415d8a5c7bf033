#!/usr/bin/env python3
"""Figures of a sweep's results.csv (`fulcrum sweep`, fulcrum.sweep; docs/sweeps.md).

    python3 scripts/plot_sweep.py DIR/results.csv --x KEY [--y KEY] --metric M
            [--by KEY] [--where KEY=VALUE ...] [--mean] [--title TEXT] --out FIG.png|svg

--x and --y: a map of the metric over two swept parameters, with a colour bar
(one panel per value of --by, sharing the colour scale).
--x alone: a line plot of the metric, one line per value of --by (e.g.
controller.balance.kind: 1dof vs 2dof).
Every other swept parameter must be fixed with --where KEY=VALUE (or take one
value), or averaged over with --mean (e.g. over noise seeds: with fell, the
fraction of the runs that fell). Booleans (fell) are drawn as 0/1; empty cells (null metrics, variants
with an error) as gaps. Needs Debian's python3-matplotlib.
"""
import argparse
import csv
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot_sweep.py: matplotlib is not installed (Debian: apt-get install python3-matplotlib)")

FIXED = ("index", "state_hash", "error", "wall_time_s")


def value(text):
    if text == "":
        return None
    if text in ("true", "false"):
        return 1.0 if text == "true" else 0.0
    try:
        return float(text)
    except ValueError:
        return text


def order_key(v):
    return (0, v, "") if isinstance(v, float) else (1, 0.0, str(v))


def fail(msg):
    sys.exit(f"plot_sweep.py: error: {msg}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--x", required=True)
    ap.add_argument("--y")
    ap.add_argument("--metric", required=True)
    ap.add_argument("--by")
    ap.add_argument("--where", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--mean", action="store_true", help="average the metric over the rows of a cell")
    ap.add_argument("--title")
    ap.add_argument("--cmap", default="viridis")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)

    try:
        with open(a.csv, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{a.csv}: {e.strerror}")
    if not rows:
        fail(f"{a.csv}: no rows")
    cols = list(rows[0].keys())
    for k in [a.x, a.y, a.metric, a.by]:
        if k and k not in cols:
            fail(f"{a.csv}: no column '{k}' (columns: {', '.join(cols)})")
    where = {}
    for w in a.where:
        if "=" not in w:
            fail(f"--where {w}: expected KEY=VALUE")
        k, v = w.split("=", 1)
        if k not in cols:
            fail(f"--where {k}: no such column")
        where[k] = v
    rows = [r for r in rows if all(r[k] == v for k, v in where.items())]
    if not rows:
        fail("no row matches the --where filters")
    # The swept parameters are the columns between index and the metrics; we
    # do not know where the metrics start, so: every column with more than one
    # value that is not the metric, x, y, by or a fixed column must not vary.
    metric_cols = set()
    for k in cols:
        if k in FIXED or k in (a.x, a.y, a.by, a.metric) or k in where:
            continue
        if len({r[k] for r in rows}) > 1:
            metric_cols.add(k)
    by_values = sorted({value(r[a.by]) for r in rows}, key=order_key) if a.by else [None]

    def sel(bv):
        return [r for r in rows if not a.by or value(r[a.by]) == bv]

    def check_unique(rs, keys):
        if a.mean:
            return
        seen = set()
        for r in rs:
            t = tuple(r[k] for k in keys)
            if t in seen:
                fail(f"several rows per ({', '.join(keys)}): fix the other swept parameters with --where "
                     f"(columns that vary: {', '.join(sorted(metric_cols))})")
            seen.add(t)

    fig_w = max(6.4, 5.2 * len(by_values)) if a.y else 6.4
    if a.y:
        fig, axes = plt.subplots(1, len(by_values), figsize=(fig_w, 4.2), squeeze=False, constrained_layout=True)
        vals = [value(r[a.metric]) for r in rows if isinstance(value(r[a.metric]), float)]
        vmin, vmax = (min(vals), max(vals)) if vals else (0.0, 1.0)
        if a.metric == "fell" or (vals and all(v in (0.0, 1.0) for v in vals)):
            vmin, vmax = 0.0, 1.0
        im = None
        for ax, bv in zip(axes[0], by_values):
            rs = sel(bv)
            check_unique(rs, (a.x, a.y) + ((a.by,) if a.by else ()))
            xs = sorted({value(r[a.x]) for r in rs}, key=order_key)
            ys = sorted({value(r[a.y]) for r in rs}, key=order_key)
            sums = [[[0.0, 0] for _ in xs] for _ in ys]
            for r in rs:
                m = value(r[a.metric])
                if isinstance(m, float):
                    cell = sums[ys.index(value(r[a.y]))][xs.index(value(r[a.x]))]
                    cell[0] += m
                    cell[1] += 1
            grid = [[c[0] / c[1] if c[1] else float("nan") for c in row] for row in sums]
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap=a.cmap, vmin=vmin, vmax=vmax,
                           extent=None, interpolation="nearest")
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels([f"{x:g}" if isinstance(x, float) else str(x) for x in xs], rotation=45 if len(xs) > 8 else 0)
            ax.set_yticks(range(len(ys)))
            ax.set_yticklabels([f"{y:g}" if isinstance(y, float) else str(y) for y in ys])
            ax.set_xlabel(a.x)
            ax.set_ylabel(a.y)
            if a.by:
                ax.set_title(f"{a.by} = {bv:g}" if isinstance(bv, float) else f"{a.by} = {bv}")
        fig.colorbar(im, ax=list(axes[0]), label=a.metric)
    else:
        fig, ax = plt.subplots(figsize=(fig_w, 4.2), constrained_layout=True)
        for bv in by_values:
            rs = sel(bv)
            check_unique(rs, (a.x,) + ((a.by,) if a.by else ()))
            cells = {}
            for r in rs:
                m = value(r[a.metric])
                c = cells.setdefault(value(r[a.x]), [0.0, 0])
                if isinstance(m, float):
                    c[0] += m
                    c[1] += 1
            xs = sorted(cells, key=order_key)
            ys = [cells[x][0] / cells[x][1] if cells[x][1] else float("nan") for x in xs]
            label = None if bv is None else (f"{a.by} = {bv:g}" if isinstance(bv, float) else f"{a.by} = {bv}")
            ax.plot(xs, ys, marker="o", label=label)
        ax.set_xlabel(a.x)
        ax.set_ylabel(a.metric)
        ax.grid(True, alpha=0.3)
        if a.by:
            ax.legend()
    if where:
        sub = ", ".join(f"{k} = {v}" for k, v in where.items())
        fig.suptitle((a.title + "\n" if a.title else "") + sub, fontsize=10)
    elif a.title:
        fig.suptitle(a.title, fontsize=10)
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
