"""projdyn.simulate: a scenario file run by the same runner as
`projdyn simulate`, its series and its results-table row."""

from pathlib import Path

import numpy as np
import pytest

import projdyn

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def test_a_thesis_scenario_runs_and_meets_its_bound():
    run = projdyn.simulate(SCENARIOS / "thesis" / "5_1_1a_joint_space.yaml")
    t, q, tau = run["t"], run["q"], run["tau"]
    k = len(t)
    assert k > 100 and q.shape == (k, 3) and tau.shape == (k, 3)
    assert run["x"].shape == (k, 3) and run["lambda"].shape == (k, 1)
    assert np.all(np.diff(t) > 0) and t[-1] == pytest.approx(20.0, abs=0.02)
    summary = run["summary"]
    assert summary["met"] is True and summary["failure"] is None
    assert summary["plant"] == "phantom_omni" and summary["law"] == "joint_motion"
    # Its bound (expect.steady_error 1e-5 rad) holds on the series too.
    steady = t >= 15.0
    assert np.abs(run["q"][steady] - run["q_d"][steady]).max() <= 1e-5
    assert summary["steady_error"] <= 1e-5
    # Its window, 15 s to the end; a sine's lag neither falls nor grows there.
    assert summary["steady_window"] == (15.0, 20.0)
    assert 0.5 < summary["steady_trend"] < 2.0 and "(15-20 s, flat)" in summary["row"]
    assert summary["row"].startswith("| 5_1_1a_joint_space |")
    # The tool stays on its plane (normal z, through the start): no speed along z.
    assert np.ptp(run["x"][:, 2]) < 1e-9
    assert run["tool_velocity"].shape == (k, 6) and np.abs(run["tool_velocity"][:, 2]).max() < 1e-6
    # A joint law has no task, so no null-space torque.
    assert run["null_space_torque"].shape == (k, 0)


def test_a_refused_run_says_why():
    run = projdyn.simulate(SCENARIOS / "arms" / "ur5_elbow_passive.yaml")
    summary = run["summary"]
    assert summary["refusal"] and "speed limit" in summary["refusal"]
    assert summary["met"] is True  # refused as the file expects


def test_bad_scenarios_raise(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such scenario file"):
        projdyn.simulate(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "robot: phantom_omni\ncontroller: {law: joint_motion, kp: 15, kd: 10}\n"
        "initial: {q: [0, 1, -0.5]}\nreference: {joints: [0, 1, -0.5]}\nduration: -1\n"
    )
    with pytest.raises(ValueError, match=r"bad.yaml.*duration"):
        projdyn.simulate(bad)
