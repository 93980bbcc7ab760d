"""Writes projdyn/_projdyn.pyi from the built module's own docstrings.

Run after changing a method or its doc comment in python/src, with the
package built into the current environment (`pip install ./python`):

    python python/tools/write_stubs.py

python/tests/test_stubs.py fails while the stub and the module disagree.
"""

from pathlib import Path

import projdyn
from projdyn import _projdyn

STUB = Path(__file__).resolve().parents[1] / "projdyn" / "_projdyn.pyi"

#: The properties' types.
PROPERTIES = {
    "name": "str", "dof": "int", "is_bundled": "bool", "joint_names": "List[str]",
    "position_limits": "Array", "velocity_limits": "Array", "effort_limits": "Array",
    "friction_parameters": "Array", "gravity_acceleration": "Array",
    "standard_parameter_names": "List[str]", "standard_parameters": "Array",
    "base_parameter_names": "List[str]", "base_parameters": "Array",
    "base_parameter_combinations": "List[List[Tuple[int, float]]]", "functions": "List[str]",
}

#: The functions whose result is several arrays.
TUPLES = {
    "dynamics": "Tuple[Array, Array, Array, Array]",
    "kinematics": "Tuple[Array, Array, Array]",
    "inverse_dynamics_derivatives": "Tuple[Array, Array]",
    "forward_dynamics_derivatives": "Tuple[Array, Array, Array]",
}

HEADER = '''"""Types of projdyn's extension module, `projdyn._projdyn`.

Written by python/tools/write_stubs.py from the module's own docstrings
(python/tests/test_stubs.py checks that they agree)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]

__version__: str
'''


def docstring(text: str, indent: str) -> str:
    lines = ('"""' + "\n".join(line.rstrip() for line in text.split("\n")) + '"""').split("\n")
    return "\n".join(indent + line if line else "" for line in lines)


def stub() -> str:
    robot = projdyn.Robot
    out = [HEADER, "def bundled_robots() -> List[str]:", docstring(_projdyn.bundled_robots.__doc__, "    "), ""]
    out += ["def simulate(path: Union[str, PathLike]) -> Dict[str, Any]:", docstring(_projdyn.simulate.__doc__, "    "), ""]
    out += ["def identify(robot: Robot, t: ArrayLike, q: ArrayLike, tau: ArrayLike, *, qd: Optional[ArrayLike] = None,"
            " qdd: Optional[ArrayLike] = None, cutoff: float = 10.0, decimate: Optional[int] = None,"
            " torque_lag: float = 0.0, reversal_window: Optional[float] = None, physical: bool = False)"
            " -> Dict[str, Any]:",
            docstring(_projdyn.identify.__doc__, "    "), ""]
    out += ["def identify_payload(robot: Robot, t: ArrayLike, q: ArrayLike, tau: ArrayLike, *,"
            " qd: Optional[ArrayLike] = None, qdd: Optional[ArrayLike] = None, cutoff: float = 10.0,"
            " decimate: Optional[int] = None, torque_lag: float = 0.0,"
            " reversal_window: Optional[float] = None) -> Dict[str, Any]:",
            docstring(_projdyn.identify_payload.__doc__, "    "), ""]
    out += ["def excite(robot: Robot, *, harmonics: int = 5, frequency: float = 0.1, iterations: int = 1500,"
            " samples: int = 100, seed: int = 1, dt: float = 0.01, above: Optional[float] = None,"
            " workspace: Optional[Tuple[Tuple[float, float, float], Tuple[float, float, float]]] = None,"
            " links: Optional[Union[str, List[int]]] = None) -> Dict[str, Any]:",
            docstring(_projdyn.excite.__doc__, "    "), ""]
    out += ["class Robot:", docstring(robot.__doc__, "    "), ""]
    out.append("    def __init__(self, path: Union[str, PathLike], tip: Optional[str] = None) -> None: ...")
    out += ["    @staticmethod", "    def bundled(name: str) -> Robot:", docstring(robot.bundled.__doc__, "        ")]
    for name, kind in PROPERTIES.items():
        out += ["    @property", f"    def {name}(self) -> {kind}:", docstring(getattr(robot, name).__doc__, "        ")]
    out += ["    def with_base_parameters(self, base: ArrayLike) -> Robot:",
            docstring(robot.with_base_parameters.__doc__, "        ")]
    out += ["    def with_standard_parameters(self, standard: ArrayLike) -> Robot:",
            docstring(robot.with_standard_parameters.__doc__, "        ")]
    out += ["    def write_robot_file(self, path: Union[str, PathLike]) -> None:",
            docstring(robot.write_robot_file.__doc__, "        ")]
    for name in robot.bundled(_projdyn.bundled_robots()[0]).functions:
        method = getattr(robot, name)
        arguments = method.__text_signature__.strip("()").split(", ")[1:]
        signature = ", ".join(f"{a}: ArrayLike" for a in arguments)
        out += [f"    def {name}(self, {signature}) -> {TUPLES.get(name, 'Array')}:", docstring(method.__doc__, "        ")]
    out += controller()
    return "\n".join(out) + "\n"


#: The Controller's keywords after `robot`, `law` and `q0`, as the scenario format takes them.
KEYWORDS = ["kp", "kd", "force_gain", "task", "inertia", "compensation", "posture",
            "constraint", "passive", "reference", "force", "model"]


def controller() -> list:
    c = projdyn.Controller
    keywords = ", ".join(f"{k}: Any = None" for k in KEYWORDS)
    out = ["", "class Controller:", docstring(c.__doc__, "    "), ""]
    out.append(f"    def __init__(self, robot: Robot, law: str, *, q0: ArrayLike, {keywords}) -> None: ...")
    out += ["    @staticmethod", "    def from_scenario(path: Union[str, PathLike]) -> Controller:",
            docstring(c.from_scenario.__doc__, "        ")]
    out += ["    def __call__(self, t: float, q: ArrayLike, qd: ArrayLike) -> Array:", docstring(c.__call__.__doc__, "        ")]
    out += ["    def applied(self, tau: ArrayLike) -> None:", docstring(c.applied.__doc__, "        ")]
    for name, kind in (("estimate", "Array"), ("q0", "Array"), ("dof", "int"), ("law", "str")):
        out += ["    @property", f"    def {name}(self) -> {kind}:", docstring(getattr(c, name).__doc__, "        ")]
    return out


if __name__ == "__main__":
    STUB.write_text(stub())
    print(f"wrote {STUB}")
