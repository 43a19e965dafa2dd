"""dorsal for Python: the REMUS 100 AUV with a retractable, rotatable dorsal fin (Trakht 2019, Prestero 2001).

The package stands on dorsal's library, not on its command line: a :class:`Simulator` checks a vehicle and
derives its models once, then runs any number of maneuvers and studies; each function below is the same on a
simulator kept for its vehicle. Keyword arguments are named as the CLI's flags (``--dorsal-x`` is ``dorsal_x``,
``--from`` is ``from_``); a maneuver returns a :class:`Run` whose ``metrics`` are exactly what ``dorsal … --json``
prints::

    import dorsal
    run = dorsal.zigzag(rudder=10, switch=10)
    run.metrics["overshoot_deg"]        # the CLI's numbers
    run.t, run.table["heading_deg"]     # the time history as NumPy arrays

    sim = dorsal.Simulator(dorsal_x=0.15)   # models derived once
    [sim.turn(r).metrics["radius_m"] for r in (5, 10, 15)]

Units are SI with angles in degrees, as the flags have them. Bad arguments raise a :class:`DorsalError` (a
``ValueError``): :class:`ParameterError`, :class:`VehicleError` or :class:`ManeuverError`, whose ``field`` is the
keyword or the file field to change.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Union

if TYPE_CHECKING:  # Python 3.11+ has it in typing; editors and type checkers read it from here
    from typing_extensions import Unpack

from . import _dorsal
from ._catalogue import CATALOGUE, function_name, maneuver_function
from ._identify import identify
from ._design import design
from ._sweep import SweepPoint, run_points, sweep, sweep_points
from .errors import DorsalError, ManeuverError, ParameterError, VehicleError
from .run import Run, Table
from .simulator import Current, Range, RunOptions, Simulator, VehicleLike, simulator_for
from .vehicle import FIN_KEYWORDS, PRESETS, Vehicle, fin_changes

__all__ = [
    "DorsalError",
    "ManeuverError",
    "ManeuverOptions",
    "PRESETS",
    "ParameterError",
    "Run",
    "RunOptions",
    "Simulator",
    "SweepPoint",
    "Table",
    "Vehicle",
    "VehicleError",
    "coeffs",
    "identify",
    "run",
    "run_points",
    "sensitivity",
    "stability",
    "sweep",
    "design",
    "sweep_points",
    "tank_tests",
    "uncertainty",
]

__version__ = "0.1.0"


class ManeuverOptions(RunOptions, total=False):
    """The keywords every maneuver function takes beside its own: the vehicle's and the run's (:class:`RunOptions`).

    ``vehicle``: a preset name, a vehicle file's path or a :class:`Vehicle`; ``dorsal_x``: the fin's station (m,
    positive forward of the CG), ``dorsal_area`` (m²), ``dorsal_angle`` (deg), ``dorsal_span``,
    ``dorsal_root_chord``, ``dorsal_tip_chord`` (m), ``dorsal_sweep`` (deg): any erects the fin; ``no_dorsal``
    retracts it. The ventral (anal) fin below the hull: the same with ``ventral_``, ``ventral_linked`` (its angle
    and erection follow the dorsal's), ``no_ventral``.
    """

    vehicle: VehicleLike
    dorsal_x: float
    dorsal_area: float
    dorsal_angle: float
    dorsal_span: float
    dorsal_root_chord: float
    dorsal_tip_chord: float
    dorsal_sweep: float
    no_dorsal: bool
    ventral_x: float
    ventral_area: float
    ventral_angle: float
    ventral_span: float
    ventral_root_chord: float
    ventral_tip_chord: float
    ventral_sweep: float
    ventral_linked: bool
    no_ventral: bool


def _maneuver(name: str, own: Dict[str, Any], options: Dict[str, Any]) -> Run:
    """Runs maneuver ``name`` on the kept simulator of the options' vehicle and fin."""
    options = dict(options)
    simulator = simulator_for(options.pop("vehicle", None), options)
    return simulator.maneuver(name, **own, **options)


# The maneuver functions (`turn`, `zigzag`, `pullout`, `spiral`, `depth_change`, `survey`, …), one per maneuver of
# the library's catalogue, with its keywords, defaults and docstring.
for _entry in CATALOGUE:
    globals()[function_name(_entry["key"])] = maneuver_function(
        _entry,
        _maneuver,
        method=False,
        options="Unpack[ManeuverOptions]",
        shared="The shared keywords: :class:`ManeuverOptions` (the vehicle's and the run's).",
    )
    __all__.append(function_name(_entry["key"]))
del _entry


def __getattr__(name: str) -> Any:
    """Type checkers read the maneuver functions, built from the catalogue above, through this."""
    raise AttributeError(f"module 'dorsal' has no attribute {name!r}")


def tank_tests() -> List[Dict[str, Any]]:
    """The towing tank's tests (``dorsal tank TEST``, :meth:`Simulator.tank`): each a dict of ``key``,
    ``description``, ``dynamic`` (a PMM test, else a static sweep) and ``vertical`` (the heave–pitch plane)."""
    return _dorsal.tank_tests()


def coeffs(
    vehicle: VehicleLike = None,
    *,
    dorsal_x: Optional[float] = None,
    dorsal_area: Optional[float] = None,
    dorsal_angle: Optional[float] = None,
    no_dorsal: bool = False,
    **fins: Any,
) -> Dict[str, Any]:
    """Every derived hydrodynamic coefficient (SI, angles in rad) and the fins (``fins``): ``dorsal coeffs --json``.

    ``dorsal_x``: the fin's station (m, positive forward of the CG); ``dorsal_area`` (m²); ``dorsal_angle`` (deg);
    any of them erects the fin; ``no_dorsal`` retracts it; the planform and the ventral fin by the other keywords of
    :class:`ManeuverOptions`.
    """
    fin = fin_changes(dict(dorsal_x=dorsal_x, dorsal_area=dorsal_area, dorsal_angle=dorsal_angle, no_dorsal=no_dorsal, **fins))
    return simulator_for(vehicle, fin).coeffs()


def run(maneuver: Union[str, "os.PathLike[str]", Dict[str, Any]]) -> Run:
    """Runs a maneuver file (``dorsal run``): its path, its TOML text, or a dict of its tables (``docs/maneuvers.md``);
    a scenario file runs its maneuver. A relative vehicle path in a TOML text or dict is read from the current
    directory. The metrics are what ``dorsal run --json`` prints.
    """
    if isinstance(maneuver, dict):
        outcome = _dorsal.run_maneuver(os.getcwd(), table=maneuver)
    elif isinstance(maneuver, os.PathLike) or (isinstance(maneuver, str) and "\n" not in maneuver and "=" not in maneuver):
        outcome = _dorsal.run_file(os.fspath(maneuver))
    elif isinstance(maneuver, str):
        outcome = _dorsal.run_maneuver(os.getcwd(), text=maneuver)
    else:
        raise ParameterError(
            f"maneuver: expected a path, a TOML text or a dict, got {type(maneuver).__name__}", "maneuver"
        )
    return Run._of(outcome)


def _axis(name: str, value: Any) -> List[Any]:
    """One axis of a stability product: None (not given), a number, a list, or ``"START:STOP:STEP"``/``"a,b"``."""
    if value is None:
        return [None]
    if isinstance(value, str):
        return list(_dorsal.parse_range(name, value))
    if isinstance(value, (list, tuple)) or type(value).__name__ == "ndarray":
        if len(value) == 0:
            raise ParameterError(f"{name}: an empty list", name)
        return list(value)
    return [value]


_MAX_POINTS = 100_000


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
    of ``dorsal_x`` (m), ``dorsal_area`` (m²), ``dorsal_angle`` (deg) or ``speed`` (m/s) gives a list, one per point
    (the area varying slowest, then x, the angle, the speed).
    """
    areas, xs, angles, speeds = (
        _axis("dorsal_area", dorsal_area),
        _axis("dorsal_x", dorsal_x),
        _axis("dorsal_angle", dorsal_angle),
        _axis("speed", speed),
    )
    count = len(areas) * len(xs) * len(angles) * len(speeds)
    if count > _MAX_POINTS:
        raise ParameterError(f"the axes ask for {count} points, at most {_MAX_POINTS}", "speed")
    reports = []
    for area in areas:
        for x in xs:
            for angle in angles:
                fin = dict(dorsal_x=x, dorsal_area=area, dorsal_angle=angle, no_dorsal=no_dorsal)
                simulator = simulator_for(vehicle, fin)
                reports += [simulator.stability(s) for s in speeds]
    return reports[0] if len(reports) == 1 else reports


def _study_simulator(vehicle: VehicleLike, fin: Dict[str, Any]) -> Simulator:
    if fin.get("no_dorsal"):
        raise ParameterError(
            "no_dorsal: the study compares the bare vehicle with the fin; give the fin's keywords instead", "no_dorsal"
        )
    return simulator_for(vehicle, fin)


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
    fin = dict(dorsal_x=dorsal_x, dorsal_area=dorsal_area, dorsal_angle=dorsal_angle, no_dorsal=no_dorsal)
    return _study_simulator(vehicle, fin).sensitivity(maneuver, rudder, step)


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
    fin = dict(dorsal_x=dorsal_x, dorsal_area=dorsal_area, dorsal_angle=dorsal_angle, no_dorsal=no_dorsal)
    return _study_simulator(vehicle, fin).uncertainty(
        samples, seed=seed, maneuver=maneuver, rudder=rudder, uncertainty=uncertainty
    )


def _register_environments() -> None:
    """Registers the Gymnasium environments (``dorsal/HeadingKeeping-v0``, ``dorsal/PathFollowing-v0``,
    ``dorsal/DepthKeeping-v0``) when gymnasium is installed."""
    import importlib.util

    if importlib.util.find_spec("gymnasium") is not None:
        from .gym import register

        register()


_register_environments()
