"""hexapod: six-degree-of-freedom parallel manipulators from Python.

Models read from TOML files, with exact inverse and forward kinematics,
Jacobians, forward and inverse dynamics and the dynamics' regressor, each on
N poses at a time (float64 numpy arrays, SI units, poses and twists in the
base frame {B}, quaternions [w, x, y, z]; ``docs/conventions.md``), and the
simulator: ``simulate(path, **overrides)`` runs a scenario file as
``hexapod simulate`` does.

A row that fails is never a silently wrong number: by default the call
raises the typed exception of the first bad row (``UnreachableError``,
``NotConvergedError``, ``SingularError``, ``InputError``, ``OverflowError``,
all ``HexapodError`` and so ``ValueError``), with its ``.row``; with
``errors="nan"`` the row is NaN and a boolean mask is returned last.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from os import PathLike
from typing import Any, Dict, List, Union

import numpy as np

from ._native import (
    HexapodError,
    InputError,
    Model,
    ModelFileError,
    NotConvergedError,
    OverflowError,
    ScenarioFileError,
    SingularError,
    UnreachableError,
    __version__,
    simulate_runs as _simulate_runs,
)

__all__ = [
    "HexapodError",
    "InputError",
    "Model",
    "ModelFileError",
    "NotConvergedError",
    "OverflowError",
    "Run",
    "ScenarioFileError",
    "SingularError",
    "UnreachableError",
    "simulate",
    "__version__",
]


@dataclass
class Run:
    """One controller's run of a scenario.

    ``summary`` is the run's ``summary.json`` as a dict; ``timeseries`` maps
    every recorded column (``time_s``, ``x_m``, ``q_leg1_m``, … as in
    ``docs/scenario-format.md``) to a numpy array with a value per tick.
    """

    label: str
    summary: Dict[str, Any]
    timeseries: Dict[str, np.ndarray] = field(repr=False)

    @property
    def stopped(self) -> Union[str, None]:
        """Why the run stopped early, or None when it ran to the end."""
        return self.summary.get("stopped")

    def to_pandas(self):
        """The time series as a pandas DataFrame (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self.timeseries)


def simulate(path: Union[str, "PathLike[str]"], **overrides: Any) -> List[Run]:
    """Run every controller of the scenario file at ``path``.

    Each keyword overrides a key of the file before it is read and checked,
    by its key path: ``simulate(p, duration_s=2.0, seed=3)``, and for nested
    keys ``simulate(p, **{"plant.friction.scale": 1.2,
    "plant.payload[0].mass_kg": 60.0})``. Returns a ``Run`` per controller,
    in the file's order. A bad file or override raises
    ``ScenarioFileError`` naming the file and the key.
    """
    runs = _simulate_runs(str(path), overrides or None)
    out = []
    for label, summary, names, values in runs:
        series = {name: values[:, k] for k, name in enumerate(names)}
        out.append(Run(label=label, summary=json.loads(summary), timeseries=series))
    return out
