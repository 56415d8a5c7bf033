#!/usr/bin/env python3
"""Figures of a `fulcrum run` output folder (docs/scenarios.md, "Figures").

    python3 scripts/plot_run.py DIR [--format png|svg] [--view side|front] [--quiet]

Reads DIR/signals.csv and DIR/sticks.csv (and DIR/summary.json for the title)
and writes into DIR:
  sticks.png       stick pictures at regular intervals (side view x-z, or front
                   view y-z), the floor line under each (like the paper's
                   Figs. 9, 12, 14, 15)
  torque.png       desired vs measured contact torque per support foot and axis
                   (like Fig. 10)
  foot_angle.png   foot pitch/roll vs floor pitch/roll (like Fig. 11)
  zmp.png          ZMP of each sole over time, with the sole's half length
  com.png          centre of gravity and base height over time
Each figure is drawn only when its columns are in signals.csv. Needs Debian's
python3-matplotlib (scripts/setup.sh installs it).
"""
import argparse
import csv
import json
import os
import sys
from collections import OrderedDict

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("plot_run.py: matplotlib is not installed (Debian: apt-get install python3-matplotlib)")


def read_signals(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"plot_run.py: {path}: empty")
    names = rows[0]
    cols = OrderedDict((n, []) for n in names)
    for r in rows[1:]:
        for n, v in zip(names, r):
            cols[n].append(float(v))
    return cols


def read_sticks(path):
    """{t: {"body": [(name, parent, xyz)], "frame": [...], "sole": {name: [xyz x4]}, "ground": {name: xyz}}}"""
    frames = OrderedDict()
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        for r in reader:
            t = float(r["t"])
            fr = frames.setdefault(t, {"body": [], "frame": [], "sole": OrderedDict(), "ground": {}})
            xyz = (float(r["x"]), float(r["y"]), float(r["z"]))
            k = r["kind"]
            if k in ("body", "frame"):
                fr[k].append((r["name"], r["parent"], xyz))
            elif k == "sole":
                fr["sole"].setdefault(r["name"], []).append(xyz)
            elif k == "ground":
                fr["ground"][r["name"]] = xyz
    return frames


def suffixes(cols, prefix):
    return [n[len(prefix):] for n in cols if n.startswith(prefix)]


