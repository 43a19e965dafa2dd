"""The front door: a :class:`Simulator` is a vehicle checked once, its models derived once, that runs any number
of maneuvers and studies. Its methods are the module's functions without the vehicle's keywords::

    sim = dorsal.Simulator("remus100-trakht2019", dorsal_x=0.15)
    for rudder in (5, 10, 15):
        print(sim.turn(rudder).metrics["radius_m"])

A maneuver's keywords, their defaults and their checks are the library's (its catalogue); ``None`` means not
given, so the catalogue's default.
"""

from __future__ import annotations

import numbers
import os
from collections import OrderedDict
from typing import TYPE_CHECKING, Any, Callable, Dict, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np

from . import _dorsal
from ._catalogue import CATALOGUE, function_name, maneuver_function
from .errors import ParameterError
from .run import Run, Table
from .vehicle import DORSAL_KEYWORDS, FIN_KEYWORDS, VENTRAL_KEYWORDS, Vehicle, fin_changes

if TYPE_CHECKING:  # Python 3.11+ has it in typing; editors and type checkers read it from here
    from typing_extensions import Unpack

__all__ = ["RunOptions", "Simulator", "simulator_for"]

VehicleLike = Union[None, str, "os.PathLike[str]", Vehicle]
Current = Union[None, str, Tuple[float, float]]
Range = Union[float, str, Sequence[float]]


class RunOptions(TypedDict, total=False):
    """The run's settings every maneuver takes beside its own keywords.

    ``dof``: 3 or 6; ``depth``: the 6-DOF start depth (m); ``no_autopilot``, ``no_heading_hold``: 6-DOF open loop;
    ``sample_rate``: the time history's rate (Hz, default 50; the metrics do not depend on it); ``current``:
    ``(speed_m_s, direction_deg)`` the water flows toward, clockwise from north, or ``"0.3@90"``.
    """

    dof: int
    depth: float
    no_autopilot: bool
    no_heading_hold: bool
    sample_rate: float
    current: Current


def _complex_eigenvalues(value: Any) -> Any:
    """A stability result with every ``eigenvalues`` list of [re, im] pairs as a complex ndarray."""
    if isinstance(value, dict):
        return {
            k: np.array([complex(re, im) for re, im in v], dtype=complex)
            if k == "eigenvalues" and isinstance(v, list)
            else _complex_eigenvalues(v)
            for k, v in value.items()
        }
    if isinstance(value, list):
        return [_complex_eigenvalues(v) for v in value]
    return value


def _given(**keywords: Any) -> Dict[str, Any]:
    """The keywords that were given (not None)."""
    return {k: v for k, v in keywords.items() if v is not None}


def _semi_axes(value: Any) -> Optional[Tuple[float, float]]:
    """``spheroid``: None or two real numbers (a, b), else a ParameterError naming it."""
    if value is None:
        return None
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ParameterError(f"spheroid {value!r}: expected (a, b), the semi-axes in m", "spheroid")
    a, b = _real("spheroid", value[0]), _real("spheroid", value[1])
    if a is None or b is None:
        raise ParameterError(f"spheroid {value!r}: expected (a, b), the semi-axes in m", "spheroid")
    return (a, b)


def _real(name: str, value: Any) -> Optional[float]:
    """A study's number keyword, checked here: the extension would raise a ``TypeError``, not a ParameterError."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name}: expected a number, got {type(value).__name__} {value!r}", name)
    return float(value)


def _whole(name: str, value: Any, low: int, high: int) -> Optional[int]:
    """A study's whole-number keyword within what the extension converts (``low`` to ``high``), checked here: the
    extension would raise a ``TypeError`` or an ``OverflowError``, not a ParameterError."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ParameterError(f"{name}: expected a whole number, got {type(value).__name__} {value!r}", name)
    if not low <= int(value) <= high:
        raise ParameterError(f"{name} {int(value)}: out of range", name)
    return int(value)


def _text(name: str, value: Any) -> Optional[str]:
    """A study's text keyword (``maneuver``), checked here: the extension would raise a ``TypeError``."""
    if value is not None and not isinstance(value, str):
        raise ParameterError(f"{name}: expected a text, got {type(value).__name__} {value!r}", name)
    return value


