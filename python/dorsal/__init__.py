"""dorsal for Python: the REMUS 100 AUV with a retractable, rotatable dorsal fin (Trakht 2019, Prestero 2001).

Every function is a subcommand of the ``dorsal`` command line, run in process with the GIL released, its keyword
arguments named as the CLI's flags (``--dorsal-x`` is ``dorsal_x``, ``--from`` is ``from_``); a maneuver returns a
:class:`Run` whose ``metrics`` are exactly what ``dorsal … --json`` prints::

    import dorsal
    run = dorsal.zigzag(rudder=10, switch=10)
    run.metrics["overshoot_deg"]        # the CLI's numbers
    run.t, run.table["heading_deg"]     # the time history as NumPy arrays

Units are SI with angles in degrees, as the flags have them. Bad arguments raise :class:`DorsalError` (a
``ValueError``) naming the keyword.
"""

from __future__ import annotations

import json
import os
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Sequence, Tuple, TypedDict, Union

if TYPE_CHECKING:  # Python 3.11+ has it in typing; editors and type checkers read it from here
    from typing_extensions import Unpack

import numpy as np

from . import _dorsal
from ._cli import DorsalError, Inline, call, call_json, flag_args
from .run import Run, Table
from .vehicle import PRESETS, Vehicle, vehicle_args

__all__ = [
    "DorsalError",
    "ManeuverOptions",
    "PRESETS",
    "Run",
    "SweepPoint",
    "Table",
    "Vehicle",
    "coeffs",
    "depth_change",
    "pullout",
    "run",
    "run_points",
    "sensitivity",
    "spiral",
    "stability",
    "survey",
    "sweep",
    "sweep_points",
    "turn",
    "uncertainty",
    "zigzag",
]

__version__ = "0.1.0"

VehicleLike = Union[None, str, "os.PathLike[str]", Vehicle]
Current = Union[None, str, Tuple[float, float]]
Range = Union[float, str, Sequence[float]]



class ManeuverOptions(TypedDict, total=False):
    """The keywords every maneuver takes beside its own, as the subcommands' shared flags.

    ``vehicle``: a preset name, a vehicle file's path or a :class:`Vehicle`; ``dorsal_x``: the fin's centre (m,
    positive forward of the CG), ``dorsal_area`` (m²), ``dorsal_angle`` (deg): any of the three erects the fin;
    ``no_dorsal`` retracts it; ``dof``: 3 or 6; ``depth``: the 6-DOF start depth (m); ``no_autopilot``,
    ``no_heading_hold``: 6-DOF open loop; ``sample_rate``: the time history's rate (Hz, default 50; the metrics do not
    depend on it); ``current``: ``(speed_m_s, direction_deg)`` the water flows toward, clockwise from north, or
    ``"0.3@90"``.
    """

    vehicle: VehicleLike
    dorsal_x: float
    dorsal_area: float
    dorsal_angle: float
    no_dorsal: bool
    dof: int
    depth: float
    no_autopilot: bool
    no_heading_hold: bool
    sample_rate: float
    current: Current


def _current(value: Current) -> Optional[str]:
    """``(speed, direction)`` (m/s, deg toward, clockwise from north) or ``"SPEED@DIR"``."""
    if value is None or isinstance(value, str):
        return value
    try:
        speed, direction = value
    except (TypeError, ValueError):
        raise DorsalError(f"current: expected (speed_m_s, direction_deg) or 'SPEED@DIR', got {value!r}") from None
    from ._cli import _value

    return f"{_value('current', speed)}@{_value('current', direction)}"


def _argv(command: str, kwargs: Dict[str, Any], renames: Optional[Dict[str, str]] = None) -> List[Any]:
    """The command line of ``command`` with ``kwargs`` (a function's locals): the vehicle's flags, then the rest."""
    kwargs = dict(kwargs)
    vehicle = kwargs.pop("vehicle", None)
    if "current" in kwargs:
        kwargs["current"] = _current(kwargs["current"])
    for python, flag in (renames or {}).items():
        if python in kwargs:
            kwargs[flag] = kwargs.pop(python)
    return [command] + vehicle_args(vehicle) + flag_args(kwargs)


def _own(names: Dict[str, Any]) -> Dict[str, Any]:
    """A maneuver function's own keywords (its locals without ``options``)."""
    return {k: v for k, v in names.items() if k != "options"}


