from os import PathLike
from typing import Any, Dict, List, Union

import numpy as np

from ._native import (
    HexapodError as HexapodError,
    InputError as InputError,
    Model as Model,
    ModelFileError as ModelFileError,
    NotConvergedError as NotConvergedError,
    OverflowError as OverflowError,
    ScenarioFileError as ScenarioFileError,
    SingularError as SingularError,
    UnreachableError as UnreachableError,
    __version__ as __version__,
)

class Run:
    label: str
    summary: Dict[str, Any]
    timeseries: Dict[str, np.ndarray]
    @property
    def stopped(self) -> Union[str, None]: ...
    def to_pandas(self) -> Any: ...

def simulate(path: Union[str, PathLike[str]], **overrides: Any) -> List[Run]: ...
