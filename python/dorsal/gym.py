"""Gymnasium environments (``pip install dorsal[gym]``), registered as ``dorsal/HeadingKeeping-v0``,
``dorsal/PathFollowing-v0`` and ``dorsal/DepthKeeping-v0`` when the package is imported with gymnasium installed.

All are built on the resumable engine (``dorsal.ControlledRun`` in Rust): a step gives the commands from now on
and advances the run by one control interval; nothing is run again. :class:`HeadingKeepingVector`,
:class:`PathFollowingVector` and :class:`DepthKeepingVector` step N vehicles together in Rust, in parallel.

- **HeadingKeeping** (3-DOF): hold heading 0 from a random initial error (``max_heading_error_deg``, ±30°) in
  still water (a uniform current would change nothing: the motion through the water, which is all this task
  observes and rewards, is the same in any uniform current; path following is where a current matters).
  Observation: heading error ψ (rad, wrapped to ±π), yaw rate r (rad/s), sway v and surge u through the water
  (m/s), the rudder's angle (rad) [and the dorsal fin's, with ``fin=True``]. Action: the rudder command in [−1, 1]
  of its limit [and the fin's angle in [−1, 1] of its limit]. Reward: −ψ² − 0.01·|a|² per step.
- **PathFollowing** (3-DOF): follow a straight leg north (path angle 0) that passes a random distance east of the
  start (``max_cross_track_m``, ±10 m), from a random heading (±30°), in a random uniform current (speed up to
  ``max_current_m_s``, 0.5 m/s, toward any direction). Observation: the cross-track error y_e (m, positive to
  starboard of the path, Fossen 2021 eq. 12.55), the course over ground χ = atan2(ẏ, ẋ) and the heading ψ relative
  to the path (rad, wrapped to ±π: their difference is the crab angle, by which a policy sees the current), yaw
  rate r (rad/s), sway v and surge u through the water (m/s), the rudder's angle (rad) [and the fin's]. Action as
  HeadingKeeping's. Reward: −(y_e / 10 m)² − 0.01·|a|² per step. To hold the path in a current across it the
  vehicle must crab by asin(V_c⊥/U) into it: the current changes the best action.
- **DepthKeeping** (6-DOF, the heading held by its autopilot): hold ``target_depth_m`` (10 m) from a random start
  (``max_depth_error_m``, ±3 m), in calm water or in ``waves`` (a sea state as the command line's ``--waves``:
  ``"height=1,period=8,direction=180"``, or ``"spectrum=jonswap,hs=1,tp=8"``, a new realisation every episode unless
  it gives its ``seed``; docs/waves.md). Observation: depth error z − z_d (m), pitch θ (rad), pitch rate q (rad/s), heave w
  and surge u (m/s), the stern planes' angle (rad). Action: the stern-plane command in [−1, 1] of its limit.
  Reward: −(z − z_d)² − 0.01·a² (m²).

Common settings: ``vehicle`` (a preset, a file or a :class:`dorsal.Vehicle`), ``fin`` (erect a dorsal fin, at
x = 0.15 m unless the vehicle has one, and act on its angle), ``duration_s`` (60 s), ``rate_hz`` (10 Hz) and
``effort_weight`` (0.01). Episodes last 60 s at 10 Hz (600 steps, then truncated); a broach or the seabed
terminates one. Deterministic per seed; ``reset``'s ``info["start"]`` is the start drawn (``heading_deg``,
``current`` as (speed m/s, direction deg) or None, path following's ``path_east_m``), so that another controller
can be flown from the same start. Every setting is checked with the command line's bounds (a current at most
3 m/s, a rate at most 1000 Hz, a duration at most 7200 s), a setting the task does not have is refused, and an
action that is not finite numbers of the action space's shape is refused: all raise :class:`dorsal.ParameterError`
naming the keyword or ``action``.
"""

from __future__ import annotations

import math
import numbers
from typing import Any, Dict, NamedTuple, Optional, Tuple

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import _dorsal
from .errors import ParameterError
from .vehicle import DORSAL_KEYWORDS, PRESETS, Vehicle

__all__ = [
    "HeadingKeeping",
    "DepthKeeping",
    "PathFollowing",
    "HeadingKeepingVector",
    "DepthKeepingVector",
    "PathFollowingVector",
    "register",
]

_COLUMN = {name: i for i, name in enumerate(_dorsal.Stepper.columns)}
_TIME = _COLUMN["time_s"]


