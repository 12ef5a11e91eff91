# The extension module `awe._awe` as type checkers read it (python/src/).
# A stub must restate every signature it types, so its parameter lists repeat
# those of the wrappers in awe/records.py that the extension's class is
# given; python/tests/test_typing.py checks the stub with mypy and fails when
# a restated signature parts from its wrapper's.
from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

#: The planner's size limits (``planner::config::limits``).
MAX_RECORD_BYTES: int
MAX_CONFIG_BYTES: int
MAX_TABLE_BYTES: int
MAX_INTERVALS: int
MAX_RECORD_VALUES: int

class RecordError(ValueError):
    path: Optional[str]
    line: Optional[int]
    column: Optional[int]

class Record:
    # The constructors awe/records.py attaches to the class, restated (a stub
    # may not import its package's wrappers without an import circle);
    # python/tests/test_typing.py fails when they part.
    @staticmethod
    def from_arrays(
        times: npt.ArrayLike, gates_m: npt.ArrayLike, speeds: npt.ArrayLike, fill: bool = False
    ) -> Record: ...
    @staticmethod
    def from_pandas(frame: Any, fill: bool = False) -> Record: ...
    @staticmethod
    def from_xarray(
        obj: Any,
        speed: Optional[str] = None,
        height: Optional[str] = None,
        time: Optional[str] = None,
        height_offset: float = 0.0,
        fill: bool = False,
    ) -> Record: ...
    def to_xarray(self) -> Any: ...
    @property
    def gates_m(self) -> npt.NDArray[np.float64]: ...
    @property
    def times(self) -> npt.NDArray[np.float64]: ...
    @property
    def speeds(self) -> npt.NDArray[np.float64]: ...
    @property
    def interval_s(self) -> float: ...
    @property
    def source(self) -> str: ...
    @property
    def sha256(self) -> str: ...
    def to_pandas(self) -> Any: ...
    def __len__(self) -> int: ...

class Params:
    h_min: float
    h_max: float
    r_max: float
    tau_s: float
    horizon: int
    v_r: float
    k1: float
    k2: float
    k3: float
    v_cap: float
    samples: int
    h_start: Optional[float]
    #: The power table's path (``power_table (arrays)`` / ``power_table
    #: (DataFrame)`` for one given so); absent (AttributeError) with the
    #: paper's model.
    power_table: str
    def __init__(self, **kwargs: Any) -> None:
        """Keys as in a parameter file; ``power_table``: a path (str or
        os.PathLike), a pandas DataFrame (index: wind speed in m/s, columns:
        heights in m, values: P_gen in kW) or ``(speeds, heights, values)``,
        read and checked here (ValueError names the line and column)."""
    def to_dict(self) -> Dict[str, Any]: ...
    def power(self) -> Dict[str, Any]:
        """The power model as reports name it: ``{"model": "paper"}`` or
        ``{"model": "table", "path", "sha256", "speeds", "heights"}``."""

def _check_array_size(rows: int, gates: int, source: str = "arrays") -> None: ...
def read_record(
    path: Union[str, PathLike, None] = None, fill: bool = False, resample: Optional[float] = None
) -> Record: ...
def estimate_sigma(
    record: Union[Record, str, None] = None, params: Union[Params, Dict[str, Any], None] = None
) -> Tuple[float, float, float]: ...
def _num(x: float) -> str:
    """`x` as every message of the package prints a number: the shortest
    round trip, in scientific notation outside [1e-4, 1e6) (``1e300``)."""
def _params(params: Union[Params, Dict[str, Any], None] = None) -> Params: ...
def fit_forecast(
    record: Optional[Record] = None,
    forecast: str = "gpkf",
    params: Union[Params, Dict[str, Any], None] = None,
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
) -> Dict[str, Any]: ...
#: The evaluation options (METHOD.md section 11) as `run`, `study` and
#: `compare` pass them on: ``train_days``, ``sigma``, ``forecast``,
#: ``bootstrap``, ``fitted`` (the dict of `fit_forecast`); an absent or
#: None value is the default.
Evaluation = Dict[str, Any]

def _check_study(
    alphas: str = "0.50:0.99:0.01", planner: str = "dp", evaluation: Optional[Evaluation] = None
) -> List[float]: ...
def _check_run(
    subject: Dict[str, Any], planner: str = "dp", evaluation: Optional[Evaluation] = None
) -> Tuple[str, str, str, Optional[float]]: ...
def run(
    record: Optional[Record],
    sensor: Optional[str],
    objective: Optional[str],
    alpha: Optional[float],
    baseline: Optional[str],
    planner: str,
    params: Union[Params, Dict[str, Any], None],
    evaluation: Optional[Evaluation] = None,
    export_limit: Union[float, str, List[float], None] = None,
    cap_blind: bool = False,
) -> Dict[str, Any]: ...
def study(
    record: Optional[Record],
    params: Union[Params, Dict[str, Any], None],
    alphas: str,
    planner: str,
    evaluation: Optional[Evaluation] = None,
    threads: Optional[int] = None,
    export_limit: Union[float, str, List[float], None] = None,
    forecasts: Union[str, Sequence[str], None] = None,
) -> Dict[str, Any]: ...
def compare(
    record: Optional[Record],
    params: Union[Params, Dict[str, Any], None],
    sensor: Optional[str],
    objective: str,
    alpha: Optional[float],
    planners: Union[str, List[str], None],
    evaluation: Optional[Evaluation] = None,
    export_limit: Union[float, str, List[float], None] = None,
    cap_blind: bool = False,
) -> Dict[str, Any]: ...
def _check_export_limit(export_limit: Union[float, str, List[float], None] = None, cap_blind: bool = False) -> None: ...
def cli_main(args: List[str]) -> int:
    """The ``awe`` program on `args` (its name first); its exit status."""
    ...
