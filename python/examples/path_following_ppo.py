"""Trains a policy on ``dorsal/PathFollowing-v0`` and compares it, episode by episode on the same starts, with
dorsal's own line-of-sight autopilots (LOS and ALOS) flying the same leg in the same current. The trainer is
stable-baselines3's PPO (``--trainer ppo``, the default; PyTorch), or augmented random search of a linear policy
(``--trainer ars``: Mania, Guy & Recht 2018, their V2-t with the observations normalised as they come; NumPy only,
so that CI, which cannot reach PyTorch's CPU wheels, runs the whole harness).

    pip install "./python[rl]"
    python python/examples/path_following_ppo.py --steps 300000      # PPO, about 8 minutes on 2 cores
    python python/examples/path_following_ppo.py --trainer ars --steps 24000 --episodes 4   # CI's short form

Each episode starts as the environment draws it (a leg north up to 10 m east or west of the start, a heading
within ±30°, a current up to 0.5 m/s toward any direction); the autopilots fly the mission of that leg
(``dorsal.run`` with two waypoints on it, the same start and current, 60 s). Each policy is scored on the same
60 s by the environment's reward, −(y_e/10 m)² − 0.01·(δ/δ_max)² summed over the 600 samples at 10 Hz (for the
autopilots, of the run's cross-track error and its rudder command at each sample), and by the cross-track RMS of
the second half of the episode (30–60 s: how well it holds the path once on it). Prints a table and, with
``--json FILE``, writes the numbers. The result is what it is: the script states which policy scored best.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Dict, List

import gymnasium
import numpy as np

import dorsal  # noqa: F401  (registers the environments)

ENV_ID = "dorsal/PathFollowing-v0"
RATE_HZ = 10.0
DURATION_S = 60.0


def autopilot_episode(start: Dict, law: str, max_rudder_deg: float) -> Dict[str, float]:
    """dorsal's own guidance `law` on the episode's leg: its reward and its late cross-track RMS."""
    current = start["current"]
    maneuver = {
        "name": f"the leg ({law})",
        "dof": 3,
        "duration_s": DURATION_S,
        "sample_rate_hz": RATE_HZ,
        "initial": {"heading_deg": start["heading_deg"]},
        "waypoint": [{"x_m": 0.0, "y_m": start["path_east_m"]}, {"x_m": 5000.0, "y_m": start["path_east_m"]}],
        "guidance": {"law": law},
    }
    if current is not None:
        maneuver["current"] = {"speed_m_s": current[0], "direction_deg": current[1]}
    table = dorsal.run(maneuver).table
    cross = table["cross_track_m"][1:]
    rudder = table["rudder_cmd_deg"][1:] / max_rudder_deg
    reward = float(np.sum(-((cross / 10.0) ** 2) - 0.01 * rudder**2))
    return {"reward": reward, "late_rms_m": late_rms(cross)}


def late_rms(cross_track_m: np.ndarray) -> float:
    """The cross-track RMS over the episode's second half (m)."""
    half = len(cross_track_m) // 2
    return float(math.sqrt(np.mean(cross_track_m[half:] ** 2)))


def policy_episode(act, seed: int) -> Dict:
    """The trained policy's episode (`act`: observation → action) from the environment's start of `seed`."""
    env = gymnasium.make(ENV_ID)
    obs, info = env.reset(seed=seed)
    reward, cross, done = 0.0, [], False
    while not done:
        obs, r, terminated, truncated, _ = env.step(act(obs))
        reward += r
        cross.append(obs[0])
        done = terminated or truncated
    return {"start": info["start"], "reward": float(reward), "late_rms_m": late_rms(np.array(cross))}


