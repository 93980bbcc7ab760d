#!/usr/bin/env python3
"""Machine-code size of each generated function's fast path, from the symbols.

    cargo build --release -p projdyn-robots
    cargo build --release -p projdyn-robots --example inline_forms
    python3 tests/benches/code_size.py [robot ...]
    python3 tests/benches/code_size.py --chains

The first form reads the bundled robots; `--chains` the random chains of 2
to 12 joints of the scaling benchmark (`cargo bench -p projdyn-tests
--bench scaling -- --chains`, which it runs: each chain's module built in
release in its own scratch crate), one column per joint count.

A generated function is a small public function that picks the CPU path and
calls the body compiled for AVX2 and FMA (`projdyn::fma::run_with_avx2_fma`
or `with_avx2_fma`, one instance per function, into which the body is
inlined). The fast path's size is that instance's, read with `nm -S` from the
newest `libprojdyn_robots-*.rlib`; the call from the public function to it is
found in `objdump -dr`'s relocations (through the runtime's generic
functions in between: a batch form's goes through `projdyn::batch::batch`). A function with no CPU path (no
multiply-add, no sine) is its own size. Prints a Markdown table, one row per
function, sizes in bytes.

The batch and `f32` forms are `#[inline]`: the library compiles them only
where they are called, so the rlib has none. They are read the same way from
the `inline_forms` example, which takes the address of each; in a linked
binary the calls are resolved, and `objdump -d` names each call's target.
"""

import glob
import os
import re
import subprocess
import sys


INLINE_FORMS = "target/release/examples/inline_forms"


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


AVX2_INSTANCE = re.compile(r"_ZN7projdyn3fma\d+(?:run_)?with_avx2_fma17h[0-9a-f]+E$")


def callees(rlib):
    """The runtime's functions (`projdyn::..`) each function calls, from the relocations."""
    out = subprocess.run(["objdump", "-dr", rlib], capture_output=True, text=True, check=True).stdout
    calls = {}
    function = None
    for line in out.splitlines():
        start = re.match(r"^[0-9a-f]+ <(\S+)>:$", line)
        if start:
            function = start.group(1)
            continue
        # An object's call is a relocation; a linked binary's names its target.
        target = re.search(r"R_X86_64_\w+\s+(?:\.text\.)?(_ZN7projdyn\w+17h[0-9a-f]+E)", line) or re.search(
            r"\s(?:call|jmp)\s+[0-9a-f]+ <(_ZN7projdyn\w+17h[0-9a-f]+E)>", line
        )
        if target and function:
            calls.setdefault(function, set()).add(target.group(1))
    return calls


def fast_path(symbol, size_of, calls, depth=3):
    """The AVX2 and FMA instances `symbol` reaches through the runtime's
    generic functions (a batch form calls `projdyn::batch::batch`, which
    picks the path): their total size, 0 if none."""
    total = 0
    for callee in calls.get(symbol, ()):
        if AVX2_INSTANCE.match(callee):
            total += size_of.get(callee, 0)
        elif depth > 0:
            total += fast_path(callee, size_of, calls, depth - 1)
    return total


def fast_paths(rlib, crate, module):
    """Each generated function of `crate::module` in `rlib`: its fast path's size."""
    size_of = sizes(rlib)
    calls = callees(rlib)
    prefix = f"_ZN{len(crate)}{crate}{len(module)}{module}"
    rows = {}
    for symbol, size in size_of.items():
        match = re.match(re.escape(prefix) + r"(\d+)(\w+?)17h[0-9a-f]+E$", symbol)
        if not match or len(match.group(2)) != int(match.group(1)):
            continue
        fast = fast_path(symbol, size_of, calls)
        rows[match.group(2)] = fast or size
    return rows


def chains():
    """The table over the scaling benchmark's chains of 2 to 12 joints."""
    subprocess.run(
        ["cargo", "bench", "-p", "projdyn-tests", "--bench", "scaling", "--", "--chains"],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    columns = {}
    for n in range(2, 13):
        crate = f"compile_time_chain_{n}"
        rlibs = glob.glob(f"target/compile-time/target/release/deps/lib{crate}-*.rlib")
        if not rlibs:
            sys.exit(f"no rlib of {crate}")
        columns[n] = fast_paths(max(rlibs, key=os.path.getmtime), crate, "arm")
    names = sorted(columns[12], key=lambda f: -columns[12][f])
    print("| function | " + " | ".join(str(n) for n in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for name in names:
        cells = [f"{columns[n][name]:,}" if name in columns[n] else "" for n in columns]
        print(f"| {name} | " + " | ".join(cells) + " |")


def main():
    if sys.argv[1:] == ["--chains"]:
        return chains()
    robots = sys.argv[1:] or ["panda"]
    rlib = newest_rlib()
    forms = INLINE_FORMS if os.path.exists(INLINE_FORMS) else None
    print(f"`{os.path.basename(rlib)}`, the inline forms from `{forms or 'nowhere: build the inline_forms example'}`\n")
    print("| robot | function | fast path (bytes) |")
    print("|---|---|---|")
    for robot in robots:
        rows = fast_paths(rlib, "projdyn_robots", robot)
        if forms:
            rows.update(fast_paths(forms, "projdyn_robots", robot))
        for name, size in sorted(rows.items(), key=lambda r: -r[1]):
            print(f"| {robot} | {name} | {size:,} |")


if __name__ == "__main__":
    main()
