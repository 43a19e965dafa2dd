#!/usr/bin/env python3
"""Mutation campaign against the Python package (the installed ``dorsal``), the Python form of
``.ci/mutation-campaign.py``: every keyword of every public function and environment given bad values, and bad
actions to the environments. Every call must either return a result without NaN or inf in it, or raise a
``dorsal.DorsalError`` whose message names the keyword as the caller wrote it (a ``ParameterError``'s ``field``
is that keyword, or a path under it); Python's own refusal of an unknown keyword (a ``TypeError`` naming it) is
accepted where a function has fixed keywords. Any other exception (``TypeError``, ``ZeroDivisionError``, a Rust
panic's ``PanicException``, NumPy's errors), a NaN in a result or a call over 20 s is a failure. The classes:

* maneuver functions (each of the catalogue's, built from it): each of their own keywords, and the shared ones
  (``dof``, ``depth``, ``sample_rate``, ``current``, ``vehicle``, every fin keyword), set to 0, −1, ±1e300, 1e-300,
  ±NaN, ±inf, True, a string, a list, a dict, a complex number; an unknown keyword;
* ``coeffs``, ``stability``, ``sensitivity``, ``uncertainty``, ``sweep``, ``Simulator.tank`` (the wave test's too):
  their keywords alike
  (with range texts for the sweep's: empty, reversed, a step of 0, 10⁷ points, ``1:2:x``);
* ``Vehicle``: a source that is not a preset or a file, ``with_fin``/``with_ventral`` keywords,
  ``with_coefficients`` names and values;
* the Gymnasium environments: every setting alike, and actions that are NaN, inf, of the wrong shape or type.

    python3 .ci/mutation-campaign-python.py [--short N] [--seed S]

``--short N`` runs a seeded random sample of N cases; without it, every case (about 3,000, seconds: CI runs them all).
"""

from __future__ import annotations

import argparse
import math
import random
import re
import signal
import sys
import time
from typing import Any, Callable, Dict, Iterator, List, Optional, Tuple

import numpy as np

import dorsal
from dorsal._catalogue import CATALOGUE, function_name
from dorsal.vehicle import FIN_KEYWORDS

#: The bad values every number keyword is given.
BAD_NUMBERS: List[Any] = [
    0,
    -1,
    1e300,
    -1e300,
    1e-300,
    float("nan"),
    -float("nan"),
    float("inf"),
    -float("inf"),
    True,
    "x",
    [1.0],
    {"a": 1.0},
    1 + 2j,
]

#: Bad currents (speed m/s, direction deg toward), beside the bad numbers.
BAD_CURRENTS: List[Any] = [(float("nan"), 0.0), (10.0, 0.0), (0.3,), (0.3, 1e300), {"speed_m_s": 0.3}, "0.3@90"]

#: Bad seas (`waves`), beside the bad numbers: negative, zero, too steep, too short for the hull, no energy, unknown
#: or repeated keys, a spectrum's key on a regular wave, numbers where a text is wanted.
BAD_WAVES: List[Any] = [
    "height=-1,period=6",
    "height=1,period=0",
    "height=1,period=2",
    "height=0.01,period=0.3",
    "spectrum=pm,hs=0,tp=8",
    "spectrum=jonswap,hs=1,tp=8,gamma=0.5",
    "height=1,period=6,period=7",
    "height=1,period=6,hs=1",
    "height=nan,period=6",
    "height=1e300,period=6",
    "swell=1",
    "height",
    "",
    (1.0, 6.0),
    {"height": 1.0},
]

#: Bad range texts for the sweep's axes.
BAD_RANGES: List[Any] = ["", "30:1:1", "1:30:0", "0:1:0.0000001", "1:2:x", "1,,2", "nan", "1e400"]

#: The longest a case may take (s).
CASE_LIMIT_S = 20

#: Small runs, so that a case that is accepted is quick.
QUICK = {"sample_rate": 2.0}

Case = Tuple[str, str, Callable[[], Any]]


def call(fn: Callable[..., Any], base: Dict[str, Any], keyword: str, value: Any) -> Callable[[], Any]:
    """``fn(**base, keyword=value)``, later."""
    return lambda: fn(**{**base, keyword: value})


def names(message: str, keyword: str) -> bool:
    """Whether ``message`` names ``keyword`` as a word (``x`` is not named by ``dorsal_x``)."""
    return re.search(rf"(?<![A-Za-z0-9_]){re.escape(keyword)}(?![A-Za-z0-9_])", message) is not None


