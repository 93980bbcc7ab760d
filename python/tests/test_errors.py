"""Bad input raises a clear exception naming the argument or the file."""

import numpy as np
import pytest

import projdyn


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda r: r.jacobian(np.zeros(6)), r"q has shape \(6,\); expected \(7,\) for one state or \(k, 7\) for k states"),
        (lambda r: r.jacobian(np.zeros((2, 3, 7))), r"q has shape \(2, 3, 7\); expected \(7,\)"),
        (lambda r: r.jacobian(np.float64(1.0)), r"q has shape \(\); expected \(7,\)"),
        (lambda r: r.coriolis(np.zeros((4, 7)), np.zeros(7)), r"qd has shape \(7,\) but q has \(4, 7\)"),
        (lambda r: r.coriolis(np.zeros((4, 7)), np.zeros((5, 7))), r"qd has shape \(5, 7\) but q has \(4, 7\)"),
        (lambda r: r.gravity([0, 0, np.nan, 0, 0, 0, 0]), r"q\[2\] is NaN; every entry must be finite"),
        (lambda r: r.forward_dynamics(np.zeros((3, 7)), np.zeros((3, 7)), np.full((3, 7), np.inf)), r"tau\[0, 0\] is inf; every entry must be finite"),
    ],
)
def test_bad_arguments_raise_value_error(panda, panda_loaded, call, message):
    for robot in (panda, panda_loaded):
        with pytest.raises(ValueError, match=message):
            call(robot)


def test_arguments_numpy_cannot_convert(panda):
    with pytest.raises(ValueError, match="^q: could not convert string to float"):
        panda.gravity("not a state")
    with pytest.raises(TypeError, match="^qd: "):
        panda.coriolis(np.zeros(7), object())
    with pytest.raises(TypeError):
        panda.gravity()


def test_missing_robot_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="no such robot file"):
        projdyn.Robot(tmp_path / "absent.yaml")


def test_a_bad_robot_file_names_file_line_and_field(tmp_path, robots_dir):
    text = (robots_dir / "planar_2r.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("mass: ", "mass: -", 1))
    with pytest.raises(ValueError) as error:
        projdyn.Robot(bad)
    message = str(error.value)
    assert str(bad) in message and "mass" in message
    assert ":" in message.split(str(bad), 1)[1][:8], message  # file:line:col


def test_a_tip_with_robot_yaml_is_refused(robots_dir):
    with pytest.raises(ValueError, match="tip is for a .urdf file"):
        projdyn.Robot(robots_dir / "panda.yaml", tip="panda_link8")


def test_a_urdf_tip_that_is_no_link(robots_dir):
    with pytest.raises(ValueError, match="no_such_link"):
        projdyn.Robot(robots_dir / "panda.urdf", tip="no_such_link")


def test_unknown_bundled_robot_lists_the_bundled_ones():
    with pytest.raises(ValueError, match="bundled robots: .*panda"):
        projdyn.Robot.bundled("ur99")


def test_a_urdf_with_a_tip_loads(robots_dir):
    robot = projdyn.Robot(str(robots_dir / "panda.urdf"), tip="panda_link8")
    assert robot.dof == 7 and not robot.is_bundled
    assert robot.joint_names[0] == "panda_joint1"


def test_a_robot_files_warning_is_a_user_warning(robots_dir, tmp_path):
    planar = (robots_dir / "planar_2r.yaml").read_text()
    lopsided = planar.replace(
        "inertia: [0.001, m1*l1*l1/12, m1*l1*l1/12, 0, 0, 0]", "inertia: [1, 1, 3, 0, 0, 0]", 1
    )
    assert lopsided != planar
    path = tmp_path / "lopsided.yaml"
    path.write_text(lopsided)
    with pytest.warns(UserWarning, match=r"joint 1 \(shoulder\): link.inertia: breaks the triangle inequality"):
        robot = projdyn.Robot(path)
    # Allowed, as in a build: the robot loads and evaluates.
    assert robot.gravity(np.zeros(2)).shape == (2,)
