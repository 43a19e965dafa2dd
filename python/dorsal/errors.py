"""What dorsal raises: :class:`DorsalError` (a ``ValueError``) and its kinds, each with ``field``, the keyword or
file field it blames (``None`` where there is none)::

    try:
        dorsal.turn(rudder=99)
    except dorsal.ParameterError as e:
        e.field            # "rudder"
"""

from __future__ import annotations

from typing import Any, Optional, Tuple

__all__ = ["DorsalError", "ManeuverError", "ParameterError", "VehicleError"]


class DorsalError(ValueError):
    """A bad argument, file or maneuver, or a run that failed; ``field`` names what to change."""

    def __init__(self, message: str, field: Optional[str] = None) -> None:
        super().__init__(message)
        self.field = field

    def __reduce__(self) -> Tuple[Any, ...]:
        return (type(self), (str(self), self.field))


class VehicleError(DorsalError):
    """The vehicle: an unknown preset, a file that cannot be read, a field out of range (``field`` is the vehicle
    file's, e.g. ``"hull.diameter_m"`` or ``"coefficients.Nxx"``)."""


class ManeuverError(DorsalError):
    """A maneuver file or dict (``field`` is its field, e.g. ``"duration_s"``), or a run that failed."""


class ParameterError(DorsalError):
    """A keyword argument: out of range, of the wrong type or unknown (``field`` is the keyword as written, e.g.
    ``"rudder"``)."""
