"""Gymnasium environments (``pip install dorsal[gym]``), registered as ``dorsal/HeadingKeeping-v0`` and
``dorsal/DepthKeeping-v0`` when the package is imported with gymnasium installed.

Both are built on the resumable engine (``dorsal.ControlledRun`` in Rust): a step gives the commands from now on
and advances the run by one control interval; nothing is run again. :class:`HeadingKeepingVector` and
:class:`DepthKeepingVector` step N vehicles together in Rust, in parallel.

- **HeadingKeeping** (3-DOF): hold heading 0 from a random initial error (±30°) in a random uniform current (0 to
  0.3 m/s, any direction). Observation: heading error ψ (rad, wrapped to ±π), yaw rate r (rad/s), sway v and surge u
  through the water (m/s), the rudder's angle (rad) [and the dorsal fin's, with ``fin=True``]. Action: the rudder
  command in [−1, 1] of its limit [and the fin's angle in [−1, 1] of its limit]. Reward: −ψ² − 0.01·|a|² per step.
- **DepthKeeping** (6-DOF, the heading held by its autopilot): hold 10 m from a random start (7 to 13 m).
  Observation: depth error z − z_d (m), pitch θ (rad), pitch rate q (rad/s), heave w and surge u (m/s), the stern
  planes' angle (rad). Action: the stern-plane command in [−1, 1] of its limit. Reward: −(z − z_d)² − 0.01·a² (m²).

Episodes last 60 s at 10 Hz (600 steps, then truncated); a broach or the seabed terminates one. Deterministic per
seed.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Optional, Tuple

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv

from . import _dorsal
from .vehicle import PRESETS, Vehicle

__all__ = ["HeadingKeeping", "DepthKeeping", "HeadingKeepingVector", "DepthKeepingVector", "register"]

_COLUMN = {name: i for i, name in enumerate(_dorsal.Stepper.columns)}
_TIME = _COLUMN["time_s"]


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


class _Task:
    """What differs between the two tasks: the engine's setup, the observation and the reward."""

    dof = 3
    surface = "rudder"

    def __init__(self, env: "_Core") -> None:
        self.env = env

    def initial(self, rng: np.random.Generator) -> Dict[str, Any]:
        raise NotImplementedError

    def observation(self, rows: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def error(self, rows: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class _Heading(_Task):
    dof = 3
    surface = "rudder"

    def initial(self, rng: np.random.Generator) -> Dict[str, Any]:
        e = self.env
        heading = rng.uniform(-e.max_heading_error_deg, e.max_heading_error_deg)
        current = None
        if e.max_current_m_s > 0:
            current = (float(rng.uniform(0.0, e.max_current_m_s)), float(rng.uniform(0.0, 360.0)))
        return {"heading_deg": float(heading), "current": current}

    def observation(self, rows: np.ndarray) -> np.ndarray:
        c = _COLUMN
        columns = [
            _wrap(rows[:, c["heading_rad"]]),
            rows[:, c["r_rad_s"]],
            rows[:, c["v_m_s"]],
            rows[:, c["u_m_s"]],
            rows[:, c["rudder_rad"]],
        ]
        if self.env.fin:
            columns.append(rows[:, c["dorsal_rad"]])
        return np.stack(columns, axis=1)

    def error(self, rows: np.ndarray) -> np.ndarray:
        return _wrap(rows[:, _COLUMN["heading_rad"]])


class _Depth(_Task):
    dof = 6
    surface = "stern_plane"

    def initial(self, rng: np.random.Generator) -> Dict[str, Any]:
        e = self.env
        depth = e.target_depth_m + rng.uniform(-e.max_depth_error_m, e.max_depth_error_m)
        return {"heading_deg": 0.0, "depth_m": float(depth), "heading_hold": True}

    def observation(self, rows: np.ndarray) -> np.ndarray:
        c = _COLUMN
        return np.stack(
            [
                rows[:, c["z_m"]] - self.env.target_depth_m,
                rows[:, c["pitch_rad"]],
                rows[:, c["q_rad_s"]],
                rows[:, c["w_m_s"]],
                rows[:, c["u_m_s"]],
                rows[:, c["stern_plane_rad"]],
            ],
            axis=1,
        )

    def error(self, rows: np.ndarray) -> np.ndarray:
        return rows[:, _COLUMN["z_m"]] - self.env.target_depth_m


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
        max_heading_error_deg: float = 30.0,
        max_current_m_s: float = 0.3,
        target_depth_m: float = 10.0,
        max_depth_error_m: float = 3.0,
    ) -> None:
        self.task: _Task = task(self)
        self.fin = fin
        self.duration_s = duration_s
        self.dt_s = 1.0 / rate_hz
        self.effort_weight = effort_weight
        self.max_heading_error_deg = max_heading_error_deg
        self.max_current_m_s = max_current_m_s
        self.target_depth_m = target_depth_m
        self.max_depth_error_m = max_depth_error_m
        v = vehicle if isinstance(vehicle, Vehicle) else Vehicle(vehicle or PRESETS[0])
        if fin and not any(k in v._fin for k in ("dorsal_x", "dorsal_area", "dorsal_angle")):
            v = v.with_fin(x=0.15)
        limits = v.as_dict()["limits"]
        self.max_rudder_rad = math.radians(limits["max_rudder_deg"])
        self.max_dorsal_rad = math.radians(limits["max_dorsal_angle_deg"])
        self.stepper = _dorsal.Stepper(v.simulator(), num_envs, self.task.dof, rate_hz)
        self.rows = np.zeros((num_envs, len(_COLUMN)))

    def action_dim(self) -> int:
        return 2 if self.fin and isinstance(self.task, _Heading) else 1

    def observation_space(self) -> spaces.Box:
        """Bounds no run reaches: rates ±5 rad/s, velocities ±5 m/s (the vehicle cruises at 1.4 m/s and turns at
        under 0.5 rad/s), depth error ±1000 m, angles ±π, the surfaces' limits."""
        if isinstance(self.task, _Heading):
            high = [np.pi, 5.0, 5.0, 5.0, self.max_rudder_rad] + ([self.max_dorsal_rad] if self.fin else [])
        else:
            high = [1000.0, np.pi, 5.0, 5.0, 5.0, self.max_rudder_rad]
        high = np.array(high)
        return spaces.Box(-high, high, dtype=np.float64)

    def reset_one(self, i: int, rng: np.random.Generator) -> None:
        self.rows[i] = self.stepper.reset(i, **self.task.initial(rng))

    def step(self, actions: np.ndarray) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Steps every vehicle; returns the rewards, the terminations and the truncations."""
        a = np.clip(np.asarray(actions, dtype=np.float64).reshape(len(self.rows), -1), -1.0, 1.0)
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

    def __init__(self, **config: Any) -> None:
        """``config``: the keywords of the task (module docs): ``vehicle``, ``fin``, ``duration_s``, ``rate_hz``,
        ``effort_weight``, and ``max_heading_error_deg``, ``max_current_m_s`` or ``target_depth_m``,
        ``max_depth_error_m``."""
        self._core = _Core(self._task, 1, **config)
        self.observation_space = self._core.observation_space()
        self.action_space = spaces.Box(-1.0, 1.0, shape=(self._core.action_dim(),), dtype=np.float32)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        self._core.reset_one(0, self.np_random)
        return self._core.task.observation(self._core.rows)[0], {"time_s": 0.0}

    def step(self, action: np.ndarray):
        rewards, terminated, truncated = self._core.step(np.asarray(action)[None, :])
        obs = self._core.task.observation(self._core.rows)[0]
        info = {"time_s": float(self._core.rows[0, _COLUMN["time_s"]])}
        return obs, float(rewards[0]), bool(terminated[0]), bool(truncated[0]), info


class HeadingKeeping(_Env):
    """``dorsal/HeadingKeeping-v0``: hold heading 0 in a random current (module docs)."""

    _task = _Heading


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
        rewards, terminated, truncated = self._core.step(actions)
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


class DepthKeepingVector(_VectorEnv):
    """N ``DepthKeeping`` vehicles stepped together in Rust."""

    _task = _Depth


def register() -> None:
    """Registers the environments' ids (done by ``import dorsal`` when gymnasium is installed)."""
    for name, entry, vector in (
        ("HeadingKeeping", "HeadingKeeping", "HeadingKeepingVector"),
        ("DepthKeeping", "DepthKeeping", "DepthKeepingVector"),
    ):
        env_id = f"dorsal/{name}-v0"
        if env_id not in gymnasium.registry:
            gymnasium.register(
                id=env_id,
                entry_point=f"dorsal.gym:{entry}",
                vector_entry_point=f"dorsal.gym:{vector}",
                max_episode_steps=None,
            )