def maneuver_cases() -> Iterator[Case]:
    """Each maneuver function's keywords, its own and the shared ones."""
    required = {"turn": {"rudder": 10.0}, "depth-change": {"to": 20.0}}
    shared = {"dof": [0, 4, 3.5, "6"], "depth": [], "sample_rate": [], "current": BAD_CURRENTS, "waves": BAD_WAVES,
              "vehicle": ["nope", 3]}
    for entry in CATALOGUE:
        name = function_name(entry["key"])
        fn = getattr(dorsal, name)
        base = dict(required.get(entry["key"], {}))
        if entry["key"] in ("turn", "pullout", "zigzag", "depth-change"):
            base.update(QUICK)
        for p in entry["parameters"]:
            values = BAD_NUMBERS if p["kind"] != "choice" else ["nope", 3, ""]
            if p["kind"] == "angles":
                values = BAD_NUMBERS + BAD_RANGES
            for bad in values:
                yield (f"{name}({p['keyword']}={bad!r})", p["keyword"], call(fn, base, p["keyword"], bad))
        for keyword, extra in shared.items():
            for bad in BAD_NUMBERS + extra:
                yield (f"{name}({keyword}={bad!r})", keyword, call(fn, base, keyword, bad))
        for keyword in FIN_KEYWORDS:
            for bad in BAD_NUMBERS:
                if bad is True and (keyword.startswith("no_") or keyword == "ventral_linked"):
                    continue  # the switch's own value
                yield (f"{name}({keyword}={bad!r})", keyword, call(fn, base, keyword, bad))
        yield (f"{name}(bogus=1)", "bogus", call(fn, base, "bogus", 1))


def study_cases() -> Iterator[Case]:
    """The studies and the sweep."""
    for bad in BAD_NUMBERS:
        yield (f"stability(speed={bad!r})", "speed", lambda b=bad: dorsal.stability(speed=b))
        yield (f"uncertainty(samples={bad!r})", "samples", lambda b=bad: dorsal.uncertainty(samples=b))
        yield (f"uncertainty(seed={bad!r})", "seed", lambda b=bad: dorsal.uncertainty(samples=4, seed=b))
        yield (f"sensitivity(rudder={bad!r})", "rudder", lambda b=bad: dorsal.sensitivity(rudder=b))
        yield (f"coeffs(dorsal_x={bad!r})", "dorsal_x", lambda b=bad: dorsal.coeffs(dorsal_x=b))
        yield (f"sweep(rudder={bad!r})", "rudder", lambda b=bad: dorsal.sweep(b))
        yield (f"sweep(dorsal_x={bad!r})", "dorsal_x", lambda b=bad: dorsal.sweep(10.0, dorsal_x=b))
        for keyword in ("speed", "points"):
            yield (
                f"Simulator.tank(static-drift, {keyword}={bad!r})",
                keyword,
                lambda k=keyword, b=bad: dorsal.Simulator().tank("static-drift", **{k: b}),
            )
        for keyword in ("height", "period", "direction", "depth", "water_depth"):
            yield (
                f"Simulator.tank(waves, {keyword}={bad!r})",
                keyword,
                lambda k=keyword, b=bad: dorsal.Simulator().tank("waves", **{k: b}),
            )
    for bad in BAD_RANGES:
        yield (f"sweep(rudder={bad!r})", "rudder", lambda b=bad: dorsal.sweep(b))
        yield (f"sweep(dorsal_angle={bad!r})", "dorsal_angle", lambda b=bad: dorsal.sweep(10.0, dorsal_angle=b))
    for bad in ("nope", 3, ""):
        yield (f"Simulator.tank(test={bad!r})", "test", lambda b=bad: dorsal.Simulator().tank(b))
    yield ("coeffs(bogus=1)", "bogus", lambda: dorsal.coeffs(bogus=1))
    yield ("sweep(10, bogus='1:2:1')", "bogus", lambda: dorsal.sweep(10.0, bogus="1:2:1"))


def vehicle_cases() -> Iterator[Case]:
    """Vehicles: their source, fins and coefficient overrides."""
    for bad in ("nope", "/nonexistent/v.toml", "", 3):
        yield (f"Vehicle({bad!r})", "vehicle", lambda b=bad: dorsal.Vehicle(b).coefficients())
    for method in ("with_fin", "with_ventral"):
        for keyword in ("x", "area", "angle", "span", "root_chord", "tip_chord", "sweep"):
            for bad in BAD_NUMBERS:
                yield (
                    f"Vehicle().{method}({keyword}={bad!r})",
                    keyword,
                    lambda m=method, k=keyword, b=bad: getattr(dorsal.Vehicle(), m)(**{k: b}).coefficients(),
                )
        yield (f"Vehicle().{method}(bogus=1)", "bogus", lambda m=method: getattr(dorsal.Vehicle(), m)(bogus=1))
    for name in ("Xuu", "Nr", "Yvv", "bogus"):
        for bad in BAD_NUMBERS:
            yield (
                f"Vehicle().with_coefficients({name}={bad!r})",
                name,
                lambda n=name, b=bad: dorsal.Vehicle().with_coefficients(**{n: b}).coefficients(),
            )


