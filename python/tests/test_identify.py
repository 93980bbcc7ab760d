"""projdyn.excite and projdyn.identify: the identification round trip on
exact, noisy and differentiated data, for bundled and loaded robots."""

import numpy as np
import pytest

import projdyn


@pytest.fixture(scope="module")
def excitation(panda):
    # 200 steps of the search (of the CLI's 1,500): enough for a condition number under 1e3.
    return projdyn.excite(panda, iterations=200, dt=0.02)


def test_the_excitation_is_the_fourier_series_it_reports(panda, excitation):
    e = excitation
    assert e["q"].shape == e["qd"].shape == e["qdd"].shape == (len(e["t"]), 7)
    assert e["a"].shape == e["b"].shape == (7, 5) and e["period"] == pytest.approx(10.0)
    assert e["condition"] < 1e3
    # q, qd and qdd are the series of the coefficients reported (ident/src/excite.rs):
    # q = q0 + sum_k a_k / (w k) sin(w k t) - b_k / (w k) cos(w k t), qd its derivative.
    w = 2 * np.pi * e["frequency"] * np.arange(1, 6)
    s, c = np.sin(np.outer(e["t"], w)), np.cos(np.outer(e["t"], w))
    np.testing.assert_allclose(e["offset"] + s @ (e["a"] / w).T - c @ (e["b"] / w).T, e["q"], atol=1e-12)
    np.testing.assert_allclose(c @ e["a"].T + s @ e["b"].T, e["qd"], atol=1e-12)
    np.testing.assert_allclose(c @ (e["b"] * w).T - s @ (e["a"] * w).T, e["qdd"], atol=1e-12)
    # Within 95 % of the position limits, as the search promises.
    low, high = panda.position_limits.T
    middle, half = (low + high) / 2, (high - low) / 2
    assert (np.abs(e["q"] - middle) <= 0.95 * half + 1e-9).all()


def test_exact_torques_give_the_robots_base_parameters(panda, excitation):
    e = excitation
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    fit = projdyn.identify(panda, e["t"], e["q"], tau, qd=e["qd"], qdd=e["qdd"])
    assert fit["names"] == panda.base_parameter_names
    np.testing.assert_allclose(fit["values"], panda.base_parameters, atol=1e-10)
    assert fit["residual_rms"].max() < 1e-10


def test_a_loaded_robot_fits_as_its_bundled_twin(panda, panda_loaded, excitation):
    e = excitation
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    a = projdyn.identify(panda, e["t"], e["q"], tau, qd=e["qd"], qdd=e["qdd"])
    b = projdyn.identify(panda_loaded, e["t"], e["q"], tau, qd=e["qd"], qdd=e["qdd"])
    np.testing.assert_allclose(a["values"], b["values"], atol=1e-9)
    np.testing.assert_allclose(b["values"], panda_loaded.base_parameters, atol=1e-9)


def test_the_deviations_cover_the_noise(panda, excitation):
    e = excitation
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    misses = []
    for seed in range(5):
        noisy = tau + np.random.default_rng(seed).normal(0, 0.05, tau.shape)
        fit = projdyn.identify(panda, e["t"], e["q"], noisy, qd=e["qd"], qdd=e["qdd"])
        # Each joint's sigma from 500 residuals: a few % of sampling error, and above 0.05
        # by the share of the 69 parameters in the 3,500 equations the fit absorbs.
        np.testing.assert_allclose(fit["joint_sigma"], 0.05, rtol=0.25)
        misses.append(np.abs(fit["values"] - panda.base_parameters) / fit["std_dev"])
    # Gaussian errors over their standard deviations: 5 runs x 69 parameters, none past 5.
    assert np.max(misses) < 5.0
    assert 0.3 < np.sqrt(np.mean(np.square(misses))) < 3.0


def test_velocities_and_accelerations_estimated_from_q(panda):
    # Sampled at 1 kHz, q alone: the zero-phase low-pass at 10 Hz estimates qd and qdd.
    e = projdyn.excite(panda, iterations=200, dt=0.001)
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    fit = projdyn.identify(panda, e["t"], e["q"], tau)
    assert fit["decimate"] == 40 and len(fit["t"]) < len(e["t"]) // 40
    rms = np.sqrt(np.mean(tau**2, axis=0))
    assert (fit["residual_rms"] < 1e-3 * rms + 1e-6).all()
    # Exact torques: no residual worth a warning.
    assert fit["explained_by_noise"].shape == (7,) and not fit["well_above_noise"].any()


