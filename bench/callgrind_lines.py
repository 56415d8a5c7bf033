#!/usr/bin/env python3
"""Attributes callgrind instruction counts to source lines *through inlining*.

callgrind_annotate charges each instruction to its innermost inlined line
(usually an Eigen or SSE header), which hides which algorithm line it came
from. This script reads a callgrind file written with --dump-instr=yes, maps
every instruction address of one object to its inline chain with
`addr2line -i`, and charges the cost to the outermost frame that lies in a
file matching --focus (default: Fulcrum's engine/ sources), so that e.g. a
6x6 product in aba.cpp is charged to that line of aba.cpp.

    valgrind --tool=callgrind --dump-instr=yes --toggle-collect='fulcrum::aba(*' \\
        --callgrind-out-file=cg.out build/bench/fulcrum_bench_algorithms \\
        --benchmark_filter='^ABA/g1$' --benchmark_min_time=0.05
    python3 bench/callgrind_lines.py cg.out --calls 'fulcrum::aba(' [--top 40]

--calls FN divides by the number of calls of FN (found in the file) to show
instructions per call. Needs binutils' addr2line; python3 stdlib only.
"""
import argparse
import collections
import re
import subprocess
import sys


def parse(path):
    """Returns ({(object, address): self Ir}, {function name: calls}) for instruction positions."""
    names = {"ob": {}, "fn": {}, "fl": {}, "cob": {}, "cfn": {}, "cfl": {}}
    cost = collections.Counter()
    calls = collections.Counter()
    ob = None
    fn = None
    cfn = None
    last = [0, 0]  # instr, line
    skip_next = False
    positions = 2
    name_re = re.compile(r"^\((\d+)\)(?: (.*))?$")

    def resolve(kind, val):
        table = names["ob" if kind in ("ob", "cob") else "fn" if kind in ("fn", "cfn") else "fl"]
        m = name_re.match(val)
        if not m:
            return val
        idx, nm = m.group(1), m.group(2)
        if nm is not None:
            table[idx] = nm
        return table.get(idx, idx)

    def sub(tok, prev):
        if tok == "*":
            return prev
        if tok[0] in "+-":
            return prev + int(tok, 0)
        return int(tok, 0)

    with open(path) as f:
        for raw in f:
            line = raw.rstrip("\n")
            if not line:
                continue
            c = line[0]
            if c.isdigit() or c in "+-*" or line.startswith("0x"):
                toks = line.split()
                instr = sub(toks[0], last[0])
                ln = sub(toks[1], last[1]) if positions > 1 else 0
                last = [instr, ln]
                ir = int(toks[positions]) if len(toks) > positions else 0
                if skip_next:
                    skip_next = False
                    continue
                cost[(ob, instr)] += ir
                continue
            key, _, val = line.partition("=")
            if key == "positions":
                positions = len(val.split())
            elif key == "ob":
                ob = resolve("ob", val)
            elif key == "fn":
                fn = resolve("fn", val)
            elif key in ("fl", "fi", "fe", "cfi", "cfl"):
                resolve("fl", val)
            elif key == "cob":
                resolve("cob", val)
            elif key == "cfn":
                cfn = resolve("cfn", val)
            elif key == "calls":
                calls[cfn] += int(val.split()[0])
                skip_next = True
    return cost, calls


def inline_chains(binary, addrs):
    """addr -> [(function, file, line)] innermost first (addr2line -i)."""
    out = {}
    if not addrs:
        return out
    inp = "\n".join(hex(a) for a in addrs) + "\n"
    # A sentinel address after each query separates the variable-length answers.
    res = subprocess.run(["addr2line", "-i", "-f", "-C", "-a", "-e", binary], input=inp,
                         capture_output=True, text=True, check=True)
    cur = None
    lines = res.stdout.splitlines()
    i = 0
    while i < len(lines):
        l = lines[i]
        if l.startswith("0x") and re.fullmatch(r"0x[0-9a-f]+", l):
            cur = int(l, 16)
            out[cur] = []
            i += 1
            continue
        func = l
        loc = lines[i + 1] if i + 1 < len(lines) else "??:0"
        i += 2
        file, _, ln = loc.rpartition(":")
        ln = ln.split()[0] if ln else "0"
        out[cur].append((func, file, int(ln) if ln.isdigit() else 0))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("callgrind_out")
    ap.add_argument("--binary", help="object to resolve (default: the one with the most cost)")
    ap.add_argument("--focus", default="/engine/", help="substring of the source files to charge")
    ap.add_argument("--calls", help="divide by the call count of the function whose name starts with this")
    ap.add_argument("--top", type=int, default=40)
    args = ap.parse_args()

    cost, calls = parse(args.callgrind_out)
    total = sum(cost.values())
    per_ob = collections.Counter()
    for (ob, _), ir in cost.items():
        per_ob[ob] += ir
    binary = args.binary or per_ob.most_common(1)[0][0]
    ncalls = 1
    if args.calls:
        ncalls = sum(n for f, n in calls.items() if f and f.startswith(args.calls)) or 1
    addrs = sorted(a for (ob, a) in cost if ob == binary)
    chains = inline_chains(binary, addrs)

    by_line = collections.Counter()
    by_fn = collections.Counter()
    for (ob, a), ir in cost.items():
        if ob != binary:
            other = "(other object) " + str(ob).rsplit("/", 1)[-1]
            by_line[(other, 0)] += ir
            by_fn[other] += ir
            continue
        chain = chains.get(a, [])
        hit = None
        # addr2line -i lists the innermost frame first; each entry's function is the
        # one that contains that line. Charge the outermost frame in a focus file.
        for func, file, ln in reversed(chain):
            if args.focus in file:
                hit = (file.split("/work/main/")[-1], ln)
                by_fn[func.replace("(anonymous namespace)", "{anon}").split("(")[0]] += ir
                break
        if hit is None:
            hit = ("(outside focus) " + (chain[0][1].rsplit("/", 1)[-1] if chain else "?"), 0)
            by_fn["(outside focus)"] += ir
        by_line[hit] += ir

    print(f"object: {binary}")
    print(f"total Ir {total:,}; calls of {args.calls!r}: {ncalls}; Ir per call {total / ncalls:,.0f}")
    print()
    print(f"{'Ir/call':>10} {'%':>6}  function (outermost frame in {args.focus!r})")
    for fn, ir in by_fn.most_common(12):
        print(f"{ir / ncalls:>10,.0f} {100 * ir / total:>5.1f}%  {fn}")
    print()
    print(f"{'Ir/call':>10} {'%':>6}  source line (outermost frame in {args.focus!r})")
    src_cache = {}
    for (file, ln), ir in by_line.most_common(args.top):
        text = ""
        if ln > 0:
            path = "/work/main/" + file if not file.startswith("/") else file
            if path not in src_cache:
                try:
                    with open(path) as f:
                        src_cache[path] = f.read().splitlines()
                except OSError:
                    src_cache[path] = []
            src = src_cache[path]
            if 0 < ln <= len(src):
                text = src[ln - 1].strip()
        print(f"{ir / ncalls:>10,.0f} {100 * ir / total:>5.1f}%  {file}:{ln}  {text[:90]}")


if __name__ == "__main__":
    sys.exit(main())
