#!/usr/bin/env python3
"""Turns Google Benchmark JSON from the Fulcrum benchmarks into markdown tables.

    python3 bench/table.py algorithms.json [scaling.json ...] [--time cpu|real]

Times are the benchmark's cpu_time by default (the process CPU time per call,
which excludes the time the process was descheduled while other jobs ran on
the same cores; --time real for wall-clock). Per benchmark the value is the
median over repetitions: the median of the per-repetition runs when the file
has them, else the "median" aggregate, else the single run. Benchmarks named
ALGO/robot go to the per-robot table; ALGO/shape/N go to the scaling tables. Python 3 standard library only.
"""
import argparse
import json
import statistics
import sys
from collections import OrderedDict

ROBOT_ALGOS = ["FK", "RNEA", "CRBA", "ABA", "CENTROIDAL", "CMM", "CRBA_LTDL"]
ROBOT_ALGO_TITLES = {
    "FK": "FK (q,v)",
    "RNEA": "RNEA",
    "CRBA": "CRBA",
    "ABA": "ABA",
    "CENTROIDAL": "centroidal h_G",
    "CMM": "CMM A_G",
    "CRBA_LTDL": "CRBA+LTDL solve",
}
SCALING_ALGOS = ["ABA", "RNEA", "CRBA"]

# Published ns/call of the best existing libraries on this kind of machine
# (2.1 GHz, g++ 12, floating base), as given in the project brief.
# Fulcrum's target is half of these.
REFERENCE = OrderedDict([
    ("g1", {"ABA": 6500, "RNEA": 2150, "CRBA": 2780, "CENTROIDAL": 2580}),
    ("atlas", {"ABA": 6670, "RNEA": 2510, "CRBA": 2700}),
    ("nao", {"ABA": 9550, "RNEA": 3220, "CRBA": 3460}),
])

UNIT_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
FITS = {}  # "ALGO/shape" -> {"big_o", "coef" (ns), "rms"} from Google Benchmark's complexity fit


def load(paths, time_key):
    """Returns (context of the first file, {run_name: median ns}, {run_name: cv}, counters)."""
    context = None
    samples = OrderedDict()   # run_name -> [ns] per repetition
    aggregates = {}           # (run_name, aggregate_name) -> value (ns or ratio)
    counters = {}
    for p in paths:
        try:
            with open(p) as f:
                doc = json.load(f)
        except (OSError, ValueError) as e:
            print(f"table.py: skipping {p}: {e}", file=sys.stderr)
            continue
        if context is None:
            context = doc.get("context", {})
        for b in doc.get("benchmarks", []):
            name = b.get("run_name", b["name"])
            if b.get("run_type") == "aggregate":
                agg = b.get("aggregate_name", "")
                if agg in ("BigO", "RMS"):
                    fam = name[: -len("_" + agg)] if name.endswith("_" + agg) else name
                    key = "cpu_coefficient" if time_key == "cpu_time" else "real_coefficient"
                    fits = FITS.setdefault(fam, {})
                    if agg == "BigO":
                        fits["big_o"] = b.get("big_o", "?")
                        fits["coef"] = b.get(key, 0.0)
                    else:
                        fits["rms"] = b.get("rms", b.get(time_key, 0.0))
                    continue
                unit = b.get("aggregate_unit", "time")
                val = b.get(time_key, 0.0)
                if unit == "time":
                    val *= UNIT_NS[b.get("time_unit", "ns")]
                aggregates[(name, agg)] = val
                continue
            if "error_occurred" in b and b["error_occurred"]:
                continue
            ns = b[time_key] * UNIT_NS[b.get("time_unit", "ns")]
            samples.setdefault(name, []).append(ns)
            counters[name] = {k: v for k, v in b.items() if k in ("nv", "nb")}
    med, cv = OrderedDict(), {}
    for name, xs in samples.items():
        med[name] = statistics.median(xs)
        if len(xs) > 1 and statistics.mean(xs) > 0:
            cv[name] = statistics.stdev(xs) / statistics.mean(xs)
    for (name, agg), val in aggregates.items():
        if agg == "median" and name not in med:
            med[name] = val
        if agg == "cv" and name not in cv:
            cv[name] = val
    for (name, agg), _ in aggregates.items():
        if name not in med and (name, "mean") in aggregates:
            med[name] = aggregates[(name, "mean")]
    reps = max((len(x) for x in samples.values()), default=0)
    return context or {}, med, cv, counters, reps


def fmt_ns(x):
    if x is None:
        return "–"
    return f"{x:,.0f}"


def split(name):
    parts = name.split("/")
    if len(parts) == 2:
        return ("robot", parts[0], parts[1], None)
    if len(parts) == 3 and parts[2].isdigit():
        return ("scaling", parts[0], parts[1], int(parts[2]))
    return (None, None, None, None)


