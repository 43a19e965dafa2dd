"""Type stubs of the extension (python/src/lib.rs)."""

from typing import Any, Dict, List, Optional

import numpy as np

class DorsalError(ValueError):
    """A bad argument, file or maneuver, or a run that failed: the command line's message, the argument named."""

def invoke(argv: List[str]) -> Dict[str, Any]:
    """Runs the command line in process (GIL released): ``stdout`` and ``runs`` (label, table, events, ended_by,
    end_time_s)."""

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
