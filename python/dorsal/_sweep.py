"""Sweeps: the one part of the package that still runs the command line in process (``dorsal sweep``, whose
per-point loop has not moved into the library yet). Keyword arguments become its flags (``dorsal_x`` is
``--dorsal-x``), its CSV comes back as a :class:`Table`, and its messages name the keywords."""

from __future__ import annotations

import math
import numbers
import os
import re
import tempfile
from typing import Any, Dict, List, Sequence, Tuple

import numpy as np

from . import _dorsal
from .errors import DorsalError, ParameterError
from .run import Table
from .vehicle import Vehicle

__all__ = ["SweepPoint", "run_points", "sweep", "sweep_points"]

_AXES = (
    "rudder",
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


def _number(name: str, value: Any) -> str:
    """A number as the CLI reads it: ints as they are, floats by their shortest round-trip form."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name}: expected a number, got {type(value).__name__} {value!r}", name)
    if isinstance(value, numbers.Integral):
        return str(int(value))
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(f"{name} {v}: not a finite number", name)
    return repr(v)


def _value(name: str, value: Any) -> str:
    """A flag's value: a number, a text as given, a list or tuple as a comma list (an axis)."""
    if isinstance(value, str):
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        items = list(value)
        if not items:
            raise ParameterError(f"{name}: an empty list", name)
        return ",".join(_number(name, v) for v in items)
    return _number(name, value)


_FLAG = re.compile(r"(?<![\w-])--([a-z][a-z0-9]*(?:-[a-z0-9]+)*)")


def _argv(kwargs: Dict[str, Any], vehicle_file: str) -> List[str]:
    """The sweep's command line: ``True`` gives the bare flag, ``False`` and ``None`` nothing; a current as
    ``SPEED@DIR``; the vehicle as ``vehicle_file`` where it is a :class:`Vehicle`."""
    unknown = sorted(set(kwargs) - set(_AXES))
    if unknown:
        raise ParameterError(f"{unknown[0]}: unexpected keyword argument of sweep", unknown[0])
    argv = ["sweep"]
    for name, value in kwargs.items():
        if value is None or value is False:
            continue
        flag = "--" + name.replace("_", "-")
        if isinstance(value, Vehicle):
            argv += [flag, vehicle_file or value._source]
            argv += [a for k, v in value._fin.items() for a in (["--" + k.replace("_", "-")] + ([] if v is True else [_value(k, v)]))]
        elif value is True:
            argv.append(flag)
        elif name == "current" and isinstance(value, tuple) and len(value) == 2:
            argv += [flag, f"{_value(name, value[0])}@{_value(name, value[1])}"]
        else:
            argv += [flag, _value(name, value)]
    return argv


def _call(kwargs: Dict[str, Any], extra: Sequence[str] = ()) -> str:
    """Runs the sweep of ``kwargs`` (plus ``extra`` flags) in process: what it prints. A :class:`Vehicle` with
    coefficient overrides travels as a temporary vehicle file, named in messages as the Vehicle's."""
    vehicle = kwargs.get("vehicle")
    path = None
    try:
        if isinstance(vehicle, Vehicle) and vehicle._coefficients:
            fd, path = tempfile.mkstemp(prefix="dorsal-", suffix=".toml")
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(vehicle.to_toml())
        argv = _argv(kwargs, path or "") + list(extra)
        try:
            return _dorsal.sweep_text(argv)
        except DorsalError as e:
            message = str(e).replace(path, "(the Vehicle's file)") if path else str(e)
            message = message.replace("unexpected argument", "unexpected keyword argument")
            raise DorsalError(_FLAG.sub(lambda m: m.group(1).replace("-", "_"), message)) from None
    finally:
        if path:
            try:
                os.unlink(path)
            except OSError:
                pass


def sweep(rudder: Any, **axes: Any) -> Table:
    """A sweep (``dorsal sweep``) over the product of its axes, on all cores: ``rudder`` (deg) and any of
    ``dorsal_angle`` (deg), ``dorsal_x`` (m), ``dorsal_area`` (m²), ``dorsal_area_ratio``, ``rudder_area_ratio``,
    ``duration`` (s), ``switch`` (deg), ``switches``, ``turn_duration``, ``after`` (s), ``spacing``, ``length`` (m),
    each a number, a list or ``"START:STOP:STEP"``; ``current`` ``"SPEED@DIR"`` (either a range); ``maneuver``
    (``"turn"``, ``"zigzag"``, ``"pullout"``, ``"survey"``), ``vehicle``, ``dof``, ``sample_rate``. Returns the CSV as a
    :class:`Table`, one row per point."""
    return Table(_dorsal.csv_table(_call(dict(axes, rudder=rudder))))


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


def sweep_points(rudder: Any, **axes: Any) -> List[SweepPoint]:
    """The points of ``sweep(rudder, **axes)``, in its row order, without running them."""
    kwargs = dict(axes, rudder=rudder)
    count = int(_call(kwargs, ["--count"]).strip())
    frozen = tuple(sorted((k, _frozen(v)) for k, v in kwargs.items()))
    return [SweepPoint(frozen, i) for i in range(count)]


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
        kwargs = {k: (list(v) if isinstance(v, tuple) and k != "current" else v) for k, v in start.sweep}
        text = _call(kwargs, ["--points", f"{start.index}:{points[j - 1].index + 1}"])
        tables.append(Table(_dorsal.csv_table(text)))
        i = j
    return Table.concat(tables)
