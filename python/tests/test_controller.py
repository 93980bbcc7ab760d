"""projdyn.Controller driving a plant step by step: the scenario runner's
controller, closing the loop on the robot's own forward dynamics."""

import numpy as np
import pytest

import projdyn

from conftest import ROBOTS

SCENARIOS = ROBOTS.parent / "scenarios"
START = np.array([0, -0.3, 0, -2, 0, 1.8, 0.8])
POSE = dict(
    kp=49, kd=14, task=["x", "y", "z", "rx", "ry", "rz"], posture={"q": "start", "kp": 16, "kd": 8},
    reference={"task": [0.45, 0.15, 0.48], "orientation": {"rpy": ["pi", 0, 0]}},
)


def close_the_loop(robot, controller, q, seconds, dt=1e-3):
    """Semi-implicit Euler on the robot's forward dynamics, the torque held over each step."""
    qd = np.zeros_like(q)
    for k in range(round(seconds / dt)):
        tau = controller(k * dt, q, qd)
        qd = qd + dt * robot.forward_dynamics(q, qd, tau)
        q = q + dt * qd
    return q, qd


def test_keywords_build_the_scenario_files_controller(panda):
    from_file = projdyn.Controller.from_scenario(SCENARIOS / "arms" / "panda_free_pose.yaml")
    from_keywords = projdyn.Controller(panda, "task_motion", q0=START, **POSE)
    assert (from_file.dof, from_file.law) == (7, "task_motion")
    np.testing.assert_array_equal(from_file.q0, START)
    rng = np.random.default_rng(3)
    for t in (0.0, 0.4, 2.0):
        q, qd = START + rng.uniform(-0.1, 0.1, 7), rng.uniform(-0.5, 0.5, 7)
        np.testing.assert_array_equal(from_file(t, q, qd), from_keywords(t, q, qd))


def test_the_pose_task_converges_on_the_robots_own_dynamics(panda):
    controller = projdyn.Controller(panda, "task_motion", q0=START, **POSE)
    q, qd = close_the_loop(panda, controller, START, 5.0)
    pose = panda.forward_kinematics(q)
    # kp = 49 (time constant 2/7 s): after 5 s the error is e^-17 of 0.19 m, below 1e-8 m.
    np.testing.assert_allclose(pose[:3, 3], [0.45, 0.15, 0.48], atol=1e-7)
    np.testing.assert_allclose(pose[:3, :3], np.diag([1.0, -1.0, -1.0]), atol=1e-6)
    assert np.abs(qd).max() < 1e-6


def test_a_loaded_robot_is_a_model_too(panda, robots_dir):
    loaded = projdyn.Robot(robots_dir / "panda.urdf", tip="panda_link8")
    a = projdyn.Controller(loaded, "task_motion", q0=START, **POSE)
    b = projdyn.Controller(panda, "task_motion", q0=START, **POSE)
    q, qd = START + 0.05, np.full(7, 0.2)
    np.testing.assert_allclose(a(0.1, q, qd), b(0.1, q, qd), rtol=1e-9, atol=1e-9)


def test_a_passive_joint_gets_no_torque_and_the_task_still_converges(panda):
    # scenarios/arms/panda_flange_passive.yaml as keywords.
    controller = projdyn.Controller(
        panda, "task_motion", q0=START, kp=25, kd=10, task=["x", "y", "z"], passive=[7],
        posture={"q": "start", "kp": 16, "kd": 8}, reference={"task": [0.4, 0.1, 0.55]},
    )
    q, qd = START.copy(), np.zeros(7)
    for k in range(5000):
        tau = controller(k * 1e-3, q, qd)
        assert tau[6] == 0.0
        qd = qd + 1e-3 * panda.forward_dynamics(q, qd, tau)
        q = q + 1e-3 * qd
    np.testing.assert_allclose(panda.forward_kinematics(q)[:3, 3], [0.4, 0.1, 0.55], atol=1e-5)


