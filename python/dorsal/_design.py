"""The fin designer's optimiser (``dorsal design``): the fin variables within bounds that minimise or maximise a
metric of a catalogue maneuver under bounds on others, and a Pareto front against a second objective
(``docs/design.md``)."""

from __future__ import annotations

import numbers
from typing import Any, Dict, Optional, Sequence, Tuple

from .errors import ParameterError
from .simulator import VehicleLike, simulator_for

__all__ = ["design"]


def design(
    maneuver: str = "turn",
    *,
    vary: Dict[str, Tuple[float, float]],
    minimize: Optional[str] = None,
    maximize: Optional[str] = None,
    constraints: Sequence[str] = (),
    budget: int = 200,
    seed: int = 1,
    pair: bool = False,
    pareto: Optional[str] = None,
    vehicle: VehicleLike = None,
    **keywords: Any,
) -> Dict[str, Any]:
    """Designs a fin (``dorsal design --json``): ``vary`` maps fin variables (``dorsal_x``, ``dorsal_angle``,
    ``dorsal_area``, ``dorsal_span``, ``dorsal_root_chord``, ``dorsal_tip_chord``, ``dorsal_sweep`` and the
    ``ventral_*`` ones) to their ``(min, max)``; one of ``minimize`` / ``maximize`` names the metric (one of the
    maneuver's, a variable, ``drag_increase_pct`` or ``steady_speed_m_s``); ``constraints`` are texts
    ``"METRIC<=BOUND"`` / ``"METRIC>=BOUND"``; ``pareto`` ``"min:METRIC"`` or ``"max:METRIC"`` asks for the front
    against a second objective; ``pair`` varies the dorsal fin and a linked ventral copy together. The other
    keywords are the maneuver's parameters (``rudder=15``), ``dof``, ``sample_rate`` and the fin keywords of the
    base vehicle. Returns ``best`` (``variables``, ``metrics``, ``feasible``), ``bare``, ``runs``, ``front`` and
    ``history`` (every run)."""
    if (minimize is None) == (maximize is None):
        raise ParameterError("minimize: give one of minimize and maximize", "minimize")
    metric, goal = (minimize, "min") if minimize is not None else (maximize, "max")
    if not isinstance(vary, dict) or not vary:
        raise ParameterError("vary: expected a dict of variable -> (min, max)", "vary")
    variables = []
    for name, bounds in vary.items():
        if (
            not isinstance(bounds, (tuple, list))
            or len(bounds) != 2
            or any(isinstance(b, bool) or not isinstance(b, numbers.Real) for b in bounds)
        ):
            raise ParameterError(f"vary {name}: expected (min, max), got {bounds!r}", "vary")
        variables.append((str(name).replace("-", "_"), float(bounds[0]), float(bounds[1])))
    second = None
    if pareto is not None:
        goal2, _, metric2 = str(pareto).partition(":")
        if goal2 not in ("min", "max") or not metric2:
            raise ParameterError(f"pareto {pareto!r}: expected 'min:METRIC' or 'max:METRIC'", "pareto")
        second = (goal2, metric2)
    for name, value in (("budget", budget), ("seed", seed)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
            raise ParameterError(f"{name} {value!r}: expected a whole number", name)
    options = dict(keywords)
    simulator = simulator_for(vehicle, options)
    return simulator._sim.design(
        maneuver, options, metric, goal, variables, [str(c) for c in constraints], int(budget), int(seed), bool(pair), second
    )
