"""MuJoCo as the plant, a projdyn controller driving it at 1 kHz.

The role V-REP had in the thesis: an independent physics engine, so that
the controller meets dynamics it did not write. The Panda's URDF
(robots/panda.urdf, the same table and inertias as the bundled `panda`) is
loaded into MuJoCo; the controller of a scenario file computes the torque
from MuJoCo's measured state each millisecond; projdyn's own simulator
runs the same scenario, and both runs are measured the same way:

    python examples/python/mujoco_plant.py          # the table of README.md

Two scenarios of scenarios/arms:

* panda_free_pose.yaml: the whole 6-D pose to a target, a posture in the
  null space. No contact: the plants differ only in their integrators
  (both RK4 at 1 ms here, the torque held over the step).
* panda_plane_force.yaml: the tool slides a 5 cm circle on a table pressing
  with 5 N. projdyn's simulator holds the tool on the plane exactly (an
  ideal constraint, its force the Lagrange multiplier); in MuJoCo a 1 cm
  sphere at the flange touches a real table geom: a soft contact (solref
  0.02 s, solimp 0.9-0.95) that the tool sinks into until it bears the
  force, frictionless here (condim 1) like the ideal constraint, or with
  Coulomb friction (`friction=0.2`) that the controller does not model.

Needs `pip install mujoco numpy` and the projdyn package.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

import projdyn

ROOT = Path(__file__).resolve().parents[2]
URDF = ROOT / "robots" / "panda.urdf"
FREE_POSE = ROOT / "scenarios" / "arms" / "panda_free_pose.yaml"
PLANE_FORCE = ROOT / "scenarios" / "arms" / "panda_plane_force.yaml"

#: The scenarios' figures: the control period, run length, settle time (s),
#: the desired orientation (the tool's axis straight down) and, on the
#: table, the normal force (N) and the sphere's radius (m).
DT = 1e-3
FREE_POSE_RUN = (5.0, 4.0)
PLANE_FORCE_RUN = (8.0, 6.0)
R_DOWN = np.diag([1.0, -1.0, -1.0])
NORMAL_FORCE = 5.0
TIP_RADIUS = 0.01


def panda_spec() -> mujoco.MjSpec:
    """The Panda's URDF as a MuJoCo spec, without the meshes it names
    (not shipped; they are visual and collision shapes, not dynamics) and
    a `tool` site at the flange (panda_link8)."""
    root = ET.parse(URDF).getroot()
    for link in root.findall("link"):
        for tag in ("visual", "collision"):
            for element in link.findall(tag):
                link.remove(element)
    for tag in ("transmission", "gazebo"):
        for element in root.findall(tag):
            root.remove(element)
    spec = mujoco.MjSpec.from_string(ET.tostring(root, encoding="unicode"))
    spec.body("panda_link8").add_site(name="tool")
    spec.option.timestep = DT
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_RK4
    return spec


def with_table(spec: mujoco.MjSpec, height: float, friction: float) -> None:
    """A table whose top is `TIP_RADIUS` below `height` (the tool's start
    height) and a massless sphere at the flange: their contact is the only
    one in the model. `friction` 0 gives a frictionless contact (condim 1)."""
    condim = 1 if friction == 0 else 3
    spec.worldbody.add_geom(
        name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.01],
        pos=[0.4, 0.0, height - TIP_RADIUS - 0.01], condim=condim, friction=[friction, 0.005, 0.0001],
    )
    spec.body("panda_link8").add_geom(
        name="tip", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[TIP_RADIUS, 0, 0],
        density=0.0, condim=condim, friction=[friction, 0.005, 0.0001],
    )


@dataclass
class Run:
    """One run's samples: time (k,), q (k, 7), the table's normal force
    (k,) (N, pushing; zeros without a table) and, for projdyn's run, the
    desired coordinates of the linear task axes (k, axes)."""

    t: np.ndarray
    q: np.ndarray
    normal_force: np.ndarray
    x_d: np.ndarray | None = None


def run_mujoco(scenario: Path, duration: float, table: bool, friction: float = 0.0) -> Run:
    """The scenario's controller driving MuJoCo for `duration` s: each
    millisecond the torque for MuJoCo's state goes in as a generalized
    force, held over one step, as projdyn's simulator holds it."""
    controller = projdyn.Controller.from_scenario(scenario)
    q0 = controller.q0
    spec = panda_spec()
    if table:
        robot = projdyn.Robot.bundled("panda")
        with_table(spec, robot.forward_kinematics(q0)[2, 3], friction)
    model = spec.compile()
    data = mujoco.MjData(model)
    data.qpos[:] = q0
    mujoco.mj_forward(model, data)
    steps = round(duration / DT)
    t, q, force = np.arange(steps) * DT, np.empty((steps, 7)), np.zeros(steps)
    wrench = np.zeros(6)
    for k in range(steps):
        q[k] = data.qpos
        data.qfrc_applied[:] = controller(t[k], data.qpos, data.qvel)
        for i in range(data.ncon):
            mujoco.mj_contactForce(model, data, i, wrench)
            force[k] += wrench[0]
        mujoco.mj_step(model, data)
    return Run(t, q, force)