def environment_cases() -> Iterator[Case]:
    """The Gymnasium environments' settings and actions."""
    try:
        from dorsal import gym as dgym
    except ImportError:
        return
    envs = {
        dgym.HeadingKeeping: ("max_heading_error_deg",),
        dgym.PathFollowing: ("max_cross_track_m", "max_heading_error_deg", "max_current_m_s"),
        dgym.DepthKeeping: ("target_depth_m", "max_depth_error_m"),
    }
    for env, own in envs.items():
        for keyword in ("duration_s", "rate_hz", "effort_weight", "fin") + own:
            for bad in BAD_NUMBERS:
                if keyword == "fin" and bad is True:
                    continue
                yield (f"{env.__name__}({keyword}={bad!r})", keyword, lambda e=env, k=keyword, b=bad: e(**{k: b}))
        yield (f"{env.__name__}(bogus=1)", "bogus", lambda e=env: e(bogus=1))
        for bad in BAD_WAVES + [1.0, None if env is not dgym.DepthKeeping else 3]:
            if bad is None:
                continue
            yield (f"{env.__name__}(waves={bad!r})", "waves", lambda e=env, b=bad: e(waves=b))
        for bad in (np.array([np.nan]), np.array([np.inf]), np.zeros(3), "left", None, [[0.1]], {"a": 1}, 1 + 2j):

            def step(e=env, b=bad):
                instance = e()
                instance.reset(seed=0)
                return instance.step(b)

            yield (f"{env.__name__}.step({bad!r})", "action", step)
    for vector in (dgym.HeadingKeepingVector, dgym.PathFollowingVector, dgym.DepthKeepingVector):
        for bad in (0, -1, 2.5, True, "4", 10**9):
            yield (f"{vector.__name__}({bad!r})", "num_envs", lambda v=vector, b=bad: v(b))


def non_finite(value: Any, path: str = "") -> Optional[str]:
    """The path of a NaN or inf in a result, else None (in a table, NaN is an absent value, the JSON's null: only
    an infinity is reported)."""
    if isinstance(value, dorsal.Run):
        return non_finite(value.metrics, "metrics")
    if isinstance(value, dorsal.Table):
        return next((k for k in value if value[k].dtype.kind == "f" and np.isinf(value[k]).any()), None)
    if isinstance(value, float):
        return None if math.isfinite(value) else path or "the value"
    if isinstance(value, np.ndarray) and value.dtype.kind == "f":
        return None if np.isfinite(value).all() else path or "an array"
    if isinstance(value, dict):
        for k, v in value.items():
            found = non_finite(v, f"{path}.{k}" if path else str(k))
            if found:
                return found
    if isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            found = non_finite(v, f"{path}[{i}]")
            if found:
                return found
    return None


class Timeout(Exception):
    pass


def judge(description: str, keyword: str, call: Callable[[], Any]) -> Optional[str]:
    """Runs one case: None if it held, else what went wrong."""
    signal.alarm(CASE_LIMIT_S)
    try:
        result = call()
    except Timeout:
        return f"took over {CASE_LIMIT_S} s"
    except dorsal.DorsalError as e:
        message = str(e)
        if not message.strip():
            return "an empty message"
        if not names(message, keyword):
            return f"{type(e).__name__} does not name `{keyword}`: {message}"
        field = getattr(e, "field", None) or ""
        # The field is the keyword (or a path under it), or, where two settings conflict, the other one.
        if isinstance(e, dorsal.ParameterError) and not (field.startswith(keyword) or names(message, field)):
            return f"ParameterError's field is {field!r}, not `{keyword}`: {message}"
        return None
    except TypeError as e:
        message = str(e)
        if "unexpected keyword argument" in message and names(message, keyword):
            return None
        return f"TypeError: {message}"
    except BaseException as e:  # noqa: BLE001  (a Rust panic is a BaseException)
        if isinstance(e, KeyboardInterrupt):
            raise
        return f"{type(e).__name__}: {e}"
    finally:
        signal.alarm(0)
    found = non_finite(result)
    if found:
        return f"a non-finite number at {found}"
    return None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--short", type=int, help="a seeded random sample of N cases")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    def alarm(_signum: int, _frame: Any) -> None:
        raise Timeout()

    signal.signal(signal.SIGALRM, alarm)
    cases = [*maneuver_cases(), *study_cases(), *vehicle_cases(), *environment_cases()]
    if args.short is not None:
        cases = random.Random(args.seed).sample(cases, min(args.short, len(cases)))
    started = time.perf_counter()
    failures = []
    for description, keyword, call in cases:
        why = judge(description, keyword, call)
        if why:
            failures.append((description, why))
            print(f"FAIL {description}: {why}", flush=True)
    took = time.perf_counter() - started
    print(f"python mutation campaign: {len(cases)} cases, {len(failures)} failures, {took:.0f} s")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
