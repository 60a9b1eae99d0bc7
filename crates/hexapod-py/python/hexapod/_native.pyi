"""Type stubs of hexapod's native module (units in each docstring)."""

from os import PathLike
from typing import Any, Dict, List, Literal, Optional, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]
Rows = Union[Array, List[float], List[List[float]]]
Errors = Literal["raise", "nan"]

__version__: str

class HexapodError(ValueError):
    row: int
class InputError(HexapodError): ...
class UnreachableError(HexapodError): ...
class NotConvergedError(HexapodError): ...
class SingularError(HexapodError): ...
class OverflowError(HexapodError): ...
class ModelFileError(HexapodError): ...
class ScenarioFileError(HexapodError): ...

class Model:
    """A parallel manipulator read from its model file; immutable."""

    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> "Model":
        """Read a model file (TOML, docs/model-format.md)."""
    @staticmethod
    def from_toml(text: str, source: Union[str, PathLike[str]] = "<string>") -> "Model":
        """A model from TOML text; `source` names it in errors."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def leg_kind(self) -> Literal["ups", "pus"]:
        """"ups": legs that change length; "pus": sliders on rails, links of constant length."""
    @property
    def home(self) -> Tuple[Array, Array]:
        """Home pose: position [m] (3,), quaternion [w, x, y, z] (4,)."""
    @property
    def home_joints(self) -> Array:
        """Actuated coordinates at home [m] (6,)."""
    @property
    def joint_ranges(self) -> Array:
        """[min, max] of each actuated coordinate [m] (6, 2)."""
    @property
    def platform_mass_kg(self) -> float: ...
    @property
    def platform_com_m(self) -> Array:
        """Centre of mass in {P} [m] (3,)."""
    @property
    def platform_inertia_kg_m2(self) -> Array:
        """Inertia about the centre of mass, axes of {P} [kg·m²] (3, 3)."""
    @property
    def moving_mass_kg(self) -> float: ...
    @property
    def gravity_m_s2(self) -> Array:
        """Gravity in {B} [m/s²] (3,)."""
    @property
    def parameter_names(self) -> List[str]:
        """Names of the dynamic parameters, in the regressor's column order."""
    @property
    def parameters(self) -> Array:
        """The dynamic parameters (P,): regressor(...) @ parameters is the generalized force."""
    def ik(self, position: Rows, quaternion: Rows, *, errors: Errors = "raise") -> Any:
        """Actuated coordinates [m] (N, 6) of the poses; with errors="nan": (joints, mask)."""
    def jacobian(self, position: Rows, quaternion: Rows, *, errors: Errors = "raise") -> Any:
        """J (N, 6, 6) with q̇ = J @ [v, ω] (twist in {B}); with errors="nan": (J, mask)."""
    def fk(
        self,
        joints: Rows,
        guess: Optional[Tuple[Rows, Rows]] = None,
        *,
        tolerance_m: float = 1e-12,
        max_iterations: int = 30,
        errors: Errors = "raise",
    ) -> Any:
        """(position [m] (N, 3), quaternion (N, 4), w ≥ 0) of the joints [m] (N, 6), from `guess` or home."""
    def forward_dynamics(
        self,
        position: Rows,
        quaternion: Rows,
        velocity: Rows,
        angular_velocity: Rows,
        forces: Rows,
        *,
        friction: bool = True,
        external_force: Optional[Rows] = None,
        external_moment: Optional[Rows] = None,
        errors: Errors = "raise",
    ) -> Any:
        """(linear [m/s²] (N, 3), angular [rad/s²] (N, 3)) acceleration in {B} under actuator forces [N] (N, 6)."""
    def inverse_dynamics(
        self,
        position: Rows,
        quaternion: Rows,
        velocity: Rows,
        angular_velocity: Rows,
        linear_acceleration: Rows,
        angular_acceleration: Rows,
        *,
        friction: bool = True,
        external_force: Optional[Rows] = None,
        external_moment: Optional[Rows] = None,
        errors: Errors = "raise",
    ) -> Any:
        """Actuator forces [N] (N, 6) that give the accelerations at the state."""
    def regressor(
        self,
        position: Rows,
        quaternion: Rows,
        velocity: Rows,
        angular_velocity: Rows,
        linear_acceleration: Rows,
        angular_acceleration: Rows,
        *,
        errors: Errors = "raise",
    ) -> Any:
        """Y (N, 6, P): Y @ parameters = M·ẍ + h + Jᵀ·f(q̇) [N, N·m]."""

def simulate_runs(
    path: str, overrides: Optional[Dict[str, Any]] = None
) -> List[Tuple[str, str, List[str], Array]]: ...