def _maneuver(
    command: str, own: Dict[str, Any], options: Dict[str, Any], renames: Optional[Dict[str, str]] = None
) -> Run:
    unknown = sorted(set(options) - set(ManeuverOptions.__annotations__))
    if unknown:
        raise DorsalError(f"{unknown[0]}: unexpected keyword argument of {command.replace('-', '_')}")
    argv = _argv(command, {**own, **options}, renames)
    metrics, runs = call_json(argv)
    return Run._of(argv, metrics, runs)


def coeffs(
    vehicle: VehicleLike = None,
    *,
    dorsal_x: Optional[float] = None,
    dorsal_area: Optional[float] = None,
    dorsal_angle: Optional[float] = None,
    no_dorsal: bool = False,
) -> Dict[str, float]:
    """Every derived hydrodynamic coefficient (SI, angles in rad): ``dorsal coeffs --json``.

    ``dorsal_x``: the fin's centre (m, positive forward of the CG); ``dorsal_area`` (m²); ``dorsal_angle`` (deg);
    any of them erects the fin; ``no_dorsal`` retracts it.
    """
    values, _ = call_json(_argv("coeffs", locals()))
    return values


def turn(
    rudder: float,
    *,
    duration: Optional[float] = None,
    **options: "Unpack[ManeuverOptions]",
) -> Run:
    """A constant-rudder turning circle (``dorsal turn``).

    ``rudder``: the rudder angle after the step at t = 0 (deg, positive turns to starboard); ``duration``: simulated
    time (s, default 65); the shared keywords: :class:`ManeuverOptions`.
    """
    return _maneuver("turn", _own(locals()), options)


def zigzag(
    rudder: Optional[float] = None,
    switch: Optional[float] = None,
    *,
    plane: Optional[str] = None,
    switches: Optional[int] = None,
    duration: Optional[float] = None,
    **options: "Unpack[ManeuverOptions]",
) -> Run:
    """A zig-zag (``dorsal zigzag``): ``rudder`` δ (deg, default 10), switched at ``switch`` ψs of heading change
    (deg, default 10), ``switches`` times (default 4); ``plane`` ``"horizontal"`` or ``"vertical"`` (stern planes,
    pitch; 6-DOF); ``duration`` bounds it (s). Metrics: overshoots (deg), initial turning time, period (s), ….
    The shared keywords: :class:`ManeuverOptions`.
    """
    return _maneuver("zigzag", _own(locals()), options)


def pullout(
    rudder: Optional[float] = None,
    *,
    turn_duration: Optional[float] = None,
    after: Optional[float] = None,
    **options: "Unpack[ManeuverOptions]",
) -> Run:
    """A pull-out (``dorsal pullout``): a turn at ``rudder`` (deg, default 10) for ``turn_duration`` (s, default 60),
    the rudder back to 0 and ``after`` (s, default 60) more; and the same to port. The shared keywords: see
    :func:`turn`.
    """
    return _maneuver("pullout", _own(locals()), options)


def spiral(
    rudder: Optional[Range] = None,
    *,
    hold: Optional[float] = None,
    reverse: bool = False,
    **options: "Unpack[ManeuverOptions]",
) -> Run:
    """Dieudonné's direct spiral (``dorsal spiral``): the rudder angles (deg; a list, or ``"25:-25:5"``), each held
    ``hold`` s (default 60); ``reverse`` adds Bech's reverse spiral. The shared keywords: :class:`ManeuverOptions`.
    """
    return _maneuver("spiral", _own(locals()), options)


def depth_change(
    to: float,
    *,
    from_: Optional[float] = None,
    duration: Optional[float] = None,
    **options: "Unpack[ManeuverOptions]",
) -> Run:
    """A step of the depth autopilot's setpoint from ``from_`` (m, the CLI's ``--from``; default the vehicle
    file's depth) ``to`` (m), simulated ``duration`` s (default 120), 6-DOF (``dorsal depth-change``). The shared
    keywords: :class:`ManeuverOptions`.
    """
    return _maneuver("depth-change", _own(locals()), options, {"from_": "from"})