def robot_tables(med, cv, counters, out):
    robots = OrderedDict()
    for name, ns in med.items():
        kind, algo, robot, _ = split(name)
        if kind != "robot":
            continue
        robots.setdefault(robot, {})[algo] = (ns, cv.get(name), counters.get(name, {}))
    if not robots:
        return
    # Robots with published reference numbers first, then alphabetical.
    order = {r: i for i, r in enumerate(REFERENCE)}
    robots = OrderedDict(sorted(robots.items(), key=lambda kv: (order.get(kv[0], len(order)), kv[0])))
    algos = [a for a in ROBOT_ALGOS if any(a in r for r in robots.values())]
    algos += sorted({a for r in robots.values() for a in r} - set(algos))
    out.append("| robot | nv | " + " | ".join(ROBOT_ALGO_TITLES.get(a, a) for a in algos) + " |")
    out.append("| --- | ---: | " + " | ".join("---:" for _ in algos) + " |")
    worst_cv = 0.0
    for robot, row in robots.items():
        nv = next((int(c["nv"]) for (_, _, c) in row.values() if "nv" in c), None)
        cells = []
        for a in algos:
            if a in row:
                ns, c, _ = row[a]
                cells.append(fmt_ns(ns))
                if c is not None:
                    worst_cv = max(worst_cv, c)
            else:
                cells.append("–")
        out.append(f"| {robot} | {nv if nv is not None else '?'} | " + " | ".join(cells) + " |")
    out.append("")
    out.append(f"ns per call, median over repetitions; largest coefficient of variation: {100 * worst_cv:.1f} %.")
    out.append("")

    # Against the published numbers and the target (half of them).
    rows = []
    for robot, ref in REFERENCE.items():
        if robot not in robots:
            continue
        for algo, ref_ns in ref.items():
            cands = [algo] if algo != "CENTROIDAL" else ["CENTROIDAL", "CMM"]
            for a in cands:
                if a not in robots[robot]:
                    continue
                ns = robots[robot][a][0]
                target = ref_ns / 2
                status = "meets target" if ns <= target else (
                    "beats reference" if ns <= ref_ns else "slower than reference")
                rows.append(f"| {robot} | {ROBOT_ALGO_TITLES.get(a, a)} | {ref_ns} | {target:.0f} | "
                            f"{ns:.0f} | {ns / ref_ns:.2f} | {ns / target:.2f} | {status} |")
    if rows:
        out.append("| robot | algorithm | reference ns | target ns | Fulcrum ns | Fulcrum / reference | Fulcrum / target | status |")
        out.append("| --- | --- | ---: | ---: | ---: | ---: | ---: | --- |")
        out.extend(rows)
        out.append("")
        out.append("Reference: published ns/call of the best existing libraries (2.1 GHz, g++ 12, floating base); "
                   "the reference for centroidal momentum is compared with both Fulcrum routines.")
        out.append("")


def scaling_tables(med, out):
    data = OrderedDict()  # shape -> algo -> N -> ns
    for name, ns in med.items():
        kind, algo, shape, n = split(name)
        if kind != "scaling":
            continue
        data.setdefault(shape, {}).setdefault(algo, {})[n] = ns
    for shape, per_algo in data.items():
        algos = [a for a in SCALING_ALGOS if a in per_algo] + sorted(set(per_algo) - set(SCALING_ALGOS))
        ns_all = sorted({n for a in per_algo.values() for n in a})
        out.append(f"**{shape}** (fixed base, N revolute bodies)")
        out.append("")
        out.append("| N | " + " | ".join(f"{a} ns | {a} ns/body" for a in algos) + " |")
        out.append("| ---: | " + " | ".join("---: | ---:" for _ in algos) + " |")
        for n in ns_all:
            cells = []
            for a in algos:
                ns = per_algo[a].get(n)
                cells.append(fmt_ns(ns))
                cells.append("–" if ns is None else f"{ns / n:.0f}")
            out.append(f"| {n} | " + " | ".join(cells) + " |")
        out.append("")
        # Growth between the smallest and largest N: time ratio vs size ratio.
        if len(ns_all) >= 2:
            lo, hi = ns_all[0], ns_all[-1]
            parts = []
            for a in algos:
                t = per_algo[a]
                if lo in t and hi in t:
                    parts.append(f"{a} x{t[hi] / t[lo]:.0f}")
            out.append(f"From N={lo} to N={hi} (x{hi // lo}): " + ", ".join(parts) + ".")
            out.append("")
        fits = [(a, FITS.get(f"{a}/{shape}")) for a in algos]
        fits = [f"{a} {f['coef']:.3g} {f['big_o']}" + (f" (RMS {100 * f['rms']:.0f} %)" if "rms" in f else "")
                for a, f in fits if f and "coef" in f]
        if fits:
            out.append("Complexity fit (Google Benchmark, ns): " + ", ".join(fits) + ".")
            out.append("")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="+")
    ap.add_argument("--time", choices=["real", "cpu"], default="cpu",
                    help="cpu_time (default: robust to time-slicing on a shared machine) or real_time")
    args = ap.parse_args()
    ctx, med, cv, counters, reps = load(args.json, args.time + "_time")
    out = []
    caches = ", ".join(f"L{c['level']} {c['type'][0].lower()} {c['size'] // 1024} KiB"
                       for c in ctx.get("caches", []))
    out.append(f"<!-- {ctx.get('date', '?')} host={ctx.get('host_name', '?')} "
               f"cpus={ctx.get('num_cpus', '?')} mhz={ctx.get('mhz_per_cpu', '?')} "
               f"libbenchmark={ctx.get('library_build_type', '?')} caches=[{caches}] "
               f"repetitions={reps} time={args.time} -->")
    out.append("")
    robot_tables(med, cv, counters, out)
    scaling_tables(med, out)
    sys.stdout.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