def train_ppo(steps: int, seed: int):
    """PPO (stable-baselines3): eight vehicles, an update every 2048 steps, γ = 0.995 (a 20 s horizon at 10 Hz:
    the time to come onto the path), observations and rewards normalised as they come (VecNormalize)."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    train = VecNormalize(make_vec_env(ENV_ID, n_envs=8, seed=seed), norm_obs=True, norm_reward=True)
    model = PPO("MlpPolicy", train, n_steps=256, batch_size=256, gamma=0.995, seed=seed, device="cpu", verbose=0)
    model.learn(total_timesteps=steps)
    train.training = False
    return lambda obs: model.predict(train.normalize_obs(obs[None, :]), deterministic=True)[0][0]


def train_ars(steps: int, seed: int, directions: int = 8, best: int = 4, step_size: float = 0.02, noise: float = 0.03):
    """Augmented random search (V2-t): a linear policy a = clip(M·(o − μ)/σ), each iteration `directions` random
    perturbations ±`noise` of M flown on one start each, M moved along the `best` of them by their return
    differences scaled by those returns' standard deviation; μ, σ the running statistics of the observations seen."""
    env = gymnasium.make(ENV_ID)
    rng = np.random.default_rng(seed)
    dim = env.observation_space.shape[0]
    weights = np.zeros((1, dim))
    count, mean, square = 0, np.zeros(dim), np.ones(dim)

    def flown(m: np.ndarray, start: int) -> float:
        nonlocal count, mean, square
        obs, _ = env.reset(seed=start)
        total, done = 0.0, False
        while not done:
            count += 1
            delta = obs - mean
            mean = mean + delta / count
            square = square + delta * (obs - mean)
            sigma = np.sqrt(np.maximum(square / count, 1e-8))
            action = np.clip(m @ ((obs - mean) / sigma), -1.0, 1.0).astype(np.float32)
            obs, r, terminated, truncated, _ = env.step(action)
            total += r
            done = terminated or truncated
        return total

    used, start = 0, int(rng.integers(1 << 30))
    episode = int(DURATION_S * RATE_HZ)
    # Whole iterations (2·directions episodes each) until `steps` are used, at least one.
    while used == 0 or used < steps:
        deltas = rng.standard_normal((directions, 1, dim))
        returns = []
        for d in deltas:
            start += 1
            returns.append((flown(weights + noise * d, start), flown(weights - noise * d, start)))
        used += 2 * directions * episode
        returns = np.array(returns)
        top = np.argsort(-returns.max(axis=1))[:best]
        spread = returns[top].std() or 1.0
        weights = weights + step_size / (best * spread) * sum((returns[i, 0] - returns[i, 1]) * deltas[i] for i in top)
    frozen_mean, frozen_sigma = mean.copy(), np.sqrt(np.maximum(square / count, 1e-8))
    return lambda obs: np.clip(weights @ ((obs - frozen_mean) / frozen_sigma), -1.0, 1.0).astype(np.float32)


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=300_000, help="training steps (default 300000)")
    parser.add_argument("--episodes", type=int, default=20, help="evaluation episodes (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="training seed (default 0)")
    parser.add_argument("--trainer", choices=("ppo", "ars"), default="ppo", help="ppo (stable-baselines3) or ars")
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args(argv)
    if args.steps < 1 or args.episodes < 1:
        parser.error("--steps and --episodes must be at least 1")

    act = train_ppo(args.steps, args.seed) if args.trainer == "ppo" else train_ars(args.steps, args.seed)

    max_rudder_deg = dorsal.Vehicle().as_dict()["limits"]["max_rudder_deg"]
    rows = []
    for k in range(args.episodes):
        trained = policy_episode(act, seed=10_000 + k)
        los = autopilot_episode(trained["start"], "los", max_rudder_deg)
        alos = autopilot_episode(trained["start"], "alos", max_rudder_deg)
        rows.append({"seed": 10_000 + k, "trained": trained, "los": los, "alos": alos})

    means = {
        name: {
            "reward": float(np.mean([r[name]["reward"] for r in rows])),
            "late_rms_m": float(np.mean([r[name]["late_rms_m"] for r in rows])),
        }
        for name in ("trained", "los", "alos")
    }
    print(f"{args.trainer.upper()} trained for {args.steps} steps; {args.episodes} episodes on the same starts")
    print(f"{'policy':8} {'mean reward':>12} {'late cross-track RMS (m)':>26}")
    for name, m in means.items():
        print(f"{name:8} {m['reward']:12.2f} {m['late_rms_m']:26.3f}")
    best = max(means, key=lambda n: means[n]["reward"])
    verdict = "beats" if means["trained"]["reward"] > means["los"]["reward"] else "does not beat"
    print(f"best by reward: {best}; the trained policy ({args.trainer.upper()}) {verdict} the LOS autopilot")
    if args.json:
        with open(args.json, "w") as f:
            record = {"trainer": args.trainer, "steps": args.steps, "episodes": rows, "means": means, "best": best}
            json.dump(record, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
