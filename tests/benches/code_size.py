#!/usr/bin/env python3
"""Machine-code size of each generated function's fast path, from the symbols.

    cargo build --release -p projdyn-robots
    python3 tests/benches/code_size.py [robot ...]

A generated function is a small public function that picks the CPU path and
calls the body compiled for AVX2 and FMA (`projdyn::fma::run_with_avx2_fma`
or `with_avx2_fma`, one instance per function, into which the body is
inlined). The fast path's size is that instance's, read with `nm -S` from the
newest `libprojdyn_robots-*.rlib`; the call from the public function to it is
found in `objdump -dr`'s relocations. A function with no CPU path (no
multiply-add, no sine) is its own size. Prints a Markdown table, one row per
function, sizes in bytes.
"""

import glob
import os
import re
import subprocess
import sys


def newest_rlib():
    rlibs = glob.glob("target/release/deps/libprojdyn_robots-*.rlib")
    if not rlibs:
        sys.exit("no target/release/deps/libprojdyn_robots-*.rlib: cargo build --release -p projdyn-robots first")
    return max(rlibs, key=os.path.getmtime)


def sizes(rlib):
    """Every defined symbol's size, by its mangled name."""
    out = subprocess.run(["nm", "-S", rlib], capture_output=True, text=True, check=True).stdout
    table = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4:
            table[parts[3]] = int(parts[1], 16)
    return table


def callees(rlib):
    """The fast-path instances each generated public function calls."""
    out = subprocess.run(["objdump", "-dr", rlib], capture_output=True, text=True, check=True).stdout
    calls = {}
    function = None
    for line in out.splitlines():
        start = re.match(r"^[0-9a-f]+ <(\S+)>:$", line)
        if start:
            function = start.group(1)
            continue
        target = re.search(r"R_X86_64_\w+\s+(_ZN7projdyn3fma\d+(?:run_)?with_avx2_fma17h[0-9a-f]+E)", line)
        if target and function:
            calls.setdefault(function, set()).add(target.group(1))
    return calls


def main():
    robots = sys.argv[1:] or ["panda"]
    rlib = newest_rlib()
    size_of = sizes(rlib)
    calls = callees(rlib)
    print(f"`{os.path.basename(rlib)}`\n")
    print("| robot | function | fast path (bytes) |")
    print("|---|---|---|")
    for robot in robots:
        prefix = f"_ZN14projdyn_robots{len(robot)}{robot}"
        rows = []
        for symbol, size in size_of.items():
            match = re.match(re.escape(prefix) + r"(\d+)(\w+?)17h[0-9a-f]+E$", symbol)
            if not match or len(match.group(2)) != int(match.group(1)):
                continue
            name = match.group(2)
            fast = sum(size_of.get(c, 0) for c in calls.get(symbol, ()))
            rows.append((name, fast or size))
        for name, size in sorted(rows, key=lambda r: -r[1]):
            print(f"| {robot} | {name} | {size:,} |")


if __name__ == "__main__":
    main()
