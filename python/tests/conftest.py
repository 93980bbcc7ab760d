"""Shared fixtures: the checkout's robot files and random states."""

from pathlib import Path

import numpy as np
import pytest

import projdyn

#: The checkout's robots/ folder (the tests run from a clone).
ROBOTS = Path(__file__).resolve().parents[2] / "robots"


@pytest.fixture(scope="session")
def robots_dir() -> Path:
    return ROBOTS


@pytest.fixture(scope="session")
def panda() -> projdyn.Robot:
    return projdyn.Robot.bundled("panda")


@pytest.fixture(scope="session")
def panda_loaded() -> projdyn.Robot:
    return projdyn.Robot(ROBOTS / "panda.yaml")


def random_states(robot: projdyn.Robot, k: int, seed: int = 0):
    """k states (q, qd, qdd) inside the position limits (where given) and
    at moderate speeds."""
    rng = np.random.default_rng(seed)
    limits = robot.position_limits
    low = np.where(np.isfinite(limits[:, 0]), limits[:, 0], -np.pi)
    high = np.where(np.isfinite(limits[:, 1]), limits[:, 1], np.pi)
    q = rng.uniform(low, high, (k, robot.dof))
    qd = rng.uniform(-1.5, 1.5, (k, robot.dof))
    qdd = rng.uniform(-3.0, 3.0, (k, robot.dof))
    return q, qd, qdd