class Simulator:
    """A vehicle ready to run: ``vehicle`` (a preset name, a vehicle file's path or a :class:`Vehicle`; default
    the thesis's REMUS 100) with its fins' changes: ``dorsal_x`` (m, positive forward of the CG),
    ``dorsal_area`` (m²), ``dorsal_angle`` (deg) and the planform's ``dorsal_span``, ``dorsal_root_chord``,
    ``dorsal_tip_chord`` (m) and ``dorsal_sweep`` (deg) erect it, ``no_dorsal`` retracts it; the ventral (anal)
    fin's ``ventral_x``, … likewise, ``ventral_linked``, ``no_ventral`` (:data:`dorsal.FIN_KEYWORDS`). Checked
    and its models derived once, here; a bad value raises :class:`dorsal.ParameterError` or
    :class:`dorsal.VehicleError` naming it."""

    def __init__(
        self,
        vehicle: VehicleLike = None,
        *,
        dorsal_x: Optional[float] = None,
        dorsal_area: Optional[float] = None,
        dorsal_angle: Optional[float] = None,
        no_dorsal: bool = False,
        **fins: Any,
    ) -> None:
        base = as_vehicle(vehicle)
        changes = fin_changes(
            {"dorsal_x": dorsal_x, "dorsal_area": dorsal_area, "dorsal_angle": dorsal_angle, "no_dorsal": no_dorsal, **fins}
        )
        if not changes:
            self._fin = dict(base._fin)
            self._sim = base.simulator()
        else:
            # The keywords given change the vehicle's own fin settings: a retraction drops its dorsal geometry, a
            # geometry its retraction (and likewise for the ventral fin).
            kept = dict(base._fin)
            for switch, own in (("no_dorsal", DORSAL_KEYWORDS), ("no_ventral", VENTRAL_KEYWORDS + ("ventral_linked",))):
                if switch in changes:
                    kept = {k: v for k, v in kept.items() if k not in own}
                elif any(k in changes for k in own):
                    kept.pop(switch, None)
            self._fin = {**kept, **changes}
            self._sim = _dorsal.Simulator(base._base, **self._fin)
        self.vehicle_name: str = self._sim.vehicle().name

    def as_dict(self) -> Dict[str, Any]:
        """The vehicle as run (its fin's changes applied), as a vehicle file's tables."""
        return self._sim.vehicle().as_dict()

    def maneuver(self, name: str, **keywords: Any) -> Run:
        """Runs the catalogue's maneuver ``name`` (``turn``, ``zigzag``, ``pullout``, ``spiral``, ``depth-change``,
        ``survey``) with its keywords and the :class:`RunOptions`. A survey's ``fin`` that contradicts this
        simulator's fin keywords (``no_dorsal``, or the fin's geometry) is refused, as ``dorsal survey`` does."""
        retracted = bool(self._fin.get("no_dorsal"))
        erected_by = next((k for k in DORSAL_KEYWORDS if k in self._fin), None)
        return Run._of(self._sim.maneuver(name, keywords, retracted, erected_by))

    if TYPE_CHECKING:
        # The maneuver methods (`turn`, `zigzag`, …) are built from the catalogue below the class.
        def __getattr__(self, name: str) -> Callable[..., Run]: ...

    def coeffs(self) -> Dict[str, Any]:
        """Every derived hydrodynamic coefficient (SI, angles in rad) and ``overridden``: ``dorsal coeffs
        --json``."""
        return self._sim.coeffs()

    def stability(self, speed: Optional[float] = None) -> Dict[str, Any]:
        """The straight run's trim and linear stability at ``speed`` (m/s; default the steady speed): the
        eigenvalues (complex ndarrays, 1/s) and modes, the criteria, the neutral point (m), Nomoto's K and T, the
        linear derivatives (``dorsal stability --json``)."""
        return _complex_eigenvalues(self._sim.stability(_real("speed", speed)))

    def tank(
        self,
        test: str,
        *,
        speed: Optional[float] = None,
        convention: str = "hydrodynamic",
        range: Optional[float] = None,
        points: int = 21,
        amplitude: Optional[float] = None,
        frequency: Optional[float] = None,
        cycles: int = 3,
        drift: Optional[float] = None,
        height: Optional[float] = None,
        period: Optional[float] = None,
        direction: Optional[float] = None,
        depth: Optional[float] = None,
        water_depth: Optional[float] = None,
        spheroid: Optional[Tuple[float, float]] = None,
    ) -> Dict[str, Any]:
        """A captive-model test in the virtual towing tank (``dorsal tank TEST --json``): ``test`` one of
        ``static-drift``, ``static-rudder``, ``static-fin``, ``rotating-arm``, ``static-pitch``,
        ``static-stern-planes``, ``pure-sway``, ``pure-yaw``, ``pure-heave``, ``pure-pitch``; the ``derivatives``
        measured (``value``, ``std_error``, ``model``, ``error_pct``) and ``readings``, a :class:`Table` of the
        dynamometer's channels (``dorsal tank --csv``'s columns) as arrays; ``drift`` (deg) holds the rotating arm at a
        drift angle (its cross terms ``Y_r_abs_v``, ``N_r_abs_v``: the change of Y_r, N_r per \|v\|).

        ``test="waves"`` (``dorsal tank waves``): the vehicle held at ``depth`` (m, default 2) heading north in a
        regular wave of ``height`` (m, 1) and ``period`` (s, 6) toward ``direction`` (deg, 180: head seas), in
        ``water_depth`` (m, default deep water): the amplitudes of its Froude–Krylov and diffraction loads
        (``froude_krylov_heave_n``, ``heave_force_amplitude_n``, ``pitch_moment_amplitude_nm``, …) and the readings
        over three periods; ``spheroid=(a, b)`` (m) holds an exact prolate spheroid with Lamb's added mass instead of
        the vehicle (the reference's check body: ``(0.8077, 0.0959)``). Each test's keywords are refused by the other
        kind, naming them."""
        test = _text("test", test)
        waves = _given(
            height=_real("height", height),
            period=_real("period", period),
            direction=_real("direction", direction),
            depth=_real("depth", depth),
            water_depth=_real("water_depth", water_depth),
            spheroid=_semi_axes(spheroid),
        )
        captive = _given(
            speed=_real("speed", speed),
            convention=_text("convention", convention),
            range=_real("range", range),
            points=_whole("points", points, -(2**63), 2**63 - 1),
            amplitude=_real("amplitude", amplitude),
            frequency=_real("frequency", frequency),
            cycles=_whole("cycles", cycles, -(2**63), 2**63 - 1),
            drift=_real("drift", drift),
        )
        if test == "waves":
            defaults = {"convention": "hydrodynamic", "points": 21, "cycles": 3}
            given = next((k for k, v in captive.items() if defaults.get(k, None) != v), None)
            if given is not None:
                raise ParameterError(f"{given}: not a setting of the waves test (the vehicle is held at rest)", given)
            report, names, rows = self._sim.wave_tank(**waves)
        else:
            if waves:
                given = next(iter(waves))
                raise ParameterError(f"{given}: a setting of the waves test (tank('waves')), not of {test}", given)
            report, names, rows = self._sim.tank(test, **captive)
        report["readings"] = Table({name: np.ascontiguousarray(rows[:, i]) for i, name in enumerate(names)})
        return report

    def trial(
        self,
        input: str,
        amplitude: float,
        *,
        plane: str = "horizontal",
        step: float = 1.0,
        start: float = 5.0,
        duration: float = 300.0,
        sample_rate: float = 20.0,
        dof: Optional[int] = None,
        bits: int = 7,
        switch: Optional[float] = None,
    ) -> Run:
        """Flies a trial that excites the dynamics (``dorsal trial`` then ``dorsal run``): ``input`` ``"3211"``
        (the 3-2-1-1 multistep), ``"prbs"`` or ``"zigzag"`` of ``amplitude`` deg about trim on the rudder
        (``plane="horizontal"``) or the stern planes (``"vertical"``, 6-DOF), unit ``step`` s from ``start`` s, for
        ``duration`` s at ``sample_rate`` Hz; ``bits`` the PRBS's register, ``switch`` the zig-zag's angle. The
        run's table is the record :func:`dorsal.identify` reads."""
        return Run._of(
            self._sim.trial(
                _text("input", input),
                _real("amplitude", amplitude),
                **_given(
                    plane=_text("plane", plane),
                    step=_real("step", step),
                    start=_real("start", start),
                    duration=_real("duration", duration),
                    sample_rate=_real("sample_rate", sample_rate),
                    dof=_whole("dof", dof, 0, 255),
                    bits=_whole("bits", bits, 0, 2**32 - 1),
                    switch=_real("switch", switch),
                ),
            )
        )

    def sensitivity(
        self, maneuver: Optional[str] = None, rudder: Optional[float] = None, step: Optional[float] = None
    ) -> Dict[str, Any]:
        """Which input or coefficient decides a ``maneuver`` (``"turn"``, ``"zigzag"`` or ``"stability"``) at
        ``rudder`` (deg), bare and with the fin: normalised central differences with a ``step`` (%)."""
        return self._sim.sensitivity(
            **_given(maneuver=_text("maneuver", maneuver), rudder=_real("rudder", rudder), step=_real("step", step))
        )

    def uncertainty(
        self,
        samples: int,
        *,
        seed: Optional[int] = None,
        maneuver: Optional[str] = None,
        rudder: Optional[float] = None,
        uncertainty: Union[None, str, "os.PathLike[str]"] = None,
    ) -> Dict[str, Any]:
        """Monte Carlo bands of a ``maneuver``'s metrics and of the fin's gain over ``samples`` paired draws of
        the vehicle file's ``[uncertainty]`` inputs (or those of the file ``uncertainty``), seeded."""
        if uncertainty is not None and not isinstance(uncertainty, (str, os.PathLike)):
            raise ParameterError(f"uncertainty: expected a file's path, got {type(uncertainty).__name__}", "uncertainty")
        path = None if uncertainty is None else os.fspath(uncertainty)
        samples = _whole("samples", samples, -(2**63), 2**63 - 1)
        return self._sim.uncertainty(
            samples,
            **_given(
                seed=_whole("seed", seed, 0, 2**64 - 1),
                maneuver=_text("maneuver", maneuver),
                rudder=_real("rudder", rudder),
                uncertainty=path,
            ),
        )

    def __repr__(self) -> str:
        return f"<dorsal.Simulator of {self.vehicle_name!r}>"


