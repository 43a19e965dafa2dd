"""A vehicle to run: a preset or a vehicle file, its dorsal fin, and overrides of its derived coefficients."""

from __future__ import annotations

import numbers
import os
from typing import Any, Callable, Dict, Optional, TypeVar, Union

from . import _dorsal
from .errors import ParameterError

T = TypeVar("T")

__all__ = ["Vehicle", "PRESETS", "FIN_KEYWORDS", "DORSAL_KEYWORDS", "VENTRAL_KEYWORDS"]

#: The presets dorsal ships (``dorsal --help`` lists them too).
PRESETS = (
    "remus100-trakht2019",
    "remus100-trakht2019-published",
    "remus100-prestero2001",
    "remus100-prestero2001-table",
)

#: The keywords that give the dorsal fin's geometry or angle (any erects it): the CLI's ``--dorsal-x``, …
DORSAL_KEYWORDS = (
    "dorsal_x",
    "dorsal_area",
    "dorsal_angle",
    "dorsal_span",
    "dorsal_root_chord",
    "dorsal_tip_chord",
    "dorsal_sweep",
)

#: The keywords that give the ventral (anal) fin's geometry or angle (a vehicle without one gets a copy of its
#: dorsal fin below the hull): the CLI's ``--ventral-x``, …
VENTRAL_KEYWORDS = (
    "ventral_x",
    "ventral_area",
    "ventral_angle",
    "ventral_span",
    "ventral_root_chord",
    "ventral_tip_chord",
    "ventral_sweep",
)

#: Every keyword that changes a run's fins: the numbers above and the switches ``no_dorsal`` (retract the dorsal
#: fin), ``ventral_linked`` (the ventral fin's angle and erection follow the dorsal's) and ``no_ventral``.
FIN_KEYWORDS = DORSAL_KEYWORDS + ("no_dorsal",) + VENTRAL_KEYWORDS + ("ventral_linked", "no_ventral")


def fin_changes(given: Dict[str, Any]) -> Dict[str, Any]:
    """The fins' changes among keyword arguments, checked: numbers for the fins' x (m), area (m²), angle (deg),
    span (m), chords (m) and sweep (deg), bools for the switches; ``no_dorsal`` conflicts with the dorsal fin's
    numbers, ``no_ventral`` with the ventral fin's."""
    fin: Dict[str, Any] = {}
    unknown = [k for k in given if k not in FIN_KEYWORDS]
    if unknown:
        raise ParameterError(f"{unknown[0]}: not a fin keyword (one of {', '.join(FIN_KEYWORDS)})", unknown[0])
    for name in DORSAL_KEYWORDS + VENTRAL_KEYWORDS:
        value = given.get(name)
        if value is None:
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ParameterError(f"{name}: expected a number, got {type(value).__name__} {value!r}", name)
        fin[name] = float(value)
    for switch, numbers_of in (("no_dorsal", DORSAL_KEYWORDS), ("no_ventral", VENTRAL_KEYWORDS + ("ventral_linked",))):
        if not given.get(switch):
            continue
        clash = next((k for k in numbers_of if fin.get(k) is not None or (k == "ventral_linked" and given.get(k))), None)
        if clash is not None:
            raise ParameterError(f"{switch}: conflicts with {clash}", switch)
        fin[switch] = True
    if given.get("ventral_linked"):
        if "ventral_angle" in fin:
            raise ParameterError("ventral_linked: conflicts with ventral_angle (a linked fin takes the dorsal's)", "ventral_linked")
        fin["ventral_linked"] = True
    return fin


def _as_written(prefix: str, f: Callable[..., T]) -> Callable[..., T]:
    """``f``, whose ``ParameterError`` on a fin keyword (``dorsal_x``) names it as :meth:`Vehicle.with_fin` or
    :meth:`Vehicle.with_ventral` takes it (``x``)."""

    def written(*args: Any) -> T:
        try:
            return f(*args)
        except ParameterError as e:
            field = e.field or ""
            if not field.startswith(prefix):
                raise
            keyword = field[len(prefix) :]
            message = str(e)
            message = keyword + message[len(field) :] if message.startswith(field) else message
            raise ParameterError(message, keyword) from None

    return written


