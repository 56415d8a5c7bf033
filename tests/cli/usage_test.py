#!/usr/bin/env python3
"""Every command and option of `fulcrum --help` is in docs/cli.md's synopsis and
in the usage comment at the top of apps/cli/main.cpp, and neither lists a
command or an option the tool does not have.

usage_test.py FULCRUM_EXE SOURCE_DIR
"""
import re
import subprocess
import sys

exe, src = sys.argv[1], sys.argv[2]


def help_text(*args):
    r = subprocess.run([exe, *args, "--help"], capture_output=True, text=True, timeout=60)
    if r.returncode != 0:
        sys.exit(f"'fulcrum {' '.join(args)} --help' exited {r.returncode}: {r.stderr}")
    return r.stdout


def section(text, title):
    """The lines of a CLI11 help section (OPTIONS:, SUBCOMMANDS:)."""
    out, on = [], False
    for line in text.splitlines():
        if re.match(r"^[A-Z][A-Za-z ]*:\s*$", line):
            on = line.strip().lower() == title.lower()
            continue
        if on:
            out.append(line)
    return out


commands = []
for line in section(help_text(), "SUBCOMMANDS:"):
    m = re.match(r"^\s+([a-z][a-z-]*)\s", line)
    if m:
        commands.append(m.group(1))
if not commands:
    sys.exit("no commands found in 'fulcrum --help'")

options = {}
for c in commands:
    opts = set()
    for line in section(help_text(c), "OPTIONS:"):
        m = re.match(r"^\s{1,4}(\S.*?)(\s{2,}|$)", line)  # the option column, not a wrapped description
        if m:
            opts.update(re.findall(r"(?<![\w-])--[A-Za-z][A-Za-z-]*", m.group(1)))
    opts.discard("--help")
    options[c] = opts


def synopsis(lines, what):
    """Command -> the text of its synopsis lines ('fulcrum CMD ...' and the
    indented lines after it), and the definition of INERTIA FLAGS."""
    per, cur, flags = {}, None, ""
    for line in lines:
        m = re.match(r"^\s*fulcrum ([a-z][a-z-]*)\b(.*)$", line)
        if m and not line.strip().startswith("fulcrum --"):
            cur = m.group(1)
            per[cur] = per.get(cur, "") + " " + m.group(2)
        elif line.strip().startswith("INERTIA FLAGS"):
            flags += line
            cur = None
        elif cur and re.match(r"^\s{6,}\S", line):
            per[cur] += " " + line
        else:
            cur = None
    if not per:
        sys.exit(f"{what}: no synopsis lines found")
    return per, flags


def code_block_after(path, heading_line_pred):
    text = open(path, encoding="utf-8").read()
    m = re.search(r"```\n(fulcrum .*?)```", text, re.S)
    if not m:
        sys.exit(f"{path}: no synopsis block (a ``` block starting with 'fulcrum ')")
    return m.group(1).splitlines()


def main_comment(path):
    lines = []
    for line in open(path, encoding="utf-8"):
        if not line.startswith("//"):
            break
        lines.append(line[2:].rstrip("\n"))
    return lines


failures = []
for what, lines in (("docs/cli.md", code_block_after(f"{src}/docs/cli.md", None)),
                    ("apps/cli/main.cpp", main_comment(f"{src}/apps/cli/main.cpp"))):
    per, flags = synopsis(lines, what)
    for c in commands:
        if c not in per:
            failures.append(f"{what}: command '{c}' missing from the synopsis")
            continue
        text = per[c] + (flags if "INERTIA FLAGS" in per[c] else "")
        listed = set(re.findall(r"(?<![\w-])--[A-Za-z][A-Za-z-]*", text))
        for o in sorted(options[c] - listed):
            failures.append(f"{what}: 'fulcrum {c}' option {o} missing from the synopsis")
        for o in sorted(listed - options[c] - {"--help", "--version"}):
            failures.append(f"{what}: 'fulcrum {c}' lists {o}, which the tool does not have")
    for c in sorted(set(per) - set(commands)):
        failures.append(f"{what}: lists command '{c}', which the tool does not have")

checked = sum(len(v) for v in options.values())
for f in failures:
    print(f)
print(f"{len(commands)} commands, {checked} options checked against docs/cli.md and apps/cli/main.cpp")
sys.exit(1 if failures else 0)
