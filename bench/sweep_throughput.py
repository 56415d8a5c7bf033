#!/usr/bin/env python3
"""Sweep throughput (docs/performance.md, "Sweeps"): variant-steps per second
of the humanoid push-recovery study's variants (scenarios/sweeps/push_recovery.yaml:
the one-legged humanoid, a 10 ms torso push at t = 1 s, 2.5 s each; here N
directions at 1.5 N s, 2DOF) on 1 and 2 local threads and on a
Dask LocalCluster (2 worker processes x 1 thread, loopback), and the Dask
overhead per variant (a sweep of 1-step variants through the cluster vs local).

    PYTHONPATH=build/python /usr/bin/python3 bench/sweep_throughput.py [--variants 16] [--duration 2.5]

Prints one line per configuration. A measurement, not a test: the numbers
depend on the machine and its load.
"""
import argparse
import os
import pathlib
import sys
import time

import fulcrum

ROOT = pathlib.Path(__file__).resolve().parents[1]


def spec(n, duration):
    # n pushes around the compass at 1.5 N s, 2DOF loop: the humanoid study's
    # variants (push_recovery.yaml) at a fixed magnitude.
    return {
        "base": str(ROOT / "scenarios" / "humanoid_push_one_leg.yaml"),
        "set": {"physics.duration": duration,
                "pushes[0]": {"t": 1.0, "duration": 0.01, "link": "torso", "impulse": 1.5, "direction_deg": 0,
                              "offset": [0, 0, 0.05]}},
        "parameters": [{"key": "pushes[0].direction_deg", "range": {"start": 0, "stop": 360 - 360 / n, "step": 360 / n}}],
        "metrics": ["fell", "steps"],
    }


def timed(f):
    t0 = time.perf_counter()
    rows = f()
    return time.perf_counter() - t0, rows


def cpu_timed(f):
    # Wall time and this process's CPU time (all threads): CPU / wall is the
    # parallelism the machine gave the run.
    c0, t0 = time.process_time(), time.perf_counter()
    rows = f()
    return time.perf_counter() - t0, time.process_time() - c0, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=16)
    ap.add_argument("--duration", type=float, default=2.5)
    ap.add_argument("--overhead-variants", type=int, default=200)
    a = ap.parse_args()
    with open("/proc/loadavg") as f:
        print(f"load average before: {' '.join(f.read().split()[:3])}, cores: {os.cpu_count()}")
    s = spec(a.variants, a.duration)
    results = {}
    for jobs in (1, 2):
        wall, cpu, rows = cpu_timed(lambda: fulcrum.sweep(s, jobs=jobs))
        steps = sum(r["steps"] for r in rows)
        results[jobs] = rows
        print(f"local jobs={jobs}: {len(rows)} variants, {steps} steps in {wall:.2f} s: "
              f"{steps / wall:,.0f} variant-steps/s, {wall / len(rows):.3f} s per variant; "
              f"CPU {cpu:.2f} s (CPU/wall {cpu / wall:.2f}), {steps / cpu:,.0f} variant-steps per CPU second")
    try:
        import distributed
    except ImportError:
        print("dask: distributed is not installed (Debian: python3-distributed)")
        return
    cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, host="127.0.0.1",
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    try:
        client.run(lambda: __import__("fulcrum"))  # warm the workers' imports
        wall, rows = timed(lambda: fulcrum.sweep(s, client=client))
        steps = sum(r["steps"] for r in rows)
        same = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows] == \
               [{k: v for k, v in r.items() if k != "wall_time_s"} for r in results[2]]
        print(f"dask LocalCluster 2x1: {len(rows)} variants, {steps} steps in {wall:.2f} s: "
              f"{steps / wall:,.0f} variant-steps/s (rows identical to local: {same})")
        # Overhead: 1-step variants (duration = dt), one per task, cluster vs local.
        o = spec(a.overhead_variants, 0.00025)
        wl, rl = timed(lambda: fulcrum.sweep(o, jobs=2))
        wd, rd = timed(lambda: fulcrum.sweep(o, client=client, batch_size=1))
        n = len(rl)
        print(f"dask overhead: {n} one-step variants, one per task: local 2 threads {wl:.2f} s, "
              f"cluster {wd:.2f} s: {(wd - wl) / n * 1e3:.1f} ms per variant (task)")
        wb, _ = timed(lambda: fulcrum.sweep(o, client=client))
        print(f"dask overhead, default batches (4 per worker thread): cluster {wb:.2f} s: "
              f"{(wb - wl) / n * 1e3:.2f} ms per variant")
    finally:
        client.close()
        cluster.close()
        with open("/proc/loadavg") as f:
            print(f"load average after: {' '.join(f.read().split()[:3])}")


if __name__ == "__main__":
    sys.exit(main())