def test_a_residual_past_the_noise_is_flagged_on_its_joint(panda):
    e = projdyn.excite(panda, iterations=200, dt=0.001)
    rng = np.random.default_rng(3)
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"]) + 0.02 * rng.standard_normal(e["q"].shape)
    tau[:, 3] += 0.2 * np.sin(8.0 * e["q"][:, 3])   # a cogging torque no rigid body has
    fit = projdyn.identify(panda, e["t"], e["q"], tau)
    # Joint 4 is flagged, and it is the worst; a fit of one period (250 samples
    # for 69 parameters) spreads some of it to the joints before it.
    ratio = fit["residual_rms"] / fit["explained_by_noise"]
    assert fit["well_above_noise"][3] and np.argmax(ratio) == 3, ratio
    assert not fit["well_above_noise"][4:].any(), ratio
    # The noise read from above the cutoff: 0.02 N m through the 10 Hz low-pass at 1 kHz.
    assert np.all(np.abs(fit["explained_by_noise"][:3] / (0.02 * 0.135) - 1) < 0.3), fit["explained_by_noise"]


def test_rows_near_reversals_are_left_out_where_asked(panda):
    e = projdyn.excite(panda, iterations=200, dt=0.001)
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    # No Coulomb friction in the torques: by default no joint loses a row.
    fit = projdyn.identify(panda, e["t"], e["q"], tau)
    assert (fit["left_out"] == 0).all()
    # Asked for: every joint reverses in one period, so each loses rows
    # within 0.1 s of its reversals, and the exact torques still fit.
    windowed = projdyn.identify(panda, e["t"], e["q"], tau, reversal_window=0.1)
    assert (windowed["left_out"] > 0).all() and (windowed["left_out"] < len(windowed["t"])).all()
    rms = np.sqrt(np.mean(tau**2, axis=0))
    assert (windowed["residual_rms"] < 1e-3 * rms + 1e-6).all()
    with pytest.raises(ValueError, match="reversal_window"):
        projdyn.identify(panda, e["t"], e["q"], tau, reversal_window=-1.0)
    with pytest.raises(ValueError, match="reversal_window"):
        projdyn.identify_payload(panda, e["t"], e["q"], tau, reversal_window=float("nan"))


def test_a_payload_on_the_tool_comes_back_from_the_arms_torques(panda):
    # 1.2 kg, its centre 5 cm out along the flange's z and 2 cm aside; the
    # torques those of the arm carrying it (its base parameters plus the
    # payload regressor's share), exact rates given.
    e = projdyn.excite(panda, iterations=100)
    com = np.array([0.02, 0.0, 0.05])
    inertia_o = np.diag([3e-3, 3e-3, 1e-3]) + 1.2 * (com @ com * np.eye(3) - np.outer(com, com))
    pi = np.array([inertia_o[0, 0], inertia_o[0, 1], inertia_o[0, 2], inertia_o[1, 1], inertia_o[1, 2],
                   inertia_o[2, 2], *(1.2 * com), 1.2])
    y_p = panda.payload_regressor(e["q"], e["qd"], e["qdd"])
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"]) + y_p @ pi
    fit = projdyn.identify_payload(panda, e["t"], e["q"], tau, qd=e["qd"], qdd=e["qdd"])
    assert fit["names"][-1] == "Mp"
    np.testing.assert_allclose(fit["values"], pi, rtol=1e-6, atol=1e-9)
    assert abs(fit["mass"] - 1.2) < 1e-9
    np.testing.assert_allclose(fit["com"], com, atol=1e-9)
    np.testing.assert_allclose(fit["inertia_about_com"], np.diag([3e-3, 3e-3, 1e-3]), atol=1e-8)


def test_an_excitation_keeps_the_tool_above_a_table(panda):
    e = projdyn.excite(panda, iterations=100, above=0.3)
    z = panda.forward_kinematics(e["q"])[:, 2, 3]
    assert z.min() > 0.299
    with pytest.raises(ValueError, match="workspace"):
        projdyn.excite(panda, workspace=((0, 0, 0), (-1, 1, 1)))
    with pytest.raises(ValueError, match="outside the box"):
        projdyn.excite(panda, workspace=((2, 2, 2), (3, 3, 3)))


