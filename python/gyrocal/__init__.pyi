from typing import Any, Callable, Dict, List, Optional, Sequence, Union
import os
import numpy as np

PathLike = Union[str, os.PathLike]
Doc = Union[PathLike, Dict[str, Any]]
Data = Union[PathLike, Any, Dict[str, np.ndarray]]  # a path, a pandas DataFrame or a dict of arrays
Progress = Optional[Callable[[str, float], None]]  # f(stage, fraction of it); Ctrl-C stops the work

class Error(ValueError):
    """Bad input or a result the data cannot give; str(e) is the program's message."""
    file: str              # the file the library names ("" when none); never a temporary of the module
    line: int              # its line (0: none applies)
    problem: str           # the message without "file:line: "
    row: Optional[int]     # a DataFrame's or dict of arrays' row (0-based, positional), when one is named
    column: Optional[str]  # its column, when one is named

class AllanResult:
    tau_s: np.ndarray      # s
    adev: np.ndarray       # the series' unit
    adev_lo: np.ndarray    # 68% bound
    adev_hi: np.ndarray    # 68% bound
    edf: np.ndarray
    clusters: np.ndarray
    terms: Dict[str, Dict[str, Any]]  # the spec's noise section
    check: Dict[str, Any]             # missed, chi2_per_dof, table
    notes: List[str]
    warnings: List[str]
    outliers: int

def allan(rate: np.ndarray, sample_rate_hz: float, taus: Union[str, Sequence[float]] = "octave",
          unit: str = "deg_h", clip_outliers: Optional[float] = None, tau_min_s: Optional[float] = None,
          threads: int = 2, progress: Progress = None) -> AllanResult: ...
def fit(plan: Doc, data: Union[Data, Sequence[Data]], nominal: Optional[Doc] = None,
        clip_outliers: Optional[float] = None, exclude: Union[str, Sequence[str]] = (), all_terms: bool = False,
        progress: Progress = None) -> Dict[str, Any]: ...
def plan_check(plan: Doc, spec: Doc, progress: Progress = None) -> Dict[str, Any]: ...
def plan_design(spec: Doc, limits: Doc, budget_h: float, equipment: Optional[Doc] = None, base: Optional[Doc] = None,
                sample_rate_hz: float = 100.0, max_h: float = 100.0, bin_s: float = 60.0) -> Dict[str, Any]: ...
def simulate(spec: Doc, plan: Doc, seed: int = 0, output: str = "rate_deg_h",
             progress: Progress = None, station: Optional[str] = None) -> Dict[str, Any]: ...
def compensate(spec: Doc, data: Data, plan: Optional[Doc] = None, progress: Progress = None) -> Dict[str, Any]: ...
def accept(spec: Doc, limits: Doc) -> List[Dict[str, Any]]: ...
def read_spec(path: PathLike) -> Dict[str, Any]: ...
def write_spec(spec: Dict[str, Any], path: PathLike, format: Optional[str] = None) -> None: ...