def run_projdyn(scenario: Path) -> Run:
    """The scenario on projdyn's own simulator (its samples every 1 ms)."""
    result = projdyn.simulate(scenario)
    lam = result["lambda"]
    force = -lam[:, 0] if lam.shape[1] else np.zeros(len(result["t"]))
    return Run(result["t"], result["q"], force, result["x_d"])


@dataclass
class Errors:
    """Over the settle window: the largest position error on the task's
    linear axes (m), the tool axis's tilt or the whole orientation error
    (rad), and the largest and mean normal force error (N)."""

    position: float
    orientation: float
    force: float
    mean_force: float


def errors(run: Run, reference: Run, axes: slice, settle: float, whole_orientation: bool,
           force: float = 0.0) -> Errors:
    """`run` measured against the desired values of projdyn's run of the
    same scenario (`reference`), on its own time grid."""
    robot = projdyn.Robot.bundled("panda")
    keep = run.t >= settle
    poses = robot.forward_kinematics(run.q[keep])
    desired = reference.x_d
    x_d = np.stack([np.interp(run.t[keep], reference.t, desired[:, i]) for i in range(desired.shape[1])], 1)
    position = np.abs(poses[:, axes, 3] - x_d).max()
    if whole_orientation:
        relative = np.einsum("ji,kjl->kil", R_DOWN, poses[:, :3, :3])
        angle = np.arccos(np.clip((np.trace(relative, axis1=1, axis2=2) - 1) / 2, -1, 1))
    else:
        angle = np.arccos(np.clip(-poses[:, 2, 2], -1, 1))
    force_error = np.abs(run.normal_force[keep] - force) if force else np.zeros(1)
    return Errors(position, angle.max(), force_error.max(), force_error.mean())


def compare(friction: float = 0.2) -> list:
    """The rows of README.md's table: (scenario, plant, Errors)."""
    rows = []
    free = run_projdyn(FREE_POSE)
    duration, settle = FREE_POSE_RUN
    for name, run in (("projdyn (RK4)", free), ("MuJoCo (RK4)", run_mujoco(FREE_POSE, duration, False))):
        rows.append(("free 6-D pose", name, errors(run, free, slice(0, 3), settle, True)))
    plane = run_projdyn(PLANE_FORCE)
    duration, settle = PLANE_FORCE_RUN
    plants = (
        ("projdyn (ideal plane)", plane),
        ("MuJoCo (soft contact, frictionless)", run_mujoco(PLANE_FORCE, duration, True)),
        (f"MuJoCo (soft contact, friction {friction})", run_mujoco(PLANE_FORCE, duration, True, friction)),
    )
    for name, run in plants:
        rows.append(("table, 5 N", name, errors(run, plane, slice(0, 2), settle, False, NORMAL_FORCE)))
    return rows


def main() -> None:
    print("| scenario | plant | steady position error (m) | orientation (rad) | force error max / mean (N) |")
    print("|---|---|---|---|---|")
    for scenario, plant, e in compare():
        force = f"{e.force:.2e} / {e.mean_force:.2e}" if scenario.startswith("table") else "-"
        print(f"| {scenario} | {plant} | {e.position:.2e} | {e.orientation:.2e} | {force} |")


if __name__ == "__main__":
    main()