def save(fig, out, name, fmt, written):
    path = os.path.join(out, f"{name}.{fmt}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)


def plot_sticks(frames, out, fmt, view, title, written, max_pictures=12):
    if not frames:
        return
    hi = 0 if view == "side" else 1  # horizontal axis: x (side) or y (front)
    times = list(frames.keys())
    if len(times) > max_pictures:  # at most max_pictures, evenly spaced
        k = -(-len(times) // max_pictures)
        times = times[::k]
    n = len(times)
    # Spread the pictures along the horizontal axis so they do not overlap.
    width = 0.0
    for t in times:
        xs = [p[2][hi] for p in frames[t]["body"] + frames[t]["frame"]]
        for pts in frames[t]["sole"].values():
            xs += [p[hi] for p in pts]
        if xs:
            width = max(width, max(xs) - min(xs))
    step = max(width * 1.6, 0.15)
    zmax = max([p[2][2] for t in times for p in frames[t]["body"] + frames[t]["frame"]] + [0.0])
    fig, ax = plt.subplots(figsize=(min(2 + 1.2 * n, 24), 4))
    for i, t in enumerate(times):
        fr = frames[t]
        dx = i * step
        pos = {name: xyz for name, _, xyz in fr["body"]}
        for name, parent, xyz in fr["body"]:
            if parent in pos:
                p = pos[parent]
                ax.plot([p[hi] + dx, xyz[hi] + dx], [p[2], xyz[2]], "-", color="C0", lw=2)
            ax.plot([xyz[hi] + dx], [xyz[2]], "o", color="C0", ms=3)
        for name, parent, xyz in fr["frame"]:
            if parent in pos:
                p = pos[parent]
                ax.plot([p[hi] + dx, xyz[hi] + dx], [p[2], xyz[2]], "-", color="C0", lw=1)
        for pts in fr["sole"].values():
            loop = pts + pts[:1]
            ax.plot([p[hi] + dx for p in loop], [p[2] for p in loop], "-", color="C3", lw=2)
        g = fr["ground"]
        if "origin" in g and ("x_axis" if view == "side" else "y_axis") in g:
            o = g["origin"]
            a = g["x_axis" if view == "side" else "y_axis"]
            d = (a[hi] - o[hi], a[2] - o[2])
            s = step * 0.45
            ax.plot([o[hi] + dx - s * d[0], o[hi] + dx + s * d[0]], [o[2] - s * d[1], o[2] + s * d[1]], "-", color="0.4", lw=1)
        ax.text(dx, zmax + 0.02, f"{t:g} s", ha="center", va="bottom", fontsize=8)
    ax.set_aspect("equal")
    ax.set_ylim(top=zmax + 0.08)
    ax.set_xlabel(("x" if view == "side" else "y") + " [m] (pictures spread out)")
    ax.set_ylabel("z [m]")
    ax.set_title(f"{title}: stick pictures ({view} view)")
    save(fig, out, "sticks", fmt, written)


def plot_signals(cols, out, fmt, title, written):
    t = cols.get("t")
    if t is None:
        return
    feet = suffixes(cols, "tau_d_y.")
    if feet:
        fig, axes = plt.subplots(len(feet), 2, figsize=(10, 3 * len(feet)), squeeze=False)
        for i, f in enumerate(feet):
            for j, (ax_name, c) in enumerate((("roll (x)", "x"), ("pitch (y)", "y"))):
                ax = axes[i][j]
                ax.plot(t, cols[f"tau_d_{c}.{f}"], "--", label="desired")
                ax.plot(t, cols[f"tau_{c}.{f}"], "-", label="measured")
                ax.set_title(f"{f}: contact torque, {ax_name}")
                ax.set_xlabel("t [s]")
                ax.set_ylabel("[N m]")
                ax.legend(fontsize=8)
        fig.suptitle(title)
        save(fig, out, "torque", fmt, written)
    soles = suffixes(cols, "foot_pitch.")
    if soles and "floor_pitch" in cols:
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
        for j, (name, c) in enumerate((("pitch", "pitch"), ("roll", "roll"))):
            ax = axes[j]
            ax.plot(t, [x * 57.29577951308232 for x in cols[f"floor_{c}"]], "k--", label="floor")
            for s in soles:
                ax.plot(t, [x * 57.29577951308232 for x in cols[f"foot_{c}.{s}"]], label=f"foot {s}")
            ax.set_title(f"foot vs floor {name}")
            ax.set_xlabel("t [s]")
            ax.set_ylabel("[deg]")
            ax.legend(fontsize=8)
        fig.suptitle(title)
        save(fig, out, "foot_angle", fmt, written)
    zs = suffixes(cols, "zmp_x.")
    if zs:
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
        for j, c in enumerate(("x", "y")):
            ax = axes[j]
            for s in zs:
                valid = cols[f"zmp_valid.{s}"]
                ys = [v if ok else float("nan") for v, ok in zip(cols[f"zmp_{c}.{s}"], valid)]
                ax.plot(t, [y * 1000 for y in ys], label=s)
            ax.set_title(f"ZMP {c} in the sole frame (blank: unloaded)")
            ax.set_xlabel("t [s]")
            ax.set_ylabel("[mm]")
            ax.legend(fontsize=8)
        fig.suptitle(title)
        save(fig, out, "zmp", fmt, written)
    if "com_z" in cols:
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.2))
        for c in ("x", "y"):
            axes[0].plot(t, cols[f"com_{c}"], label=f"CoG {c}")
        if "rG_x" in cols:
            axes[0].plot(t, cols["rG_x"], "--", label="r_G x (about support)")
        axes[0].set_xlabel("t [s]")
        axes[0].set_ylabel("[m]")
        axes[0].legend(fontsize=8)
        axes[0].set_title("centre of gravity")
        axes[1].plot(t, cols["com_z"], label="CoG z")
        if "base_z" in cols:
            axes[1].plot(t, cols["base_z"], label="base z")
        axes[1].set_xlabel("t [s]")
        axes[1].set_ylabel("[m]")
        axes[1].legend(fontsize=8)
        axes[1].set_title("heights")
        fig.suptitle(title)
        save(fig, out, "com", fmt, written)


def main():
    p = argparse.ArgumentParser(description="Figures of a `fulcrum run` output folder.")
    p.add_argument("dir")
    p.add_argument("--format", choices=("png", "svg"), default="png")
    p.add_argument("--view", choices=("side", "front"), default=None, help="stick pictures (default: the scenario's)")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args()
    sig = os.path.join(a.dir, "signals.csv")
    if not os.path.isfile(sig):
        sys.exit(f"plot_run.py: {sig}: no such file (run 'fulcrum run SCENARIO --out {a.dir}' first)")
    title = os.path.basename(os.path.normpath(a.dir))
    view = a.view
    summary = os.path.join(a.dir, "summary.json")
    if os.path.isfile(summary):
        with open(summary) as f:
            s = json.load(f)
        title = s.get("scenario", title)
        view = view or s.get("view")
    view = view or "side"
    written = []
    plot_signals(read_signals(sig), a.dir, a.format, title, written)
    sticks = os.path.join(a.dir, "sticks.csv")
    if os.path.isfile(sticks):
        plot_sticks(read_sticks(sticks), a.dir, a.format, view, title, written)
    if not a.quiet:
        for w in written:
            print(f"wrote {w}")


if __name__ == "__main__":
    main()
