"""Every function of a bundled and a loaded robot: the two ways in agree,
and the values satisfy the identities of the dynamics."""

import numpy as np
import pytest

import projdyn
from conftest import ROBOTS, random_states

#: Each function's arguments, as the methods take them.
THIRD = {"forward_dynamics": "tau", "forward_dynamics_derivatives": "tau"}


def arguments(robot, name, q, qd, qdd):
    """The arguments of function `name` from a state."""
    count = {"forward_kinematics": 1, "jacobian": 1, "mass_matrix": 1,
             "mass_matrix_inverse": 1, "gravity": 1, "friction": 1}.get(name)
    if name == "friction":
        return (qd,)
    if count == 1:
        return (q,)
    if name in ("jacobian_dot_qd", "jacobian_derivative", "coriolis", "dynamics", "kinematics"):
        return (q, qd)
    if name in THIRD:
        tau = robot.inverse_dynamics(q, qd, qdd)
        return (q, qd, tau)
    return (q, qd, qdd)


def as_tuple(value):
    return value if isinstance(value, tuple) else (value,)


@pytest.mark.parametrize("name", projdyn.bundled_robots())
def test_bundled_and_loaded_agree_on_every_function(name):
    # The generated code and the code compiled in memory come from the same
    # expression graph: they differ by rounding only (fused multiply-adds
    # placed differently), far below 1e-9 of the values' scale.
    bundled = projdyn.Robot.bundled(name)
    loaded = projdyn.Robot(ROBOTS / f"{name}.yaml")
    assert loaded.dof == bundled.dof and loaded.joint_names == bundled.joint_names
    for constant in ("position_limits", "velocity_limits", "effort_limits",
                     "friction_parameters", "gravity_acceleration",
                     "standard_parameters", "base_parameters"):
        np.testing.assert_array_equal(getattr(loaded, constant), getattr(bundled, constant))
    assert loaded.base_parameter_names == bundled.base_parameter_names
    q, qd, qdd = random_states(bundled, 200, seed=1)
    for function in bundled.functions:
        expected = as_tuple(getattr(bundled, function)(*arguments(bundled, function, q, qd, qdd)))
        got = as_tuple(getattr(loaded, function)(*arguments(loaded, function, q, qd, qdd)))
        assert len(got) == len(expected)
        for g, e in zip(got, expected):
            assert g.shape == e.shape, function
            scale = max(1.0, float(np.abs(e).max()))
            np.testing.assert_allclose(g, e, rtol=0, atol=1e-9 * scale, err_msg=function)


@pytest.fixture(params=["bundled", "loaded"])
def robot(request, panda, panda_loaded):
    return panda if request.param == "bundled" else panda_loaded


def test_inverse_dynamics_is_the_sum_of_the_dynamics_terms(robot):
    q, qd, qdd = random_states(robot, 300, seed=2)
    M, b, g, f = robot.dynamics(q, qd)
    tau = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(tau, np.einsum("kij,kj->ki", M, qdd) + b + g + f, atol=1e-9)
    np.testing.assert_allclose(M, robot.mass_matrix(q), atol=1e-12)
    np.testing.assert_allclose(b, robot.coriolis(q, qd), atol=1e-12)
    np.testing.assert_allclose(g, robot.gravity(q), atol=1e-12)
    np.testing.assert_allclose(f, robot.friction(qd), atol=1e-12)
    np.testing.assert_allclose(M, np.swapaxes(M, 1, 2), atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_forward_dynamics_inverts_inverse_dynamics(robot):
    q, qd, qdd = random_states(robot, 300, seed=3)
    tau = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(robot.forward_dynamics(q, qd, tau), qdd, atol=1e-8)
    Minv = robot.mass_matrix_inverse(q)
    eye = np.broadcast_to(np.eye(robot.dof), Minv.shape)
    np.testing.assert_allclose(Minv @ robot.mass_matrix(q), eye, atol=1e-9)


def test_regressors_times_parameters_are_inverse_dynamics(robot):
    q, qd, qdd = random_states(robot, 300, seed=4)
    tau = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(robot.regressor(q, qd, qdd) @ robot.standard_parameters, tau, atol=1e-9)
    np.testing.assert_allclose(robot.base_regressor(q, qd, qdd) @ robot.base_parameters, tau, atol=1e-9)
    # Base parameters are the stated combinations of the standard ones.
    standard = robot.standard_parameters
    for value, terms in zip(robot.base_parameters, robot.base_parameter_combinations):
        assert value == pytest.approx(sum(c * standard[i] for i, c in terms), abs=1e-12)


def test_payload_regressor_of_a_point_mass_at_rest_is_its_weight(robot):
    # A point mass m at the tool origin, at rest: tau = -J_v^T m g.
    q, _, _ = random_states(robot, 50, seed=5)
    zero = np.zeros_like(q)
    Yp = robot.payload_regressor(q, zero, zero)
    Jv = robot.jacobian(q)[:, :3, :]
    weight = -np.swapaxes(Jv, 1, 2) @ robot.gravity_acceleration
    np.testing.assert_allclose(Yp[:, :, 9], weight, atol=1e-10)


def rotation_rate(R_plus, R_minus, R, h):
    """The angular velocity (base frame) from two poses h either side."""
    W = (R_plus - R_minus) / (2 * h) @ R.T
    return np.array([W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1]]) / 2