def survey(
    *,
    lanes: Optional[int] = None,
    spacing: Optional[float] = None,
    length: Optional[float] = None,
    heading: Optional[float] = None,
    guidance: Optional[str] = None,
    fin: Optional[str] = None,
    **options: "Unpack[ManeuverOptions]",
) -> Run:
    """A lawnmower survey (``dorsal survey``): ``lanes`` (default 4) of ``length`` m (100), ``spacing`` m apart
    (20), the first toward ``heading`` (deg, 0 = north), flown by ``guidance`` (``"los"``, ``"ilos"``, ``"alos"``);
    ``fin`` ``"never"``, ``"always"`` or ``"turns"`` (erected in each turn). Metrics: the mission's legs,
    cross-track errors (m), survey time (s), energy (J) and the lanes' overshoot (m). The shared keywords: see
    :func:`turn`.
    """
    return _maneuver("survey", _own(locals()), options)


def run(maneuver: Union[str, "os.PathLike[str]", Dict[str, Any]]) -> Run:
    """Runs a maneuver file (``dorsal run``): its path, its TOML text, or a dict of its tables (``docs/maneuvers.md``);
    a scenario file runs its maneuver. A relative vehicle path in a TOML text or dict is read from the current
    directory.
    """
    if isinstance(maneuver, dict):
        try:
            text = _dorsal.toml_from_json(json.dumps(maneuver))
        except (TypeError, ValueError) as e:
            raise DorsalError(f"maneuver: {e}") from None
        source: Any = Inline(_dorsal.resolve_vehicle_path(text, os.getcwd()), "maneuver")
    elif isinstance(maneuver, os.PathLike) or (isinstance(maneuver, str) and "\n" not in maneuver and "=" not in maneuver):
        source = os.fspath(maneuver)
    elif isinstance(maneuver, str):
        source = Inline(_dorsal.resolve_vehicle_path(maneuver, os.getcwd()), "maneuver")
    else:
        raise DorsalError(f"maneuver: expected a path, a TOML text or a dict, got {type(maneuver).__name__}")
    argv = ["run", source]
    metrics, runs = call_json(argv)
    return Run._of(argv, metrics, runs)


def _complex_eigenvalues(value: Any) -> Any:
    """The CLI's JSON with every ``eigenvalues`` list of [re, im] pairs as a complex ndarray."""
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


def stability(
    vehicle: VehicleLike = None,
    *,
    dorsal_x: Optional[Range] = None,
    dorsal_area: Optional[Range] = None,
    dorsal_angle: Optional[Range] = None,
    no_dorsal: bool = False,
    speed: Optional[Range] = None,
) -> Any:
    """Straight-line stability (``dorsal stability --json``): the trim, the linear derivatives, the eigenvalues
    (complex ndarrays, 1/s) and modes, the criterion C′, the neutral point (m), Nomoto's K (1/s) and T (s). A range
    of ``dorsal_x`` (m), ``dorsal_area`` (m²), ``dorsal_angle`` (deg) or ``speed`` (m/s) gives a list, one per point.
    """
    values, _ = call_json(_argv("stability", locals()))
    return _complex_eigenvalues(values)


def sensitivity(
    vehicle: VehicleLike = None,
    *,
    maneuver: Optional[str] = None,
    rudder: Optional[float] = None,
    step: Optional[float] = None,
    dorsal_x: Optional[float] = None,
    dorsal_area: Optional[float] = None,
    dorsal_angle: Optional[float] = None,
    no_dorsal: bool = False,
) -> Dict[str, Any]:
    """Which input or coefficient decides a ``maneuver`` (``"turn"``, ``"zigzag"`` or ``"stability"``) at
    ``rudder`` (deg), bare and with the fin: normalised central differences with a ``step`` (%), as ``dorsal
    sensitivity --json``.
    """
    values, _ = call_json(_argv("sensitivity", locals()))
    return values


def uncertainty(
    samples: int,
    vehicle: VehicleLike = None,
    *,
    seed: Optional[int] = None,
    maneuver: Optional[str] = None,
    rudder: Optional[float] = None,
    uncertainty: Union[None, str, "os.PathLike[str]"] = None,
    dorsal_x: Optional[float] = None,
    dorsal_area: Optional[float] = None,
    dorsal_angle: Optional[float] = None,
    no_dorsal: bool = False,
) -> Dict[str, Any]:
    """Monte Carlo bands of a ``maneuver``'s metrics and of the fin's gain over ``samples`` paired draws of the
    vehicle file's ``[uncertainty]`` inputs (or those of the file ``uncertainty``), seeded (``dorsal uncertainty
    --json``).
    """
    values, _ = call_json(_argv("uncertainty", locals()))
    return values


