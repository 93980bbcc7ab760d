#!/usr/bin/env python3
"""Prints the BENCHMARKS.md tables from criterion's estimates (target/criterion).

Run after `cargo bench -p projdyn-tests --bench dynamics`; every ratio comes
from the same run.
"""
import json
import pathlib
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")


def median_ns(group, bench):
    path = root / group / bench / "new" / "estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["median"]["point_estimate"]


def fmt(ns):
    return f"{ns / 1000:.2f} us" if ns >= 1000 else f"{ns:.1f} ns"


robots = sorted(p.name for p in root.iterdir() if p.is_dir() and p.name not in ("generate", "report"))
functions = ["mass_matrix", "coriolis", "gravity", "m_b_g", "inverse_dynamics", "jacobian"]
print("| robot | function | generated | reference | speed-up |")
print("|---|---|---|---|---|")
for robot in robots:
    for function in functions:
        g = median_ns(robot, f"generated_{function}")
        r = median_ns(robot, f"reference_{function}")
        if g and r:
            print(f"| {robot} | {function} | {fmt(g)} | {fmt(r)} | {r / g:.1f}x |")
print()
print("| robot | generation (parse, derive, emit, format) |")
print("|---|---|")
for robot in robots:
    t = median_ns("generate", robot)
    if t:
        print(f"| {robot} | {t / 1e6:.2f} ms |")
