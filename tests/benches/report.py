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


robots = sorted(p.name for p in root.iterdir()
                if p.is_dir() and p.name not in ("generate", "report") and not p.name.startswith("control_"))
functions = ["mass_matrix", "coriolis", "gravity", "m_b_g", "dynamics", "inverse_dynamics", "jacobian"]
print("| robot | function | generated | reference | speed-up |")
print("|---|---|---|---|---|")
for robot in robots:
    for function in functions:
        g = median_ns(robot, f"generated_{function}")
        r = median_ns(robot, f"reference_{'m_b_g' if function == 'dynamics' else function}")
        if g and r:
            print(f"| {robot} | {function} | {fmt(g)} | {fmt(r)} | {r / g:.1f}x |")
print()
print("| robot | dynamics (M, b, g in one pass) | M, b, g separately | one pass saves | kinematics (pose, J, Jd qd) | separately | one pass saves |")
print("|---|---|---|---|---|---|---|")
for robot in robots:
    d, s = median_ns(robot, "generated_dynamics"), median_ns(robot, "generated_m_b_g")
    k, t = median_ns(robot, "generated_kinematics"), median_ns(robot, "generated_fk_j_jdqd")
    if d and s and k and t:
        print(f"| {robot} | {fmt(d)} | {fmt(s)} | {100 * (1 - d / s):.0f} % | {fmt(k)} | {fmt(t)} | {100 * (1 - k / t):.0f} % |")
print()
print("| robot | inverse dynamics, path taken | plain path | reference | speed-up, path taken | plain path | dynamics (M, b, g), path taken | plain path |")
print("|---|---|---|---|---|---|---|---|")
for robot in robots:
    i, p = median_ns(robot, "generated_inverse_dynamics"), median_ns(robot, "plain_inverse_dynamics")
    r = median_ns(robot, "reference_inverse_dynamics")
    d, dp = median_ns(robot, "generated_dynamics"), median_ns(robot, "plain_dynamics")
    if i and p and r and d and dp:
        print(f"| {robot} | {fmt(i)} | {fmt(p)} | {fmt(r)} | {r / i:.1f}x | {r / p:.1f}x | {fmt(d)} | {fmt(dp)} |")
print()
print("| robot | sin and cos of every joint, libm | projdyn::trig::sin_cos | inverse dynamics |")
print("|---|---|---|---|")
for robot in robots:
    l, t = median_ns(robot, "libm_sin_cos"), median_ns(robot, "generated_sin_cos")
    i = median_ns(robot, "generated_inverse_dynamics")
    if l and t and i:
        print(f"| {robot} | {fmt(l)} | {fmt(t)} | {fmt(i)} |")
print()
print("| robot | generation (parse, derive, emit, format) |")
print("|---|---|")
for robot in robots:
    t = median_ns("generate", robot)
    if t:
        print(f"| {robot} | {t / 1e6:.2f} ms |")

# Control steps (`cargo bench -p projdyn-tests --bench control`): each law's
# figure includes evaluating the projected dynamics at the state.
laws = ["evaluate", "joint_motion", "joint_motion_passive", "joint_force", "joint_hybrid",
        "force_priority", "task_motion", "task_motion_passive", "task_hybrid", "estimate", "sim_step"]
control = [r for r in ("phantom_omni", "panda") if (root / f"control_{r}").is_dir()]
if control:
    print()
    print("| step | " + " | ".join(control) + " |")
    print("|---|" + "---|" * len(control))
    for law in laws:
        cells = [median_ns(f"control_{r}", law) for r in control]
        print(f"| {law} | " + " | ".join(fmt(c) if c else "-" for c in cells) + " |")
