"""The Python package's speed, one run, one machine: a single call, and a
batch of 10,000 distinct Panda states, beside Pinocchio (pip `pin`) when it
is installed: a Python loop over `rnea` / `aba`, and its own batch route
`rneaInParallel` / `abaInParallel` on as many threads as projdyn uses.

    OPENBLAS_NUM_THREADS=1 python python/benchmarks/bench.py

(numpy's BLAS threads otherwise spin on the cores the batch runs on.)
Prints a Markdown table; BENCHMARKS.md keeps the figures.
"""

import os
import timeit
from pathlib import Path

import numpy as np

import projdyn

ROBOTS = Path(__file__).resolve().parents[2] / "robots"
STATES = 10_000


def per_call(f, number):
    """The best of 5 runs of `number` calls, per call (s)."""
    return min(timeit.repeat(f, number=number, repeat=5)) / number


def main():
    rng = np.random.default_rng(1)
    q, qd, qdd = (rng.uniform(-1, 1, (STATES, 7)) for _ in range(3))
    bundled = projdyn.Robot.bundled("panda")
    loaded = projdyn.Robot(ROBOTS / "panda.urdf", tip="panda_link8")
    tau = loaded.inverse_dynamics(q, qd, qdd)
    rows = []
    x = np.zeros(7)
    # For scale: the machine's cost of the cheapest numpy call on 7-vectors.
    rows.append(("numpy: one np.add of two 7-vectors", per_call(lambda: np.add(x, x), 100_000) * 1e9, None))
    for name, robot in (("bundled", bundled), ("loaded from panda.urdf", loaded)):
        single = per_call(lambda: robot.inverse_dynamics(x, x, x), 100_000)
        rows.append((f"projdyn {name}: one inverse_dynamics call", single * 1e9, None))
        for function, third in (("inverse_dynamics", qdd), ("forward_dynamics", tau)):
            f = getattr(robot, function)
            batch = per_call(lambda: f(q, qd, third), 20) / STATES
            rows.append((f"projdyn {name}: {function}, batch of {STATES:,}", batch * 1e9, function))
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
    baseline = {}
    if pin is not None:
        model = pin.buildModelFromUrdf(str(ROBOTS / "panda.urdf"))
        data = model.createData()
        for function, algorithm, third in (("inverse_dynamics", pin.rnea, qdd), ("forward_dynamics", pin.aba, tau)):
            def loop():
                for k in range(STATES):
                    algorithm(model, data, q[k], qd[k], third[k])
            baseline[function] = per_call(loop, 1) / STATES
            rows.append((f"Pinocchio {pin.__version__}: Python loop over {algorithm.__name__}", baseline[function] * 1e9, None))
        threads = os.cpu_count() or 1
        pool = pin.ModelPool(model, threads)
        qT, qdT, qddT, tauT = (np.asfortranarray(a.T) for a in (q, qd, qdd, tau))
        for function, parallel, third in (("inverse_dynamics", pin.rneaInParallel, qddT), ("forward_dynamics", pin.abaInParallel, tauT)):
            batch = per_call(lambda: parallel(threads, pool, qT, qdT, third), 20) / STATES
            rows.append((f"Pinocchio: {parallel.__name__}, {threads} threads, batch of {STATES:,}", batch * 1e9, None))
    print("| what | ns per state | Pinocchio's Python loop / this |")
    print("|---|---|---|")
    for what, ns, function in rows:
        ratio = f"{baseline[function] * 1e9 / ns:.1f}x" if function in baseline else ""
        print(f"| {what} | {ns:,.0f} | {ratio} |")


if __name__ == "__main__":
    main()
