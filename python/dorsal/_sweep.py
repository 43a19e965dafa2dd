"""Sweeps: a standard maneuver run over the product of its axes, in parallel, by the library's sweep
(``dorsal sweep``'s): its rows come back as a :class:`Table` at full precision (the CSV rounds the metrics), and
its errors name the keywords."""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _dorsal
from .errors import ParameterError
from .run import Table
from .simulator import as_vehicle

__all__ = ["SweepPoint", "run_points", "sweep", "sweep_points"]


def _request(kwargs: Dict[str, Any]) -> Tuple[Any, Dict[str, Any]]:
    """The library's vehicle and the sweep's keywords: the ``vehicle`` (a preset, a path or a :class:`Vehicle`)
    read once, its fin's changes as single-valued axes (an axis of the same name given too is refused)."""
    keywords = dict(kwargs)
    vehicle = as_vehicle(keywords.pop("vehicle", None))
    for name, value in vehicle._fin.items():
        if keywords.get(name) is not None:
            raise ParameterError(f"{name}: given both as an axis and by the vehicle's fin", name)
        keywords[name] = value
    return vehicle._base, {k: (list(v) if isinstance(v, np.ndarray) else v) for k, v in keywords.items()}


def _run(kwargs: Dict[str, Any], points: Optional[Tuple[int, int]] = None) -> Table:
    base, keywords = _request(kwargs)
    return Table(_dorsal.sweep(base, keywords, points))


def sweep(rudder: Any, **axes: Any) -> Table:
    """A sweep (``dorsal sweep``) over the product of its axes, on all cores: ``rudder`` (deg) and any of
    ``dorsal_angle`` (deg), ``dorsal_x`` (m), ``dorsal_area`` (m²), ``dorsal_area_ratio``, ``rudder_area_ratio``,
    the planforms and the ventral fin (``dorsal_span``, ``dorsal_root_chord``, ``dorsal_tip_chord`` (m),
    ``dorsal_sweep`` (deg), ``ventral_x``, ``ventral_angle``, ``ventral_area``, ``ventral_span``,
    ``ventral_root_chord``, ``ventral_tip_chord``, ``ventral_sweep``: columns ``dorsal_span_m``, … where given),
    ``duration`` (s), ``switch`` (deg), ``switches``, ``turn_duration``, ``after`` (s), ``spacing``, ``length`` (m),
    each a number, a list or ``"START:STOP:STEP"``; ``current`` ``"SPEED@DIR"`` (either a range) or ``(speed,
    direction)``; ``maneuver`` (``"turn"``, ``"zigzag"``, ``"pullout"``, ``"survey"``), ``vehicle``, ``no_dorsal``,
    ``dof``, ``sample_rate``. Returns the CSV's columns as a :class:`Table`, one row per point, at full
    precision."""
    return _run(dict(axes, rudder=rudder))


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
    base, keywords = _request(kwargs)
    count = _dorsal.sweep_count(base, keywords)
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
        tables.append(_run(kwargs, (start.index, points[j - 1].index + 1)))
        i = j
    return Table.concat(tables)
