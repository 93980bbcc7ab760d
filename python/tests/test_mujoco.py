"""MuJoCo as an independent plant (examples/python/mujoco_plant.py): the
Panda's URDF in MuJoCo, driven at 1 kHz by projdyn's controller, against
projdyn's own simulator on the same scenarios."""

import importlib.util
import sys

import numpy as np
import pytest

from conftest import ROBOTS

mujoco = pytest.importorskip("mujoco")

EXAMPLE = ROBOTS.parent / "examples" / "python" / "mujoco_plant.py"
spec = importlib.util.spec_from_file_location("mujoco_plant", EXAMPLE)
example = importlib.util.module_from_spec(spec)
sys.modules["mujoco_plant"] = example  # its dataclasses look their module up
spec.loader.exec_module(example)


def test_mujoco_loads_the_same_dynamics(panda):
    # Constraints off: mj_inverse would add the joint limits' soft forces.
    model = example.panda_spec().compile()
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    data = mujoco.MjData(model)
    rng = np.random.default_rng(5)
    for _ in range(200):
        q, qd, qdd = (rng.uniform(-1, 1, 7) for _ in range(3))
        data.qpos[:], data.qvel[:], data.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(model, data)
        # Two rigid-body engines in float64 on the same parameters: rounding only.
        np.testing.assert_allclose(data.qfrc_inverse, panda.inverse_dynamics(q, qd, qdd), atol=1e-10)
        np.testing.assert_allclose(data.site_xpos[0], panda.forward_kinematics(q)[:3, 3], atol=1e-12)


@pytest.fixture(scope="module")
def rows():
    return {(scenario, plant.split(" (")[0] + (" friction" if "friction 0" in plant else "")): e
            for scenario, plant, e in example.compare()}


def test_the_free_pose_is_the_same_run_in_both_plants(rows):
    ours, theirs = rows[("free 6-D pose", "projdyn")], rows[("free 6-D pose", "MuJoCo")]
    # Same model, same torque held over 1 ms, both RK4: the plants differ in rounding, and
    # both come within the scenario's bounds (1e-6 m and rad).
    for e in (ours, theirs):
        assert e.position < 1e-6 and e.orientation < 1e-6
    assert abs(ours.position - theirs.position) < 1e-9


def test_a_real_contact_holds_the_force_and_the_circle(rows):
    ideal, soft = rows[("table, 5 N", "projdyn")], rows[("table, 5 N", "MuJoCo")]
    assert ideal.position < 1e-4 and ideal.force < 1e-3  # the scenario file's bounds
    # The soft contact lets the sphere sink (about 1 mm under 5 N with the default solref,
    # solimp) and move with the table's compliance: the tracking error grows tenfold but
    # stays under 1 mm; the normal force, which the force law regulates, keeps within 1e-3 N.
    assert soft.position < 1e-3 and soft.orientation < 1e-3
    assert soft.force < 1e-3


def test_friction_at_the_tool_is_what_the_controller_does_not_model(rows):
    frictionless, rubbing = rows[("table, 5 N", "MuJoCo")], rows[("table, 5 N", "MuJoCo friction")]
    # Coulomb friction (mu 0.2, about 1 N against a 5 cm/s slide) is a disturbance the
    # projected law has no term for: the circle lags by centimetres, far beyond the
    # frictionless run, as the thesis's hardware showed at its stylus.
    assert rubbing.position > 10 * frictionless.position
    assert rubbing.position > 1e-3
