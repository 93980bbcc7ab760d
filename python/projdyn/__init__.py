"""projdyn: closed-form robot dynamics from a robot file.

A robot is a bundled robot's generated code (``Robot.bundled("panda")``,
``bundled_robots()`` lists them) or any robot file compiled in memory at
load (``Robot("my_arm.yaml")``, ``Robot("arm.urdf", tip="tool0")``). Every
function the generator emits is a method of the same name, numpy float64 in
and out: a ``(dof,)`` argument gives one result, a ``(k, dof)`` argument k
results stacked on a leading axis, computed in Rust.

    >>> import numpy as np, projdyn
    >>> panda = projdyn.Robot.bundled("panda")
    >>> tau = panda.inverse_dynamics(np.zeros(7), np.zeros(7), np.zeros(7))
    >>> tau.shape
    (7,)

``Controller(robot, law, q0=..., kp=..., kd=..., ...)`` is a projected
inverse-dynamics controller for any plant (``tau = ctrl(t, q, qd)`` each
step), ``simulate("scenario.yaml")`` runs a scenario file on projdyn's own
simulator; ``excite(robot)`` designs an excitation trajectory and
``identify(robot, t, q, tau)`` fits the robot's base parameters to
measured torques, ``identify_payload(robot, t, q, tau)`` a payload on its tool.

Units: rad and N m for revolute joints, m and N for prismatic ones; every
vector and matrix in the robot's base frame.
"""

from ._projdyn import (
    Controller,
    Robot,
    __version__,
    bundled_robots,
    excite,
    identify,
    identify_payload,
    simulate,
)

__all__ = [
    "Controller",
    "Robot",
    "bundled_robots",
    "excite",
    "identify",
    "identify_payload",
    "simulate",
    "__version__",
]
