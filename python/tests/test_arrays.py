"""Batches, layouts and shapes: a batch is the stack of its single states,
whatever the array's layout, through the GIL-released and threaded paths."""

import numpy as np
import pytest

import projdyn
from conftest import random_states
from test_functions import arguments, as_tuple


# 5 states run with the GIL held; 40 in one thread without it; 3,000 split
# across threads (python/src/robot.rs: DETACH_FROM, MIN_PER_THREAD). The
# loaded robot's batches of inverse and forward dynamics and of `dynamics`
# go through its compiled batch forms, the bundled robot's through the
# generated ones.
@pytest.mark.parametrize("k", [5, 40, 3000])
@pytest.mark.parametrize("which", ["bundled", "loaded"])
def test_a_batch_is_the_stack_of_its_states(panda, panda_loaded, which, k):
    robot = panda if which == "bundled" else panda_loaded
    q, qd, qdd = random_states(robot, k, seed=10)
    picks = sorted({0, k // 2, k - 1})
    for function in robot.functions:
        batch = as_tuple(getattr(robot, function)(*arguments(robot, function, q, qd, qdd)))
        for s in picks:
            single = as_tuple(getattr(robot, function)(*arguments(robot, function, q[s], qd[s], qdd[s])))
            for b, one in zip(batch, single):
                assert b.shape == (k,) + one.shape
                np.testing.assert_array_equal(b[s], one, err_msg=function)


def test_result_shapes(panda):
    n = panda.dof
    q = np.zeros(n)
    assert panda.forward_kinematics(q).shape == (4, 4)
    assert panda.jacobian(q).shape == (6, n)
    assert panda.jacobian_dot_qd(q, q).shape == (6,)
    assert panda.mass_matrix(q).shape == (n, n)
    assert panda.inverse_dynamics(q, q, q).shape == (n,)
    assert [a.shape for a in panda.dynamics(q, q)] == [(n, n), (n,), (n,), (n,)]
    assert [a.shape for a in panda.kinematics(q, q)] == [(4, 4), (6, n), (6,)]
    assert panda.regressor(q, q, q).shape == (n, len(panda.standard_parameters))
    assert panda.base_regressor(q, q, q).shape == (n, len(panda.base_parameters))
    assert panda.payload_regressor(q, q, q).shape == (n, 10)
    assert [a.shape for a in panda.forward_dynamics_derivatives(q, q, q)] == [(n, n)] * 3
    assert panda.position_limits.shape == (n, 2)
    assert panda.friction_parameters.shape == (n, 3)
    assert len(panda.standard_parameter_names) == 14 * n


def test_an_empty_batch_gives_empty_results(panda):
    empty = np.zeros((0, panda.dof))
    assert panda.mass_matrix(empty).shape == (0, panda.dof, panda.dof)
    assert panda.inverse_dynamics(empty, empty, empty).shape == (0, panda.dof)


def test_any_layout_and_element_type(panda):
    q, qd, qdd = random_states(panda, 64, seed=11)
    expected = panda.inverse_dynamics(q, qd, qdd)
    fortran = np.asfortranarray(q)
    strided = np.repeat(q, 2, axis=0)[::2]
    assert not fortran.flags.c_contiguous and not strided.flags.c_contiguous
    np.testing.assert_array_equal(panda.inverse_dynamics(fortran, qd, qdd), expected)
    np.testing.assert_array_equal(panda.inverse_dynamics(strided, qd, qdd), expected)
    np.testing.assert_array_equal(panda.inverse_dynamics(q.tolist(), qd, qdd), expected)
    zero = [0] * panda.dof
    np.testing.assert_array_equal(panda.gravity(zero), panda.gravity(np.zeros(panda.dof)))
    np.testing.assert_array_equal(panda.gravity(np.zeros(panda.dof, dtype=np.float32)), panda.gravity(np.zeros(panda.dof)))


def test_results_are_fresh_arrays(panda):
    q = np.zeros(panda.dof)
    a, b = panda.mass_matrix(q), panda.mass_matrix(q)
    a[0, 0] = 99.0
    assert b[0, 0] != 99.0 and a.dtype == np.float64 and a.flags.c_contiguous


def test_one_state_is_the_same_on_both_reading_paths(panda, panda_loaded):
    # A float64 vector in one block, read-only or not, is read directly
    # (python/src/arrays.rs: one_state); a list or a strided view goes
    # through numpy. Both must give the same arrays, C-ordered and owned.
    for robot in (panda, panda_loaded):
        q, qd, qdd = (a[0] for a in random_states(robot, 1, seed=12))
        for function in robot.functions:
            direct = as_tuple(getattr(robot, function)(*arguments(robot, function, q, qd, qdd)))
            strided = np.repeat(q, 2)[::2]
            frozen = q.copy()
            frozen.flags.writeable = False
            for other in (q.tolist(), strided, frozen):
                read = as_tuple(getattr(robot, function)(*arguments(robot, function, other, qd, qdd)))
                for a, b in zip(direct, read):
                    np.testing.assert_array_equal(a, b, err_msg=function)
            for a in direct:
                assert a.dtype == np.float64 and a.flags.c_contiguous and a.flags.owndata, function


def test_a_non_finite_float64_vector_is_refused_like_any_other(panda):
    q = np.zeros(panda.dof)
    q[3] = np.inf
    with pytest.raises(ValueError, match=r"q\[3\] is inf; every entry must be finite"):
        panda.mass_matrix(q)
    with pytest.raises(ValueError, match=r"qd has shape \(6,\); expected \(7,\)"):
        panda.inverse_dynamics(np.zeros(7), np.zeros(6), np.zeros(7))
