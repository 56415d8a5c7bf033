#!/usr/bin/env python3
"""What bounds each rigid-body algorithm: counted work per call against the core.

For every robot x algorithm, fulcrum_bench_floor runs CALLS calls on the
benchmark's pool of seeded random states under
`valgrind --tool=callgrind --toggle-collect=fulcrum_floor_loop --dump-instr=yes`;
every executed instruction of the engine library is looked up in
`objdump -d` of that library and classified. Per call this gives:

  instr      instructions executed (all objects; callgrind's Ir)
  libm       of which in libm (the joints' sin and cos)
  fp_add     SSE2 add/sub instructions (scalar or packed), fp_mul multiply,
  fp_div     divide and square root
  flops      floating-point operations (a packed instruction counts 2)
  mem        instructions with a memory operand (loads and stores)
  moves      register and memory moves and shuffles (mov*, unpck*, shuf*):
             SSE2's two-operand form copies a register before most operations

Counts do not depend on the machine's load (callgrind counts, not seconds).
With --times RUN.json (Google Benchmark JSON of fulcrum_bench_algorithms, the
minimum over its entries is used) and the clock measured by
`fulcrum_bench_floor clock` (a chain of dependent one-cycle additions), it adds:

  ns         measured time per call
  IPC        instr / (ns x GHz): instructions retired per cycle
  flop_floor flops at this core's peak for SSE2 doubles without FMA (two
             2-wide add and two 2-wide multiply pipes: 8 flops a cycle), ns
  trig       joints x the measured time of one libm sin + cos pair, ns, when
             the joints' trigonometry runs in libm (the engine's own sinCos is
             engine code: its flops are in the flop count)
  floor      flop_floor + trig; ns / floor says how close the code is to it
  issue      instr / 6 (Zen 3 dispatches at most 6 instructions a cycle), ns:
             the bound of this instruction stream at the front end

Usage: bench/floor.py BUILD_DIR [--robots DIR] [--times RUN.json ...]
       [--algos FK,RNEA,...] [--calls 256] [--markdown]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ALGOS = ["FK", "FK_NOMOM", "CENTROIDAL", "RNEA", "RNEA_NOCOM", "CRBA", "ABA"]
ROBOTS = ["g1", "atlas", "nao", "h1"]
FIXED = {"panda", "double_pendulum"}

ADD = {"addsd", "subsd", "addpd", "subpd", "haddpd", "hsubpd", "addsubpd"}
MUL = {"mulsd", "mulpd"}
DIV = {"divsd", "divpd", "sqrtsd", "sqrtpd"}


def flops_of(mn):
    if mn in ADD or mn in MUL or mn in DIV:
        return 2 if mn.endswith("pd") else 1
    return 0


def disassemble(path):
    """address -> (mnemonic, has memory operand) for every instruction."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-M", "att", path],
                         check=True, capture_output=True, text=True).stdout
    table = {}
    pat = re.compile(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$")
    for line in out.splitlines():
        m = pat.match(line)
        if not m:
            continue
        mn = m.group(2)
        if mn in ("rep", "lock", "notrack", "bnd", "data16") and m.group(3):
            mn = m.group(3).split()[0]
        table[int(m.group(1), 16)] = (mn, "(" in m.group(3))
    return table


def parse_callgrind(path):
    """Self Ir per (object, address); addresses are object-relative."""
    names = {}
    costs = {}
    ob = None
    pos = 0
    skip_next = False
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            c0 = line[0]
            if c0 in "0123456789+-*":
                parts = line.split()
                p = parts[0]
                if p.startswith("0x"):
                    pos = int(p, 16)
                elif p[0] == "+":
                    pos += int(p[1:], 16) if p[1:].startswith("0x") else int(p[1:])
                elif p[0] == "-":
                    pos -= int(p[1:], 16) if p[1:].startswith("0x") else int(p[1:])
                elif p == "*":
                    pass
                else:
                    pos = int(p)
                if skip_next:
                    skip_next = False
                    continue
                ir = int(parts[1]) if len(parts) > 1 else 0
                key = (ob, pos)
                costs[key] = costs.get(key, 0) + ir
                continue
            m = re.match(r"^(c?ob)=\((\d+)\)\s*(.*)$", line)
            if m:
                if m.group(3):
                    names[m.group(2)] = m.group(3)
                if m.group(1) == "ob":
                    ob = names.get(m.group(2), m.group(2))
                continue
            if line.startswith("calls="):
                skip_next = True
    return costs


def count(build, urdf, algo, calls, fixed):
    exe = os.path.join(build, "bench", "fulcrum_bench_floor")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "cg.out")
        cmd = ["valgrind", "--tool=callgrind", "--toggle-collect=fulcrum_floor_loop",
               "--dump-instr=yes", "--dump-line=no", "--callgrind-out-file=" + out,
               exe, "run", urdf, algo, str(calls)] + (["--fixed"] if fixed else [])
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("floor.py: %s failed:\n%s" % (" ".join(cmd), r.stderr[-2000:]))
        info = {}
        for line in r.stdout.splitlines():
            k, _, val = line.partition(" ")
            info[k] = val
        costs = parse_callgrind(out)
    engine = info["engine"].split()[0]
    return costs, engine, int(info["nb"]), int(info["joints"])


