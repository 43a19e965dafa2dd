"""Type stubs of the extension (python/src/lib.rs)."""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np

class DorsalError(ValueError):
    """A bad argument, file or maneuver, or a run that failed: the command line's message, the argument named."""

class RunHandle:
    """One run an invocation made: its label, events and ending, its time history on demand."""

    label: str
    events: List[Tuple[float, str]]
    ended_by: str
    end_time_s: float
    def table(self) -> Dict[str, np.ndarray]:
        """The CSV's columns as arrays."""

def invoke(argv: List[str]) -> Dict[str, Any]:
    """Runs the command line in process (GIL released): ``stdout`` and ``runs`` (a :class:`RunHandle` each)."""

def csv_table(text: str) -> Dict[str, np.ndarray]:
    """The columns of a CSV text as arrays (float64, or bool for true/false columns)."""

def toml_from_json(json: str) -> str:
    """A maneuver file's TOML text from a dict's JSON text."""

def resolve_vehicle_path(text: str, base_dir: str) -> str:
    """The text with a relative vehicle path made absolute from ``base_dir``."""

def vehicle_file(base: str, coefficients: Optional[Dict[str, float]] = None) -> str:
    """A preset's or vehicle file's TOML with coefficient overrides."""

def vehicle_json(base: str, coefficients: Optional[Dict[str, float]] = None) -> str:
    """The vehicle of :func:`vehicle_file` as JSON text."""

class Stepper:
    """N vehicles driven step by step (the Gymnasium environments' engine)."""

    columns: List[str]
    def __init__(
        self,
        vehicle: str,
        count: int,
        dof: int,
        sample_rate_hz: float,
        dorsal_x: Optional[float] = None,
        dorsal_area: Optional[float] = None,
        dorsal_angle: Optional[float] = None,
        no_dorsal: bool = False,
    ) -> None: ...
    def reset(
        self,
        index: int,
        heading_deg: float,
        depth_m: Optional[float] = None,
        current: Optional[Tuple[float, float]] = None,
        heading_hold: bool = False,
        depth_hold: bool = False,
    ) -> np.ndarray: ...
    def step(self, commands: np.ndarray, dt_s: float) -> Tuple[np.ndarray, np.ndarray, List[Optional[str]]]: ...
    def ended_by(self, index: int) -> Optional[str]: ...
