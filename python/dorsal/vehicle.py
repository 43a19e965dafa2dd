"""A vehicle to run: a preset or a vehicle file, its dorsal fin, and overrides of its derived coefficients."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Optional, Union

from . import _dorsal
from ._cli import DorsalError, Inline, call_json, flag_args, keyword_message

__all__ = ["Vehicle", "PRESETS", "vehicle_args"]

#: The presets dorsal ships (``dorsal --help`` lists them too).
PRESETS = (
    "remus100-trakht2019",
    "remus100-trakht2019-published",
    "remus100-prestero2001",
    "remus100-prestero2001-table",
)


class Vehicle:
    """A vehicle: a preset name or a vehicle file (TOML), with the dorsal fin's changes and coefficient overrides.

    ``Vehicle("remus100-trakht2019").with_fin(x=0.15, angle=-10)`` is the vehicle of ``--dorsal-x 0.15
    --dorsal-angle -10``. A vehicle is immutable: ``with_*`` return a new one. Pass it as ``vehicle=`` to any
    function.
    """

    def __init__(self, source: Union[str, "os.PathLike[str]"] = PRESETS[0]) -> None:
        """``source``: a preset name (:data:`PRESETS`) or the path of a vehicle file."""
        self._source = os.fspath(source) if not isinstance(source, str) else source
        self._fin: Dict[str, Any] = {}
        self._coefficients: Dict[str, float] = {}
        # Checked now: an unknown preset or a bad file is named here, not at the first run.
        self._file_text()

    @classmethod
    def preset(cls, name: str) -> "Vehicle":
        """The preset ``name``."""
        if name not in PRESETS:
            raise DorsalError(f"vehicle {name!r}: not a preset (one of {', '.join(PRESETS)}) or a file")
        return cls(name)

    def _copy(self) -> "Vehicle":
        other = Vehicle.__new__(Vehicle)
        other._source = self._source
        other._fin = dict(self._fin)
        other._coefficients = dict(self._coefficients)
        return other

    def with_fin(
        self, x: Optional[float] = None, area: Optional[float] = None, angle: Optional[float] = None
    ) -> "Vehicle":
        """The vehicle with its dorsal fin erected: ``x`` its centre (m, positive forward of the CG), ``area`` its
        planform area (m²), ``angle`` (deg, positive as a positive rudder); what is not given stays the file's."""
        other = self._copy()
        other._fin.pop("no_dorsal", None)
        for key, value in (("dorsal_x", x), ("dorsal_area", area), ("dorsal_angle", angle)):
            if value is not None:
                other._fin[key] = value
        if not any(k in other._fin for k in ("dorsal_x", "dorsal_area", "dorsal_angle")):
            # Erected where the file puts it: its own x, given explicitly (as `--dorsal-x` does).
            other._fin["dorsal_x"] = self.as_dict()["dorsal_fin"]["x_m"]
        return other

    def without_fin(self) -> "Vehicle":
        """The vehicle with its dorsal fin retracted (``--no-dorsal``)."""
        other = self._copy()
        other._fin = {"no_dorsal": True}
        return other

    def with_coefficients(self, **values: float) -> "Vehicle":
        """The vehicle with derived coefficients overridden by name (SI, the keys of :meth:`coefficients`:
        ``Yvv=-150.0``), as a vehicle file's ``[coefficients]`` table does."""
        other = self._copy()
        other._coefficients.update({k: float(v) for k, v in values.items()})
        return other

    def _file_text(self) -> str:
        """The vehicle file's TOML with the coefficient overrides (the fin's changes are flags)."""
        try:
            return _dorsal.vehicle_file(self._source, self._coefficients or None)
        except DorsalError as e:
            raise DorsalError(keyword_message(str(e))) from None

    def to_toml(self) -> str:
        """The vehicle file (TOML) of this vehicle, the fin's changes not included."""
        return self._file_text()

    def as_dict(self) -> Dict[str, Any]:
        """The vehicle file as a dict (its tables: ``hull``, ``dorsal_fin``, …; the fin's changes not included)."""
        try:
            return json.loads(_dorsal.vehicle_json(self._source, self._coefficients or None))
        except DorsalError as e:
            raise DorsalError(keyword_message(str(e))) from None

    def coefficients(self) -> Dict[str, float]:
        """Every derived hydrodynamic coefficient: the keys and values of ``dorsal coeffs --json`` (SI, angles in
        rad)."""
        values, _ = call_json(["coeffs"] + vehicle_args(self))
        return values

    def __repr__(self) -> str:
        parts = [repr(self._source)]
        parts += [f"{k}={v!r}" for k, v in self._fin.items()]
        if self._coefficients:
            parts.append(f"coefficients={self._coefficients!r}")
        return f"Vehicle({', '.join(parts)})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Vehicle) and (self._source, self._fin, self._coefficients) == (
            other._source,
            other._fin,
            other._coefficients,
        )

    def __hash__(self) -> int:
        return hash((self._source, tuple(sorted(self._fin.items())), tuple(sorted(self._coefficients.items()))))


def vehicle_args(vehicle: Union[None, str, "os.PathLike[str]", Vehicle]) -> List[Any]:
    """The flags that give ``vehicle`` to a subcommand: a preset, a file, or a :class:`Vehicle` (whose coefficient
    overrides travel as a vehicle file's text, its fin as the dorsal flags)."""
    if vehicle is None:
        return []
    if isinstance(vehicle, Vehicle):
        source: Any = Inline(vehicle._file_text(), "(the Vehicle's file)") if vehicle._coefficients else vehicle._source
        return ["--vehicle", source] + flag_args(vehicle._fin)
    if isinstance(vehicle, (str, os.PathLike)):
        return ["--vehicle", os.fspath(vehicle)]
    raise DorsalError(f"vehicle: expected a preset name, a path or a dorsal.Vehicle, got {type(vehicle).__name__}")