_SWEEP_AXES = (
    "dorsal_angle",
    "dorsal_x",
    "dorsal_area",
    "dorsal_area_ratio",
    "rudder_area_ratio",
    "no_dorsal",
    "vehicle",
    "dof",
    "duration",
    "sample_rate",
    "maneuver",
    "switch",
    "switches",
    "turn_duration",
    "after",
    "current",
    "spacing",
    "length",
)


def _sweep_argv(kwargs: Dict[str, Any]) -> List[Any]:
    unknown = sorted(set(kwargs) - set(_SWEEP_AXES) - {"rudder"})
    if unknown:
        raise DorsalError(f"{unknown[0]}: unexpected keyword argument of sweep")
    return _argv("sweep", kwargs)


def sweep(rudder: Range, **axes: Any) -> Table:
    """A sweep (``dorsal sweep``) over the product of its axes, on all cores: ``rudder`` (deg) and any of
    ``dorsal_angle`` (deg), ``dorsal_x`` (m), ``dorsal_area`` (m²), ``dorsal_area_ratio``, ``rudder_area_ratio``,
    ``duration`` (s), ``switch`` (deg), ``switches``, ``turn_duration``, ``after`` (s), ``spacing``, ``length`` (m),
    each a number, a list or ``"START:STOP:STEP"``; ``current`` ``"SPEED@DIR"`` (either a range); ``maneuver``
    (``"turn"``, ``"zigzag"``, ``"pullout"``, ``"survey"``), ``vehicle``, ``dof``, ``sample_rate``. Returns the CSV as a
    :class:`Table`, one row per point.
    """
    out = call(_sweep_argv(dict(axes, rudder=rudder)))
    return Table(_dorsal.csv_table(out["stdout"]))


class SweepPoint:
    """One point of a sweep: its sweep's keywords and its index (rudder angle varying fastest). Points pickle, so
    that shards of a sweep can run elsewhere (:func:`run_points`, :mod:`dorsal.dask`)."""

    __slots__ = ("sweep", "index")

    def __init__(self, sweep: Tuple[Tuple[str, Any], ...], index: int) -> None:
        self.sweep = sweep
        self.index = index

    def __getstate__(self) -> Tuple[Any, int]:
        return (self.sweep, self.index)

    def __setstate__(self, state: Tuple[Any, int]) -> None:
        self.sweep, self.index = state

    def __repr__(self) -> str:
        return f"SweepPoint({dict(self.sweep)!r}, {self.index})"


def _frozen(value: Any) -> Any:
    if isinstance(value, (list, np.ndarray)):
        return tuple(value)
    return value


def sweep_points(rudder: Range, **axes: Any) -> List[SweepPoint]:
    """The points of ``sweep(rudder, **axes)``, in its row order, without running them."""
    kwargs = dict(axes, rudder=rudder)
    count = _count(_sweep_argv(kwargs))
    frozen = tuple(sorted((k, _frozen(v)) for k, v in kwargs.items()))
    return [SweepPoint(frozen, i) for i in range(count)]


def _count(argv: List[Any]) -> int:
    """The number of points of a sweep's command line."""
    return int(call(argv + ["--count"])["stdout"].strip())


def run_points(points: Sequence[SweepPoint]) -> Table:
    """Runs ``points`` (of one or more sweeps) and returns their rows in the order given: the same rows as the
    whole sweep's."""
    tables: List[Table] = []
    i = 0
    while i < len(points):
        start = points[i]
        j = i + 1
        while j < len(points) and points[j].sweep == start.sweep and points[j].index == points[j - 1].index + 1:
            j += 1
        kwargs = {k: (list(v) if isinstance(v, tuple) else v) for k, v in start.sweep}
        out = call(_sweep_argv(kwargs) + ["--points", f"{start.index}:{points[j - 1].index + 1}"])
        tables.append(Table(_dorsal.csv_table(out["stdout"])))
        i = j
    return Table.concat(tables)


def _register_environments() -> None:
    """Registers the Gymnasium environments (``dorsal/HeadingKeeping-v0``, ``dorsal/DepthKeeping-v0``) when
    gymnasium is installed."""
    import importlib.util

    if importlib.util.find_spec("gymnasium") is not None:
        from .gym import register

        register()


_register_environments()
