#!/usr/bin/env python3
"""Markdown tables from fulcrum_bench_peers JSON: median time per call over the
repetitions and the ratio of each peer's time to Fulcrum's.

    python3 bench/peers_table.py peers.json [--time cpu|real]

Benchmark names are OP/engine/case (OP = FD, ID, M, STEP, SCALE_FD). Per
benchmark the value is the median of the per-repetition runs (or of whatever
runs the file holds). Python 3 standard library only.
"""
import argparse
import json
import statistics
from collections import OrderedDict

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
OPS = [("FD", "forward dynamics"), ("ID", "inverse dynamics"), ("M", "mass matrix"),
       ("STEP", "one contact-free step (1 ms)")]


def load(path, key):
    with open(path) as f:
        doc = json.load(f)
    runs = OrderedDict()
    for b in doc["benchmarks"]:
        if b.get("run_type") == "aggregate" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        runs.setdefault(name, []).append(b[key] * UNIT_NS[b.get("time_unit", "ns")])
    med = OrderedDict((n, statistics.median(v)) for n, v in runs.items())
    return doc.get("context", {}), med


def fmt(ns):
    return f"{ns:,.0f}" if ns < 1e5 else f"{ns / 1e3:,.0f} µs"


def table(med, ops, cases, engines, title):
    engines = [e for e in engines if any(f"{op}/{e}/{c}" in med for op in ops for c in cases)]
    out = [f"### {title}", ""]
    head = "| case | " + " | ".join(f"{e} ns" for e in engines) + " | " + \
        " | ".join(f"{e}/fulcrum" for e in engines if e != "fulcrum") + " |"
    out.append(head)
    out.append("|" + " --- |" + " ---: |" * (2 * len(engines) - 1))
    for op in ops:
        for c in cases:
            f = med.get(f"{op}/fulcrum/{c}")
            cells, ratios, any_ = [], [], False
            for e in engines:
                t = med.get(f"{op}/{e}/{c}")
                any_ |= t is not None
                cells.append(fmt(t) if t is not None else "–")
                if e != "fulcrum":
                    ratios.append(f"{t / f:.2f}" if (t is not None and f) else "–")
            if any_:
                label = f"{op} {c}" if len(ops) > 1 else c
                out.append(f"| {label} | " + " | ".join(cells) + " | " + " | ".join(ratios) + " |")
    out.append("")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json")
    ap.add_argument("--time", choices=["cpu", "real"], default="cpu")
    a = ap.parse_args()
    ctx, med = load(a.json, "cpu_time" if a.time == "cpu" else "real_time")
    engines, cases, scale = [], [], []
    for n in med:
        op, e, c = n.split("/", 2)
        if e not in engines:
            engines.append(e)
        lst = scale if op == "SCALE_FD" else cases
        if c not in lst:
            lst.append(c)
    order = ["fulcrum", "mujoco", "mujoco-fused", "dart", "bullet", "simbody", "kdl", "ode"]
    engines.sort(key=lambda e: order.index(e) if e in order else len(order))
    robots = ["nao", "g1", "h1", "atlas", "icub"]
    cases.sort(key=lambda c: (robots.index(c.split("_")[0]) if c.split("_")[0] in robots else 99, c))
    scale.sort(key=lambda c: (c.rstrip("0123456789"), int(c[len(c.rstrip("0123456789")):] or 0)))
    print(f"Median {a.time} time per call over the repetitions; ratio = peer time / Fulcrum time "
          f"(> 1: Fulcrum is faster). {ctx.get('date', '')}\n")
    for op, title in OPS:
        print("\n".join(table(med, [op], cases, engines, f"{op}: {title}")))
    if scale:
        print("\n".join(table(med, ["SCALE_FD"], scale, engines, "SCALE_FD: forward dynamics on chains / binary trees (fixed base)")))


if __name__ == "__main__":
    main()