def test_jacobian_is_the_derivative_of_the_pose(robot):
    q, qd, _ = random_states(robot, 20, seed=6)
    h = 1e-6
    for k in range(len(q)):
        J = robot.jacobian(q[k])
        T = robot.forward_kinematics(q[k])
        for j in range(robot.dof):
            e = np.zeros(robot.dof)
            e[j] = h
            Tp, Tm = robot.forward_kinematics(q[k] + e), robot.forward_kinematics(q[k] - e)
            np.testing.assert_allclose(J[:3, j], (Tp[:3, 3] - Tm[:3, 3]) / (2 * h), atol=1e-7)
            np.testing.assert_allclose(J[3:, j], rotation_rate(Tp[:3, :3], Tm[:3, :3], T[:3, :3], h), atol=1e-7)
        # J-dot along qd, and J-dot qd.
        Jd = robot.jacobian_derivative(q[k], qd[k])
        numeric = (robot.jacobian(q[k] + h * qd[k]) - robot.jacobian(q[k] - h * qd[k])) / (2 * h)
        np.testing.assert_allclose(Jd, numeric, atol=1e-7)
        np.testing.assert_allclose(robot.jacobian_dot_qd(q[k], qd[k]), Jd @ qd[k], atol=1e-10)
        pose, Jk, Jdqd = robot.kinematics(q[k], qd[k])
        np.testing.assert_allclose(pose, T, atol=1e-14)
        np.testing.assert_allclose(Jk, J, atol=1e-14)
        np.testing.assert_allclose(Jdqd, Jd @ qd[k], atol=1e-10)


def test_derivatives_match_central_differences(robot):
    q, qd, qdd = random_states(robot, 10, seed=7)
    # Speeds away from zero, where Coulomb friction's sgn does not jump.
    qd = np.sign(qd) * (0.2 + np.abs(qd))
    h = 1e-6
    for k in range(len(q)):
        dq, dqd = robot.inverse_dynamics_derivatives(q[k], qd[k], qdd[k])
        tau = robot.inverse_dynamics(q[k], qd[k], qdd[k])
        fq, fqd, ftau = robot.forward_dynamics_derivatives(q[k], qd[k], tau)
        np.testing.assert_allclose(ftau, robot.mass_matrix_inverse(q[k]), atol=1e-10)
        for j in range(robot.dof):
            e = np.zeros(robot.dof)
            e[j] = h
            ID = robot.inverse_dynamics
            FD = robot.forward_dynamics
            np.testing.assert_allclose(dq[:, j], (ID(q[k] + e, qd[k], qdd[k]) - ID(q[k] - e, qd[k], qdd[k])) / (2 * h), atol=1e-5)
            np.testing.assert_allclose(dqd[:, j], (ID(q[k], qd[k] + e, qdd[k]) - ID(q[k], qd[k] - e, qdd[k])) / (2 * h), atol=1e-5)
            np.testing.assert_allclose(fq[:, j], (FD(q[k] + e, qd[k], tau) - FD(q[k] - e, qd[k], tau)) / (2 * h), atol=1e-4)
            np.testing.assert_allclose(fqd[:, j], (FD(q[k], qd[k] + e, tau) - FD(q[k], qd[k] - e, tau)) / (2 * h), atol=1e-4)