def _panda_link_origins(q):
    # Frames 3 and 4 of the Panda's modified DH table (robots/panda.yaml):
    # T_i = Rx(alpha) Tx(a) Rz(q_i) Tz(d), rows (a, alpha, d) of joints 1-4.
    rows = [(0, 0, 0.333), (0, -np.pi / 2, 0), (0, np.pi / 2, 0.316), (0.0825, np.pi / 2, 0)]
    t, out = np.eye(4), []
    for (a, alpha, d), angle in zip(rows, q):
        ca, sa, c, s = np.cos(alpha), np.sin(alpha), np.cos(angle), np.sin(angle)
        step = np.array([[c, -s, 0, a], [s * ca, c * ca, -sa, -sa * d], [s * sa, c * sa, ca, ca * d], [0, 0, 0, 1]])
        t = t @ step
        out.append(t[:3, 3].copy())
    return out[2], out[3]


def test_an_excitation_keeps_the_links_asked_for_inside_the_box(panda):
    box = ((-0.01, -1, 0.2), (1, 1, 1.5))
    e = projdyn.excite(panda, iterations=100, workspace=box, links=[3, 4])
    least = min(min(p[0] for p in _panda_link_origins(q)) for q in e["q"])
    assert least > -0.011
    free = projdyn.excite(panda, iterations=100, workspace=box)
    # The tool's bound alone lets the elbow swing behind the base: the check shows something.
    assert min(min(p[0] for p in _panda_link_origins(q)) for q in free["q"]) < -0.05
    with pytest.raises(ValueError, match="give above or workspace too"):
        projdyn.excite(panda, links="all")
    with pytest.raises(ValueError, match="link 9 is not one of the robot's links 1 to 7"):
        projdyn.excite(panda, above=0.3, links=[9])
    with pytest.raises(ValueError, match='give "all" or a list'):
        projdyn.excite(panda, above=0.3, links="some")


def test_bad_input_raises(panda, excitation):
    e = excitation
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    with pytest.raises(ValueError, match=r"q has shape \[.*\]; expected \(\d+, 7\)"):
        projdyn.identify(panda, e["t"], e["q"][:, :6], tau)
    with pytest.raises(ValueError, match="give qd and qdd together"):
        projdyn.identify(panda, e["t"], e["q"], tau, qd=e["qd"])
    bad = tau.copy()
    bad[3, 2] = np.nan
    with pytest.raises(ValueError, match=r"tau3: row 3 \(0-based\) is NaN"):
        projdyn.identify(panda, e["t"], e["q"], bad)
    with pytest.raises(ValueError, match="samples"):
        projdyn.identify(panda, e["t"][:10], e["q"][:10], tau[:10], qd=e["qd"][:10], qdd=e["qdd"][:10])
    with pytest.raises(ValueError, match="cutoff"):
        projdyn.identify(panda, e["t"], e["q"], tau, cutoff=1000)
    with pytest.raises(ValueError, match="projdyn.excite"):
        projdyn.excite(panda, frequency=5.0)
    with pytest.raises(ValueError, match="dt"):
        projdyn.excite(panda, dt=0.0)


def test_a_fit_is_a_robot_whose_dynamics_are_the_fit(panda, excitation):
    # A heavier plant: 20 % on every base parameter but the friction (kept >= 0 anyway).
    e = excitation
    heavier_values = panda.base_parameters * 1.2
    heavier = panda.with_base_parameters(heavier_values)
    assert not heavier.is_bundled and heavier.dof == 7
    np.testing.assert_allclose(heavier.base_parameters, heavier_values, rtol=1e-9, atol=1e-12)
    q, qd, qdd = e["q"][::50], e["qd"][::50], e["qdd"][::50]
    # Inverse dynamics is linear in the base parameters: Y_b theta_b, with the fit's theta_b.
    Y = panda.base_regressor(q, qd, qdd)
    np.testing.assert_allclose(heavier.inverse_dynamics(q, qd, qdd), Y @ heavier_values, atol=1e-9)
    # The fit of the heavier robot's torques is the heavier robot again.
    tau = heavier.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    fit = projdyn.identify(panda, e["t"], e["q"], tau, qd=e["qd"], qdd=e["qdd"])
    again = panda.with_base_parameters(fit["values"])
    np.testing.assert_allclose(again.inverse_dynamics(q, qd, qdd), tau[::50], atol=1e-8)