def as_vehicle(vehicle: VehicleLike) -> Vehicle:
    """``vehicle`` as a :class:`Vehicle`: a preset name or a vehicle file's path is read (a file once per version:
    its path, size and modification time)."""
    if vehicle is None:
        vehicle = "remus100-trakht2019"
    if isinstance(vehicle, Vehicle):
        return vehicle
    if not isinstance(vehicle, (str, os.PathLike)):
        raise ParameterError(
            f"vehicle: expected a preset name, a path or a dorsal.Vehicle, got {type(vehicle).__name__}", "vehicle"
        )
    source = os.fspath(vehicle)
    try:
        stat = os.stat(source)
        key: Tuple[Any, ...] = (os.path.abspath(source), stat.st_size, stat.st_mtime_ns)
    except OSError:
        key = (source,)
    found = _VEHICLES.get(key)
    if found is None:
        found = Vehicle(source)
        _remember(_VEHICLES, key, found)
    return found


def simulator_for(vehicle: VehicleLike, options: Dict[str, Any]) -> Simulator:
    """The simulator of ``vehicle`` with the fin's keywords taken from ``options`` (kept across calls: a
    module-level function does not derive the same models twice)."""
    fin = fin_changes({k: options.pop(k) for k in FIN_KEYWORDS if k in options})
    base = as_vehicle(vehicle)
    # Keyed by the Vehicle object, not by its equality (its source's name): a file read again after an edit is a
    # new Vehicle with equal fields, whose models must not be the old file's. The entry keeps the object alive, so
    # its id is not reused while the entry is there.
    key = (id(base), tuple(sorted(fin.items())))
    found = _SIMULATORS.get(key)
    if found is None or found[0] is not base:
        found = (base, Simulator(base, **fin))
        _remember(_SIMULATORS, key, found)
    return found[1]


_CACHE_SIZE = 32
_VEHICLES: "OrderedDict[Any, Vehicle]" = OrderedDict()
_SIMULATORS: "OrderedDict[Any, Tuple[Vehicle, Simulator]]" = OrderedDict()


def _remember(cache: "OrderedDict[Any, Any]", key: Any, value: Any) -> None:
    cache[key] = value
    while len(cache) > _CACHE_SIZE:
        cache.popitem(last=False)


def _run_on(simulator: Simulator, key: str, own: Dict[str, Any], options: Dict[str, Any]) -> Run:
    """Runs maneuver ``key`` on ``simulator`` with its own keywords and the shared ones."""
    return simulator.maneuver(key, **own, **options)


for _entry in CATALOGUE:
    setattr(
        Simulator,
        function_name(_entry["key"]),
        maneuver_function(
            _entry, _run_on, method=True, options="Unpack[RunOptions]", shared="The shared keywords: :class:`RunOptions`."
        ),
    )
del _entry
