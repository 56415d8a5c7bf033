#!/usr/bin/env python3
"""Fulcrum against the best Pinocchio/RBDL build, scaled to this machine.

    bench/targets.py YARDSTICK_NS RUN.json [RUN.json ...]

RUN.json: Google Benchmark JSON from fulcrum_bench_algorithms (several runs:
the minimum real time per benchmark is taken, as the peers' numbers are the
minimum of 3 rounds). YARDSTICK_NS: ../shared/perf/yardstick.cpp timed on this
machine; the peer table (../shared/perf/README.md, measured with a yardstick
of 1715 ns) is multiplied by YARDSTICK_NS / 1715. Prints a markdown table:
Fulcrum ns, best peer (scaled), Fulcrum / best, the target ratio and whether
it is met. Two more rows per robot compare the same work as the peers': RNEA
without its in-pass centroidal sums (RNEA_NOCOM; the peers' rnea computes
none) and FK without each body's momentum (FK_NOMOM; Pinocchio's
forwardKinematics(q, v) computes poses and velocities only), against the same
peer cell and target.
"""
import json
import sys

REFERENCE_YARDSTICK = 1715.0
# ../shared/perf/README.md: best peer build per cell, ns per call, that day.
PEERS = {
    "g1": {"ABA": (6845, "Pinocchio/clang"), "RNEA": (2808, "RBDL"), "CRBA": (2808, "Pinocchio/clang"),
           "CENTROIDAL": (2458, "Pinocchio/clang"), "FK": (1625, "Pinocchio/clang")},
    "atlas": {"ABA": (6899, "Pinocchio/clang"), "RNEA": (3239, "Pinocchio/clang"), "CRBA": (2851, "Pinocchio/clang"),
              "CENTROIDAL": (2460, "Pinocchio/clang"), "FK": (1604, "Pinocchio/clang")},
    "nao": {"ABA": (8956, "Pinocchio/clang"), "RNEA": (3908, "Pinocchio/clang"), "CRBA": (3404, "Pinocchio/clang"),
            "CENTROIDAL": (3002, "Pinocchio/clang"), "FK": (1801, "Pinocchio/clang")},
    "h1": {"ABA": (4498, "Pinocchio/clang"), "RNEA": (1862, "RBDL"), "CRBA": (1576, "Pinocchio/clang"),
           "CENTROIDAL": (1592, "Pinocchio/clang"), "FK": (1034, "Pinocchio/clang")},
}
# Benchmarks doing the peers' work of a cell (bench/engine_hooks.h).
LIKE_FOR_LIKE = {"RNEA": "RNEA_NOCOM", "FK": "FK_NOMOM"}
TARGET = {"ABA": 0.5, "RNEA": 0.75, "CRBA": 0.75, "CENTROIDAL": 0.75, "FK": 0.9}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    scale = float(sys.argv[1]) / REFERENCE_YARDSTICK
    best = {}
    for path in sys.argv[2:]:
        for b in json.load(open(path))["benchmarks"]:
            if b.get("run_type", "iteration") != "iteration":
                continue
            best[b["name"]] = min(best.get(b["name"], float("inf")), b["real_time"])
    print(f"Peer times scaled by {sys.argv[1]} / {REFERENCE_YARDSTICK:.0f} = {scale:.3f}.\n")
    print("| robot | algorithm | Fulcrum ns | best peer ns (scaled) | Fulcrum ÷ best | target | met |")
    print("| --- | --- | ---: | ---: | ---: | ---: | --- |")
    for robot, algos in PEERS.items():
        for algo, (ns, who) in algos.items():
            name = f"{algo}/{robot}"
            if name not in best:
                continue
            peer = ns * scale
            r = best[name] / peer
            print(f"| {robot} | {algo} | {best[name]:.0f} | {peer:.0f} {who} | {r:.2f} | ≤ {TARGET[algo]} | "
                  f"{'yes' if r <= TARGET[algo] else 'no'} |")
            like = LIKE_FOR_LIKE.get(algo)
            if like and f"{like}/{robot}" in best:
                t = best[f"{like}/{robot}"]
                r = t / peer
                print(f"| {robot} | {like} (the peers' work) | {t:.0f} | {peer:.0f} {who} | {r:.2f} | "
                      f"≤ {TARGET[algo]} | {'yes' if r <= TARGET[algo] else 'no'} |")


if __name__ == "__main__":
    main()