_disasm_cache = {}


def classify(costs, engine, calls):
    if engine not in _disasm_cache:
        _disasm_cache[engine] = disassemble(os.path.realpath(engine))
    table = _disasm_cache[engine]
    real_engine = os.path.realpath(engine)
    s = dict(instr=0, libm=0, fp_add=0, fp_mul=0, fp_div=0, flops=0, mem=0, moves=0, engine=0, unknown=0)
    for (ob, addr), ir in costs.items():
        s["instr"] += ir
        if ob and "libm" in os.path.basename(ob):
            s["libm"] += ir
        if ob and os.path.realpath(ob) == real_engine:
            s["engine"] += ir
            ins = table.get(addr)
            if ins is None:
                s["unknown"] += ir
                continue
            mn, mem = ins
            if mn in ADD:
                s["fp_add"] += ir
            elif mn in MUL:
                s["fp_mul"] += ir
            elif mn in DIV:
                s["fp_div"] += ir
            s["flops"] += ir * flops_of(mn)
            if mn.startswith(("mov", "unpck", "shuf", "pshuf")):
                s["moves"] += ir
            if mem:
                s["mem"] += ir
    return {k: v / calls for k, v in s.items()}


def load_times(paths):
    best = {}
    for p in paths:
        with open(p) as f:
            for b in json.load(f)["benchmarks"]:
                if b.get("run_type", "iteration") != "iteration":
                    continue
                name = b["name"].split("/")
                if len(name) < 2:
                    continue
                key = (name[1], name[0])
                t = b["real_time"]
                best[key] = min(best.get(key, t), t)
    return best


def clock(build):
    exe = os.path.join(build, "bench", "fulcrum_bench_floor")
    out = subprocess.run([exe, "clock"], check=True, capture_output=True, text=True).stdout
    vals = dict(line.split() for line in out.splitlines())
    return float(vals["ghz"]), float(vals["sincos_ns"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("build")
    ap.add_argument("--robots", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared", "robots"))
    ap.add_argument("--times", nargs="*", default=[])
    ap.add_argument("--algos", default=",".join(ALGOS))
    ap.add_argument("--only", default=",".join(ROBOTS), help="robot folders")
    ap.add_argument("--calls", type=int, default=256)
    ap.add_argument("--ghz", type=float, help="skip the clock measurement")
    ap.add_argument("--sincos", type=float, help="ns of one sin + cos pair")
    ap.add_argument("--json", help="write the rows here too")
    args = ap.parse_args()

    times = load_times(args.times) if args.times else {}
    ghz, sincos = (args.ghz, args.sincos) if args.ghz else clock(args.build)
    print("clock %.3f GHz (dependent additions), sin+cos %.1f ns" % (ghz, sincos))
    rows = []
    for robot in args.only.split(","):
        d = os.path.join(args.robots, robot)
        urdfs = sorted(f for f in os.listdir(d) if f.endswith(".urdf")) if os.path.isdir(d) else []
        if not urdfs:
            print("floor.py: no URDF in %s, skipped" % d, file=sys.stderr)
            continue
        for algo in args.algos.split(","):
            costs, engine, nb, joints = count(args.build, os.path.join(d, urdfs[0]), algo, args.calls,
                                              robot in FIXED)
            s = classify(costs, engine, args.calls)
            row = dict(robot=robot, algo=algo, nb=nb, joints=joints, **s)
            row["flop_floor_ns"] = s["flops"] / 8.0 / ghz
            row["trig_ns"] = joints * sincos if s["libm"] > joints else 0.0
            row["floor_ns"] = row["flop_floor_ns"] + row["trig_ns"]
            row["issue_ns"] = s["instr"] / 6.0 / ghz
            t = times.get((robot, algo))
            if t is not None:
                row["ns"] = t
                row["ipc"] = s["instr"] / (t * ghz)
                row["x_floor"] = t / row["floor_ns"]
            rows.append(row)
    hdr = ("| robot | algorithm | nb | instr / call | of which libm | FP add / mul / div | flops (per body) "
           "| mem ops | moves | ns | IPC | floor ns (flops + trig) | ns ÷ floor | issue bound ns |")
    print(hdr)
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print("| %s | %s | %d | %.0f | %.0f | %.0f / %.0f / %.0f | %.0f (%.0f) | %.0f | %.0f | %s | %s | %.0f + %.0f = %.0f | %s | %.0f |" % (
            r["robot"], r["algo"], r["nb"], r["instr"], r["libm"], r["fp_add"], r["fp_mul"], r["fp_div"],
            r["flops"], r["flops"] / r["nb"], r["mem"], r["moves"],
            "%.0f" % r["ns"] if "ns" in r else "–", "%.2f" % r["ipc"] if "ipc" in r else "–",
            r["flop_floor_ns"], r["trig_ns"], r["floor_ns"],
            "%.1f" % r["x_floor"] if "x_floor" in r else "–", r["issue_ns"]))
        if r["unknown"] > 0.001 * r["engine"]:
            print("floor.py: %s/%s: %.0f engine instructions not found in the disassembly" %
                  (r["robot"], r["algo"], r["unknown"]), file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(ghz=ghz, sincos_ns=sincos, rows=rows), f, indent=1)


if __name__ == "__main__":
    main()