class Vehicle:
    """A vehicle: a preset name or a vehicle file (TOML), with the dorsal fin's changes and coefficient overrides.

    ``Vehicle("remus100-trakht2019").with_fin(x=0.15, angle=-10)`` is the vehicle of ``--dorsal-x 0.15
    --dorsal-angle -10``. A vehicle is immutable: ``with_*`` return a new one. Pass it as ``vehicle=`` to any
    function, or make a :class:`dorsal.Simulator` of it to run many maneuvers on models derived once. The file is
    read (and checked) once, when the vehicle is made.
    """

    def __init__(self, source: Union[str, "os.PathLike[str]"] = PRESETS[0]) -> None:
        """``source``: a preset name (:data:`PRESETS`) or the path of a vehicle file."""
        try:
            self._source = os.fspath(source)
        except TypeError:
            raise ParameterError(
                f"vehicle: expected a preset name or a vehicle file's path, got {type(source).__name__} {source!r}",
                "vehicle",
            ) from None
        self._base = _dorsal.Vehicle.load(self._source)
        self._fin: Dict[str, Any] = {}
        self._coefficients: Dict[str, float] = {}
        self._simulator: Optional[Any] = None

    @classmethod
    def preset(cls, name: str) -> "Vehicle":
        """The preset ``name``."""
        if name not in PRESETS:
            raise ParameterError(f"vehicle {name!r}: not a preset (one of {', '.join(PRESETS)}) or a file", "vehicle")
        return cls(name)

    def _copy(self) -> "Vehicle":
        other = Vehicle.__new__(Vehicle)
        other._source = self._source
        other._base = self._base
        other._fin = dict(self._fin)
        other._coefficients = dict(self._coefficients)
        other._simulator = None
        return other

    def with_fin(
        self,
        x: Optional[float] = None,
        area: Optional[float] = None,
        angle: Optional[float] = None,
        *,
        span: Optional[float] = None,
        root_chord: Optional[float] = None,
        tip_chord: Optional[float] = None,
        sweep: Optional[float] = None,
    ) -> "Vehicle":
        """The vehicle with its dorsal fin erected: ``x`` its station (m, positive forward of the CG), ``area`` its
        planform area (m²), ``angle`` (deg, positive as a positive rudder), ``span`` (m), ``root_chord`` and
        ``tip_chord`` (m; with the area, at most one of them), ``sweep`` (deg, quarter chord, the tip aft when
        positive); what is not given stays the file's."""
        other = self._copy()
        other._fin.pop("no_dorsal", None)
        given = _as_written("dorsal_", fin_changes)(
            {
                "dorsal_x": x,
                "dorsal_area": area,
                "dorsal_angle": angle,
                "dorsal_span": span,
                "dorsal_root_chord": root_chord,
                "dorsal_tip_chord": tip_chord,
                "dorsal_sweep": sweep,
            }
        )
        other._fin.update(given)
        if not any(k in other._fin for k in DORSAL_KEYWORDS):
            # Erected where the file puts it: its own x, given explicitly (as `--dorsal-x` does).
            other._fin["dorsal_x"] = self.as_dict()["dorsal_fin"]["x_m"]
        return other._checked("dorsal_")

    def with_ventral(
        self,
        x: Optional[float] = None,
        area: Optional[float] = None,
        angle: Optional[float] = None,
        *,
        span: Optional[float] = None,
        root_chord: Optional[float] = None,
        tip_chord: Optional[float] = None,
        sweep: Optional[float] = None,
        linked: bool = False,
    ) -> "Vehicle":
        """The vehicle with a ventral (anal) fin below the hull (the tuna's pair): a copy of its dorsal fin where it
        has none, changed by the keywords as :meth:`with_fin`'s; ``linked``: its angle and erection follow the
        dorsal fin's (``--ventral-linked``)."""
        other = self._copy()
        other._fin.pop("no_ventral", None)
        given = _as_written("ventral_", fin_changes)(
            {
                "ventral_x": x,
                "ventral_area": area,
                "ventral_angle": angle,
                "ventral_span": span,
                "ventral_root_chord": root_chord,
                "ventral_tip_chord": tip_chord,
                "ventral_sweep": sweep,
                "ventral_linked": linked,
            }
        )
        if not given:
            # A copy of the dorsal fin, erected: its own x, given explicitly.
            given = {"ventral_x": self.as_dict()["dorsal_fin"]["x_m"]}
        other._fin.update(given)
        return other._checked("ventral_")

    def _checked(self, prefix: str) -> "Vehicle":
        """This vehicle once its simulator is made (the fin checked against the vehicle's bounds now, not at its
        first run), an error naming the keyword as ``with_fin``/``with_ventral`` took it (:func:`_as_written`)."""
        _as_written(prefix, lambda: self.simulator())()
        return self

    def without_fin(self) -> "Vehicle":
        """The vehicle with its dorsal fin retracted (``--no-dorsal``); a ventral fin stays as it is."""
        other = self._copy()
        other._fin = {k: v for k, v in self._fin.items() if k in VENTRAL_KEYWORDS + ("ventral_linked", "no_ventral")}
        other._fin["no_dorsal"] = True
        return other

    def without_ventral(self) -> "Vehicle":
        """The vehicle with no ventral fin (``--no-ventral``)."""
        other = self._copy()
        other._fin = {k: v for k, v in self._fin.items() if k not in VENTRAL_KEYWORDS + ("ventral_linked",)}
        other._fin["no_ventral"] = True
        return other

    def with_coefficients(self, **values: float) -> "Vehicle":
        """The vehicle with derived coefficients overridden by name (SI, the keys of :meth:`coefficients`:
        ``Yvv=-150.0``), as a vehicle file's ``[coefficients]`` table does (checked when it is run)."""
        other = self._copy()
        for name, value in values.items():
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ParameterError(f"{name}: expected a number, got {type(value).__name__} {value!r}", name)
        other._coefficients.update({k: float(v) for k, v in values.items()})
        other._base = self._base.with_coefficients({k: float(v) for k, v in values.items()})
        return other

    def simulator(self) -> Any:
        """This vehicle's simulator (made once: the vehicle checked, its models derived): the extension's
        ``Simulator``, shared by every run of this vehicle."""
        if self._simulator is None:
            self._simulator = _dorsal.Simulator(self._base, **self._fin)
        return self._simulator

    def to_toml(self) -> str:
        """The vehicle file (TOML) of this vehicle, with its coefficient overrides; the fin's changes not
        included."""
        return self._base.to_toml()

    def as_dict(self) -> Dict[str, Any]:
        """The vehicle file as a dict (its tables: ``hull``, ``dorsal_fin``, …; the fin's changes not included)."""
        return self._base.as_dict()

    def coefficients(self) -> Dict[str, float]:
        """Every derived hydrodynamic coefficient: the keys and values of ``dorsal coeffs --json`` (SI, angles in
        rad)."""
        return self.simulator().coeffs()

    def __getstate__(self) -> Dict[str, Any]:
        return {"source": self._source, "fin": self._fin, "coefficients": self._coefficients}

    def __setstate__(self, state: Dict[str, Any]) -> None:
        self._source = state["source"]
        self._base = _dorsal.Vehicle.load(self._source)
        if state["coefficients"]:
            self._base = self._base.with_coefficients(state["coefficients"])
        self._fin = dict(state["fin"])
        self._coefficients = dict(state["coefficients"])
        self._simulator = None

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