# The settings' bounds, the command line's where it has them: a run lasts at most 7200 s and samples at most 1000 Hz,
# a current is at most 3 m/s, a depth at most 11,000 m.
MAX_DURATION_S = 7200.0
MAX_RATE_HZ = 1000.0
MAX_CURRENT_M_S = 3.0
MAX_DEPTH_M = 11_000.0
MAX_ENVS = 65_536


def _setting(name: str, value: Any, low: float, high: float, *, low_open: bool = False, note: str = "") -> float:
    """A number setting within [low, high] (or (low, high] with ``low_open``), else a ParameterError naming it (and
    ``note``: where the bound comes from)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{name}: expected a number, got {type(value).__name__} {value!r}", name)
    v = float(value)
    inside = (low < v if low_open else low <= v) and v <= high
    if not (math.isfinite(v) and inside):
        bracket = "(" if low_open else "["
        raise ParameterError(f"{name} {value!r}: allowed {bracket}{low:g}, {high:g}]{note}", name)
    return v


def _horizontal_motion(rows: np.ndarray, fin: bool) -> list:
    """The horizontal tasks' motion columns: r, v and u through the water, the rudder's angle [and the fin's]."""
    names = ["r_rad_s", "v_m_s", "u_m_s", "rudder_rad"] + (["dorsal_rad"] if fin else [])
    return [rows[:, _COLUMN[n]] for n in names]


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


# Path following's reference error: the reward is −(y_e / PATH_ERROR_SCALE_M)², the start's offset scale (m).
PATH_ERROR_SCALE_M = 10.0


class _Bound(NamedTuple):
    """A task setting's default and bounds: [low, high], or (low, high] with ``low_open``; a ``high`` given as a
    keyword is that (earlier) setting's value."""

    default: float
    low: float
    high: Any
    low_open: bool = False


class _Task:
    """What differs between the tasks: their own settings, the engine's setup, the observation and the error the
    reward squares. ``SETTINGS`` maps each setting's keyword to its bounds."""

    dof = 3
    surface = "rudder"
    SETTINGS: Dict[str, _Bound] = {}

    def __init__(self, env: "_Core", num_envs: int, settings: Dict[str, Any]) -> None:
        self.env = env
        for name in settings:
            if name not in self.SETTINGS:
                own = ", ".join(sorted(self.SETTINGS)) or "none"
                raise ParameterError(
                    f"{name}: not a setting of this environment (its own: {own}; and vehicle, fin, duration_s, "
                    "rate_hz, effort_weight)",
                    name,
                )
        for name, b in self.SETTINGS.items():
            high = getattr(self, b.high) if isinstance(b.high, str) else b.high
            bound = f" (at most {b.high})" if isinstance(b.high, str) else ""
            value = settings.get(name, b.default)
            setattr(self, name, _setting(name, value, b.low, high, low_open=b.low_open, note=bound))

    def initial(self, i: int, rng: np.random.Generator) -> Dict[str, Any]:
        """Vehicle ``i``'s start drawn from ``rng``: the keywords of the stepper's reset."""
        raise NotImplementedError

    def described(self, i: int) -> Dict[str, Any]:
        """What else vehicle ``i``'s start holds, for the reset's ``info``."""
        return {}

    def observation(self, rows: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def error(self, rows: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class _Heading(_Task):
    dof = 3
    surface = "rudder"
    SETTINGS = {"max_heading_error_deg": _Bound(30.0, 0.0, 180.0)}

    def initial(self, i: int, rng: np.random.Generator) -> Dict[str, Any]:
        heading = rng.uniform(-self.max_heading_error_deg, self.max_heading_error_deg)
        return {"heading_deg": float(heading)}

    def observation(self, rows: np.ndarray) -> np.ndarray:
        return np.stack([_wrap(rows[:, _COLUMN["heading_rad"]])] + _horizontal_motion(rows, self.env.fin), axis=1)

    def error(self, rows: np.ndarray) -> np.ndarray:
        return _wrap(rows[:, _COLUMN["heading_rad"]])


class _Path(_Task):
    """A leg north (path angle 0) at a random east offset from the start, in a random uniform current. The
    cross-track error y_e = y − y_path is positive to starboard of the path (Fossen 2021 eq. 12.55 with π_h = 0)."""

    dof = 3
    surface = "rudder"
    SETTINGS = {
        "max_cross_track_m": _Bound(10.0, 0.0, 100.0),
        "max_heading_error_deg": _Bound(30.0, 0.0, 180.0),
        "max_current_m_s": _Bound(0.5, 0.0, MAX_CURRENT_M_S),
    }

    def __init__(self, env: "_Core", num_envs: int, settings: Dict[str, Any]) -> None:
        super().__init__(env, num_envs, settings)
        self.path_east_m = np.zeros(num_envs)

    def initial(self, i: int, rng: np.random.Generator) -> Dict[str, Any]:
        self.path_east_m[i] = rng.uniform(-self.max_cross_track_m, self.max_cross_track_m)
        heading = rng.uniform(-self.max_heading_error_deg, self.max_heading_error_deg)
        current = None
        if self.max_current_m_s > 0:
            current = (float(rng.uniform(0.0, self.max_current_m_s)), float(rng.uniform(0.0, 360.0)))
        return {"heading_deg": float(heading), "current": current}

    def described(self, i: int) -> Dict[str, Any]:
        return {"path_east_m": float(self.path_east_m[i])}

    def observation(self, rows: np.ndarray) -> np.ndarray:
        c = _COLUMN
        course = np.arctan2(rows[:, c["track_east_m_s"]], rows[:, c["track_north_m_s"]])
        columns = [rows[:, c["y_m"]] - self.path_east_m, course, _wrap(rows[:, c["heading_rad"]])]
        return np.stack(columns + _horizontal_motion(rows, self.env.fin), axis=1)

    def error(self, rows: np.ndarray) -> np.ndarray:
        return (rows[:, _COLUMN["y_m"]] - self.path_east_m) / PATH_ERROR_SCALE_M


class _Depth(_Task):
    dof = 6
    surface = "stern_plane"
    SETTINGS = {
        "target_depth_m": _Bound(10.0, 0.0, MAX_DEPTH_M, low_open=True),
        "max_depth_error_m": _Bound(3.0, 0.0, "target_depth_m"),
    }

    def __init__(self, env: "_Core", num_envs: int, settings: Dict[str, Any]) -> None:
        settings = dict(settings)
        self.waves = settings.pop("waves", None)
        if self.waves is not None:
            if not isinstance(self.waves, str):
                raise ParameterError(
                    f"waves: expected a text 'height=H,period=T[,direction=DEG]' or 'spectrum=jonswap|pm,hs=H,tp=T[,…]', "
                    f"got {type(self.waves).__name__} {self.waves!r}",
                    "waves",
                )
            _dorsal.check_waves(self.waves)
        super().__init__(env, num_envs, settings)

    def initial(self, i: int, rng: np.random.Generator) -> Dict[str, Any]:
        depth = self.target_depth_m + rng.uniform(-self.max_depth_error_m, self.max_depth_error_m)
        start = {"heading_deg": 0.0, "depth_m": float(depth), "heading_hold": True}
        if self.waves is not None:
            # An irregular sea without its own seed is a new realisation every episode, drawn from the episode's rng.
            irregular = "spectrum=" in self.waves and "seed=" not in self.waves
            start["waves"] = self.waves + (f",seed={int(rng.integers(2**31))}" if irregular else "")
        return start

    def observation(self, rows: np.ndarray) -> np.ndarray:
        c = _COLUMN
        return np.stack(
            [
                rows[:, c["z_m"]] - self.target_depth_m,
                rows[:, c["pitch_rad"]],
                rows[:, c["q_rad_s"]],
                rows[:, c["w_m_s"]],
                rows[:, c["u_m_s"]],
                rows[:, c["stern_plane_rad"]],
            ],
            axis=1,
        )

    def error(self, rows: np.ndarray) -> np.ndarray:
        return rows[:, _COLUMN["z_m"]] - self.target_depth_m


class _Core:
    """N vehicles of one task, stepped together by the extension."""

    def __init__(
        self,
        task: type,
        num_envs: int,
        vehicle: Any = None,
        fin: bool = False,
        duration_s: float = 60.0,
        rate_hz: float = 10.0,
        effort_weight: float = 0.01,
        **settings: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, numbers.Integral) or not 1 <= num_envs <= MAX_ENVS:
            raise ParameterError(f"num_envs {num_envs!r}: a whole number in [1, {MAX_ENVS}]", "num_envs")
        if not isinstance(fin, bool):
            raise ParameterError(f"fin: expected True or False, got {type(fin).__name__} {fin!r}", "fin")
        self.fin = fin
        self.duration_s = _setting("duration_s", duration_s, 0.0, MAX_DURATION_S, low_open=True)
        rate_hz = _setting("rate_hz", rate_hz, 0.0, MAX_RATE_HZ, low_open=True)
        self.dt_s = 1.0 / rate_hz
        if self.dt_s > self.duration_s:
            raise ParameterError(
                f"rate_hz {rate_hz:g}: one step ({self.dt_s:g} s) is longer than duration_s {self.duration_s:g}",
                "rate_hz",
            )
        self.effort_weight = _setting("effort_weight", effort_weight, 0.0, 1e6)
        self.task: _Task = task(self, num_envs, settings)
        v = vehicle if isinstance(vehicle, Vehicle) else Vehicle(vehicle or PRESETS[0])
        if fin and not any(k in v._fin for k in DORSAL_KEYWORDS):
            v = v.with_fin(x=0.15)
        limits = v.as_dict()["limits"]
        self.max_rudder_rad = math.radians(limits["max_rudder_deg"])
        self.max_dorsal_rad = math.radians(limits["max_dorsal_angle_deg"])
        self.stepper = _dorsal.Stepper(v.simulator(), num_envs, self.task.dof, rate_hz)
        self.rows = np.zeros((num_envs, len(_COLUMN)))

    def action_dim(self) -> int:
        """The rudder's tasks take the fin's angle too with ``fin=True``; depth keeping the stern planes alone."""
        return 2 if self.fin and self.task.surface == "rudder" else 1

    def observation_space(self) -> spaces.Box:
        """Bounds no run reaches: rates ±5 rad/s, velocities through the water ±5 m/s (the vehicle cruises at
        1.4 m/s and turns at under 0.5 rad/s), depth error ±1000 m, cross-track error ±100 km (3 m/s for 7200 s is
        21.6 km), angles ±π, the surfaces' limits."""
        rudder = [self.max_rudder_rad] + ([self.max_dorsal_rad] if self.fin else [])
        if isinstance(self.task, _Heading):
            high = [np.pi, 5.0, 5.0, 5.0] + rudder
        elif isinstance(self.task, _Path):
            high = [1e5, np.pi, np.pi, 5.0, 5.0, 5.0] + rudder
        else:
            high = [1000.0, np.pi, 5.0, 5.0, 5.0, self.max_rudder_rad]
        high = np.array(high)
        return spaces.Box(-high, high, dtype=np.float64)

    def reset_one(self, i: int, rng: np.random.Generator) -> Dict[str, Any]:
        """Starts vehicle ``i`` again from a start drawn from ``rng``; returns the start (the reset's keywords, and
        path following's ``path_east_m``)."""
        start = self.task.initial(i, rng)
        self.rows[i] = self.stepper.reset(i, **start)
        return {**start, **self.task.described(i)}

    def checked_actions(self, actions: Any, shape: Tuple[int, ...]) -> np.ndarray:
        """The actions as an (N, action_dim) array: numbers of the action space's ``shape``, finite, else a
        ParameterError naming the action (out-of-range values are clipped to [−1, 1], as the space's bounds)."""
        try:
            a = np.asarray(actions, dtype=np.float64)
        except (TypeError, ValueError):
            raise ParameterError(
                f"action: expected numbers of shape {shape}, got {type(actions).__name__} {actions!r}", "action"
            ) from None
        if a.shape != shape:
            raise ParameterError(f"action: expected the shape {shape}, got {a.shape}", "action")
        if not np.isfinite(a).all():
            raise ParameterError(f"action {a.tolist()!r}: every value must be a finite number", "action")
        return np.clip(a.reshape(len(self.rows), -1), -1.0, 1.0)

    def step(self, a: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Steps every vehicle with checked actions ([`checked_actions`]); returns the rewards, the terminations and
        the truncations."""
        commands = np.full((len(self.rows), 3), np.nan)
        surface = 0 if self.task.surface == "rudder" else 1
        commands[:, surface] = np.degrees(a[:, 0] * self.max_rudder_rad)
        if a.shape[1] > 1:
            commands[:, 2] = np.degrees(a[:, 1] * self.max_dorsal_rad)
        rows, terminated, _errors = self.stepper.step(commands, self.dt_s)
        self.rows = rows
        e = self.task.error(rows)
        rewards = -(e**2) - self.effort_weight * np.einsum("ij,ij->i", a, a)
        truncated = rows[:, _TIME] >= self.duration_s - 1e-9
        return rewards, terminated, truncated & ~terminated


class _Env(gymnasium.Env):
    """One vehicle of a task."""

    metadata = {"render_modes": []}
    _task: type = _Heading

    def __init__(self, render_mode: Optional[str] = None, **config: Any) -> None:
        """``config``: ``vehicle``, ``fin``, ``duration_s``, ``rate_hz``, ``effort_weight`` and the task's own
        settings (module docs); another keyword is refused naming it. ``render_mode`` is Gymnasium's keyword,
        kept as given: the environments do not render (the lab and ``Run.save_rrd`` show runs)."""
        self.render_mode = render_mode
        self._core = _Core(self._task, 1, **config)
        self.observation_space = self._core.observation_space()
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self._core.action_dim(),), dtype=np.float32)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        start = self._core.reset_one(0, self.np_random)
        return self._core.task.observation(self._core.rows)[0], {"time_s": 0.0, "start": start}

    def step(self, action: np.ndarray):
        a = self._core.checked_actions(action, self.action_space.shape)
        rewards, terminated, truncated = self._core.step(a)
        obs = self._core.task.observation(self._core.rows)[0]
        info = {"time_s": float(self._core.rows[0, _COLUMN["time_s"]])}
        return obs, float(rewards[0]), bool(terminated[0]), bool(truncated[0]), info


class HeadingKeeping(_Env):
    """``dorsal/HeadingKeeping-v0``: hold heading 0 in a random current (module docs)."""

    _task = _Heading


class PathFollowing(_Env):
    """``dorsal/PathFollowing-v0``: follow a leg north in a random current (module docs)."""

    _task = _Path


class DepthKeeping(_Env):
    """``dorsal/DepthKeeping-v0``: hold 10 m depth with the stern planes (module docs)."""

    _task = _Depth


class _VectorEnv(VectorEnv):
    """N vehicles of a task stepped together in Rust (next-step autoreset: a finished vehicle's next step resets
    it, returning its first observation with zero reward)."""

    metadata = {"render_modes": [], "autoreset_mode": AutoresetMode.NEXT_STEP}
    _task: type = _Heading

    def __init__(self, num_envs: int, **config: Any) -> None:
        """``num_envs`` vehicles of the task, ``config`` as the single environment's."""
        self.num_envs = num_envs
        self._core = _Core(self._task, num_envs, **config)
        self.single_observation_space = self._core.observation_space()
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(self._core.action_dim(),), dtype=np.float32)
        self.observation_space = spaces.Box(
            np.tile(self.single_observation_space.low, (num_envs, 1)),
            np.tile(self.single_observation_space.high, (num_envs, 1)),
            dtype=np.float64,
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(num_envs, self._core.action_dim()), dtype=np.float32)
        self._done = np.zeros(num_envs, dtype=bool)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        if seed is not None or getattr(self, "_np_random", None) is None:
            self._np_random, self._np_random_seed = gymnasium.utils.seeding.np_random(seed)
        for i in range(self.num_envs):
            self._core.reset_one(i, self._np_random)
        self._done[:] = False
        return self._core.task.observation(self._core.rows), {}

    def step(self, actions: np.ndarray):
        a = self._core.checked_actions(actions, self.action_space.shape)
        rewards, terminated, truncated = self._core.step(a)
        if self._done.any():
            for i in np.flatnonzero(self._done):
                self._core.reset_one(i, self._np_random)
            rewards[self._done] = 0.0
            terminated[self._done] = False
            truncated[self._done] = False
        self._done = terminated | truncated
        return self._core.task.observation(self._core.rows), rewards, terminated, truncated, {}


class HeadingKeepingVector(_VectorEnv):
    """N ``HeadingKeeping`` vehicles stepped together in Rust."""

    _task = _Heading


class PathFollowingVector(_VectorEnv):
    """N ``PathFollowing`` vehicles stepped together in Rust."""

    _task = _Path


class DepthKeepingVector(_VectorEnv):
    """N ``DepthKeeping`` vehicles stepped together in Rust."""

    _task = _Depth


def register() -> None:
    """Registers the environments' ids (done by ``import dorsal`` when gymnasium is installed)."""
    for name, entry, vector in (
        ("HeadingKeeping", "HeadingKeeping", "HeadingKeepingVector"),
        ("DepthKeeping", "DepthKeeping", "DepthKeepingVector"),
        ("PathFollowing", "PathFollowing", "PathFollowingVector"),
    ):
        env_id = f"dorsal/{name}-v0"
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point=f"dorsal.gym:{entry}",
                vector_entry_point=f"dorsal.gym:{vector}",
                max_episode_steps=None,
            )
