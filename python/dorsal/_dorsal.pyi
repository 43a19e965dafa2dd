"""Type stubs of the extension (python/src/lib.rs): the library's typed front door."""

from typing import Any, Dict, List, Optional, Tuple

import numpy as np

#: Whether ``save_rrd`` and ``save_mcap`` can write a recording (built with ``--features rrd``).
HAS_RRD: bool

class Vehicle:
    """A preset or vehicle file, read and checked once, with any coefficient overrides."""

    name: str
    @staticmethod
    def load(source: str) -> "Vehicle": ...
    @staticmethod
    def from_toml(text: str) -> "Vehicle": ...
    def with_coefficients(self, coefficients: Dict[str, float]) -> "Vehicle": ...
    def to_toml(self) -> str: ...
    def as_dict(self) -> Dict[str, Any]: ...

class RunHandle:
    """One run: its label, events and ending, its time history on demand."""

    label: str
    events: List[Tuple[float, str]]
    ended_by: str
    end_time_s: float
    def table(self) -> Dict[str, np.ndarray]:
        """The CSV's columns as float64 arrays at full precision."""
    def save_csv(self, path: str) -> None: ...

class Outcome:
    """A maneuver's metrics and runs."""

    def metrics(self) -> Dict[str, Any]: ...
    def runs(self) -> List[RunHandle]: ...
    def save_rrd(self, path: str) -> None: ...
    def save_mcap(self, path: str) -> None: ...

class Simulator:
    """A vehicle checked once, its models derived once."""

    def __init__(
        self,
        vehicle: Vehicle,
        dorsal_x: Optional[float] = None,
        dorsal_area: Optional[float] = None,
        dorsal_angle: Optional[float] = None,
        no_dorsal: bool = False,
    ) -> None: ...
    def vehicle(self) -> Vehicle: ...
    def maneuver(
        self, key: str, keywords: Dict[str, Any], retracted: bool = False, erected_by: Optional[str] = None
    ) -> Outcome: ...
    def coeffs(self) -> Dict[str, Any]: ...
    def stability(self, speed: Optional[float] = None) -> Dict[str, Any]: ...
    def sensitivity(self, maneuver: str = "turn", rudder: float = 10.0, step: float = 1.0) -> Dict[str, Any]: ...
    def tank(
        self,
        test: str,
        speed: Optional[float] = None,
        convention: str = "hydrodynamic",
        range: Optional[float] = None,
        points: int = 21,
        amplitude: Optional[float] = None,
        frequency: Optional[float] = None,
        cycles: int = 3,
        drift: Optional[float] = None,
    ) -> Tuple[Dict[str, Any], List[str], np.ndarray]:
        """A captive test: its report, the readings' channel names and a 2-D array of one row per reading."""
    def wave_tank(
        self,
        height: Optional[float] = None,
        period: Optional[float] = None,
        direction: Optional[float] = None,
        depth: Optional[float] = None,
        water_depth: Optional[float] = None,
        spheroid: Optional[Tuple[float, float]] = None,
    ) -> Tuple[Dict[str, Any], List[str], np.ndarray]:
        """The wave test: its report, the readings' channel names and a 2-D array of one row per reading."""
    def trial(
        self,
        input: str,
        amplitude: float,
        plane: str = "horizontal",
        step: float = 1.0,
        start: float = 5.0,
        duration: float = 300.0,
        sample_rate: float = 20.0,
        dof: Optional[int] = None,
        bits: int = 7,
        switch: Optional[float] = None,
    ) -> Outcome: ...
    def uncertainty(
        self,
        samples: int,
        seed: int = 1,
        maneuver: str = "turn",
        rudder: float = 10.0,
        uncertainty: Optional[str] = None,
    ) -> Dict[str, Any]: ...

def check_waves(text: str) -> None:
    """Raises ParameterError naming ``waves`` if the sea state ``KEY=VALUE,…`` cannot be."""

def run_file(path: str) -> Outcome: ...
def run_maneuver(base_dir: str, text: Optional[str] = None, table: Optional[Dict[str, Any]] = None) -> Outcome: ...
def sweep(vehicle: Vehicle, keywords: Dict[str, Any], points: Optional[Tuple[int, int]] = None) -> Dict[str, np.ndarray]:
    """Runs the sweep of ``keywords`` on ``vehicle`` (GIL released): its columns as arrays at full precision
    (float64, NaN where not reached; bool for a yes/no column); ``points`` a shard (start, end excluded)."""

def sweep_count(vehicle: Vehicle, keywords: Dict[str, Any]) -> int:
    """The number of points of the sweep of ``keywords`` on ``vehicle`` (its axes checked, nothing run)."""

def parse_range(name: str, text: str) -> List[float]: ...
def tank_tests() -> List[Dict[str, Any]]:
    """The towing tank's tests: key, description, dynamic (a PMM test), vertical."""

def identify(
    record: Any,
    model: str,
    plane: str = "horizontal",
    columns: List[str] = ...,
    bootstrap: int = 200,
    seed: int = 1,
    confidence: float = 0.95,
    smoothing: float = 0.5,
    noise: Optional[float] = None,
    noise_seed: int = 1,
    validate: Optional[Any] = None,
) -> Dict[str, Any]:
    """Identifies ``model`` from a record: a CSV file's path or (names, values) of its columns."""
def maneuvers() -> List[Dict[str, Any]]:
    """The catalogue's maneuvers: key, description, parameters and defaults."""

class Stepper:
    """N vehicles driven step by step (the Gymnasium environments' engine)."""

    columns: List[str]
    def __init__(self, simulator: Simulator, count: int, dof: int, sample_rate_hz: float) -> None: ...
    def reset(
        self,
        index: int,
        heading_deg: float,
        depth_m: Optional[float] = None,
        current: Optional[Tuple[float, float]] = None,
        heading_hold: bool = False,
        depth_hold: bool = False,
        waves: Optional[str] = None,
    ) -> np.ndarray: ...
    def step(self, commands: np.ndarray, dt_s: float) -> Tuple[np.ndarray, np.ndarray, List[Optional[str]]]: ...
    def ended_by(self, index: int) -> Optional[str]: ...