def test_a_fit_drives_a_controller_as_its_model(panda_loaded):
    start = np.array([0, -0.3, 0, -2, 0, 1.8, 0.8])
    hold = dict(kp=49, kd=14, reference={"joints": ["start"] * 7})
    same = panda_loaded.with_base_parameters(panda_loaded.base_parameters)
    heavier = panda_loaded.with_base_parameters(panda_loaded.base_parameters * 1.2)
    exact, again, wrong = (projdyn.Controller(r, "joint_motion", q0=start, **hold) for r in (panda_loaded, same, heavier))
    q, qd = start + 0.05, np.full(7, 0.2)
    np.testing.assert_allclose(again(0.0, q, qd), exact(0.0, q, qd), rtol=1e-9, atol=1e-9)
    # Every base parameter 1.2 times: M, b and g are 1.2 times, so is the torque.
    np.testing.assert_allclose(wrong(0.0, q, qd), 1.2 * exact(0.0, q, qd), rtol=1e-9, atol=1e-9)


def test_base_parameters_of_the_wrong_shape_or_not_finite_are_refused(panda):
    n = len(panda.base_parameters)
    with pytest.raises(ValueError, match=rf"base has shape \({n - 1},\); expected \({n},\)"):
        panda.with_base_parameters(np.ones(n - 1))
    bad = panda.base_parameters.copy()
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"base\[3\] is NaN"):
        panda.with_base_parameters(bad)


def test_physical_parameters_are_a_robot_as_near_the_data_as_the_truth(panda, excitation):
    # The Panda's file has no friction: with noise, the unconstrained fit finds some below
    # zero. The consistent parameters are a robot (every body's pseudo-inertia positive
    # definite, friction not negative), no further from the fit than the truth, and
    # with_standard_parameters makes them a robot whose base parameters are theirs.
    e = excitation
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    noisy = tau + np.random.default_rng(7).normal(0, 0.05, tau.shape)
    fit = projdyn.identify(panda, e["t"], e["q"], noisy, qd=e["qd"], qdd=e["qdd"], physical=True)
    p = fit["physical"]
    assert p["converged"] and p["chi_squared"] <= p["file_chi_squared"]
    friction = [i for i, n in enumerate(fit["names"]) if n[:2] in ("Fv", "Fc")]
    assert (fit["values"][friction] < 0).any() and (p["base"][friction] >= 0).all()
    standard = p["standard"].reshape(7, 14)
    assert (standard[:, 9] > 0).all() and (standard[:, 10:13] >= 0).all()
    for body in standard:
        xx, xy, xz, yy, yz, zz, mx, my, mz, m = body[:10]
        inertia = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        sigma = np.trace(inertia) / 2 * np.eye(3) - inertia
        pseudo = np.zeros((4, 4))
        pseudo[:3, :3], pseudo[:3, 3], pseudo[3, :3], pseudo[3, 3] = sigma, (mx, my, mz), (mx, my, mz), m
        assert np.linalg.eigvalsh(pseudo).min() > 0
    robot = panda.with_standard_parameters(p["standard"])
    np.testing.assert_allclose(robot.base_parameters, p["base"], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(robot.standard_parameters, p["standard"], rtol=1e-12, atol=1e-15)
    assert "physical" not in projdyn.identify(panda, e["t"], e["q"], tau, qd=e["qd"], qdd=e["qdd"])


def _physical_robot(panda, excitation):
    e = excitation
    tau = panda.inverse_dynamics(e["q"], e["qd"], e["qdd"])
    noisy = tau + np.random.default_rng(7).normal(0, 0.05, tau.shape)
    fit = projdyn.identify(panda, e["t"], e["q"], noisy, qd=e["qd"], qdd=e["qdd"], physical=True)
    return panda.with_standard_parameters(fit["physical"]["standard"])


def test_a_consistent_robot_is_written_as_a_robot_file_that_loads_back(panda, excitation, tmp_path):
    robot = _physical_robot(panda, excitation)
    path = tmp_path / "physical.yaml"
    robot.write_robot_file(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["physical.urdf", "physical.yaml"]
    back = projdyn.Robot(path)
    np.testing.assert_allclose(back.standard_parameters, robot.standard_parameters, rtol=1e-12, atol=1e-15)
    q = excitation["q"][:50]
    np.testing.assert_allclose(back.mass_matrix(q), robot.mass_matrix(q), rtol=1e-12, atol=1e-14)
    with pytest.raises(ValueError, match=r"ends in \.yaml"):
        robot.write_robot_file(tmp_path / "physical.txt")
    with pytest.raises(OSError):
        robot.write_robot_file(tmp_path / "no_such_folder" / "physical.yaml")
    with pytest.raises(ValueError, match=r"standard has shape \(3,\); expected \(98,\)"):
        panda.with_standard_parameters(np.zeros(3))