def test_the_force_estimate_follows_the_torque_applied():
    controller = projdyn.Controller.from_scenario(SCENARIOS / "arms" / "panda_plane_force.yaml")
    q, qd = controller.q0, np.zeros(7)
    np.testing.assert_array_equal(controller.estimate, np.zeros(7))
    tau = controller(0.0, q, qd)
    commanded = controller.estimate.copy()
    assert np.abs(commanded).max() > 0.1  # the tool presses: the constraint bears it
    controller.applied(np.zeros(7))  # unpowered: the table bears the arm's weight instead
    assert np.abs(controller.estimate - commanded).max() > 1.0
    controller.applied(tau)
    np.testing.assert_allclose(controller.estimate, commanded, rtol=1e-12, atol=1e-12)


def test_bad_fields_and_states_raise(panda):
    with pytest.raises(ValueError, match=r"^projdyn.Controller: controller.kp: must be >= 0"):
        projdyn.Controller(panda, "task_motion", q0=START, kp=-1, kd=2, task=["x"])
    with pytest.raises(ValueError, match="unknown law `task_motio`; laws: joint_motion"):
        projdyn.Controller(panda, "task_motio", q0=START, kp=1, kd=1)
    with pytest.raises(ValueError, match="constraint.plane.normal: must not be zero"):
        projdyn.Controller(panda, "joint_motion", q0=START, kp=1, kd=1,
                           constraint={"plane": {"normal": [0, 0, 0], "offset": 0}})
    with pytest.raises(ValueError, match="initial.q"):
        projdyn.Controller(panda, "joint_motion", q0=[0, 1], kp=1, kd=1)
    with pytest.raises(FileNotFoundError):
        projdyn.Controller.from_scenario(SCENARIOS / "absent.yaml")
    controller = projdyn.Controller(panda, "task_motion", q0=START, **POSE)
    with pytest.raises(ValueError, match=r"q has shape \(6,\); expected \(7,\)"):
        controller(0.0, np.zeros(6), np.zeros(7))
    with pytest.raises(ValueError, match="one state"):
        controller(0.0, np.zeros((2, 7)), np.zeros((2, 7)))
    with pytest.raises(ValueError, match=r"qd\[2\] is NaN"):
        controller(0.0, START, np.array([0, 0, np.nan, 0, 0, 0, 0]))
    with pytest.raises(ValueError, match="t is inf"):
        controller(np.inf, START, np.zeros(7))


def test_friction_compensation_acts_at_rest_only(robots_dir):
    # The UR5 with joint friction: a joint the measurement shows at rest gets
    # its Coulomb torque, through the law (docs/control.md 5.6); a moving
    # one has it from the model already, so moving, nothing changes.
    ur5 = projdyn.Robot(robots_dir.parent / "examples" / "user-crate" / "robots" / "ur5.yaml")
    q0 = np.array([0, -1.2, 1.5, -1.9, -1.57, 0])
    fields = dict(q0=q0, kp=25, kd=10, task=["x", "y", "z"], reference={"task": [-0.6, -0.2, 0.33]})
    plain = projdyn.Controller(ur5, "task_motion", **fields)
    compensated = projdyn.Controller(ur5, "task_motion", friction_compensation=True,
                                     integral={"ki": 25, "limit": 20}, **fields)
    at_rest = compensated(0.0, q0, np.zeros(6)) - plain(0.0, q0, np.zeros(6))
    assert np.abs(at_rest).max() > 0.1
    moving = np.full(6, 0.01)
    np.testing.assert_allclose(compensated(0.0, q0, moving), plain(0.0, q0, moving), rtol=1e-12, atol=1e-12)
    # Noise keeps a measured speed off zero: within a rest band a slow joint
    # counts as at rest, its Coulomb sign the drive's, not its speed's.
    banded = projdyn.Controller(ur5, "task_motion", friction_compensation={"rest_band": 0.02},
                                **fields)
    slow = np.full(6, -0.01)
    assert np.abs(banded(0.0, q0, slow) - plain(0.0, q0, slow)).max() > 0.1
    np.testing.assert_allclose(banded(0.0, q0, moving * 3), plain(0.0, q0, moving * 3),
                               rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="rest_band: must be >= 0"):
        projdyn.Controller(ur5, "task_motion", friction_compensation={"rest_band": -1}, **fields)
    with pytest.raises(ValueError, match="friction_compensation: is for task laws"):
        projdyn.Controller(ur5, "joint_motion", q0=q0, kp=1, kd=1, friction_compensation=True,
                           reference={"joints": list(q0)})
