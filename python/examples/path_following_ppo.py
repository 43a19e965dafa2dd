"""Trains a PPO policy (stable-baselines3) on ``dorsal/PathFollowing-v0`` and compares it, episode by episode on
the same starts, with dorsal's own line-of-sight autopilots (LOS and ALOS) flying the same leg in the same current.

    pip install "dorsal[gym]" stable-baselines3
    python python/examples/path_following_ppo.py --steps 300000      # about 5 minutes on 2 cores
    python python/examples/path_following_ppo.py --steps 4096 --episodes 4   # CI's short form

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


def policy_episode(model, normalize, seed: int) -> Dict:
    """The trained policy's episode from the environment's start of `seed` (deterministic actions)."""
    env = gymnasium.make(ENV_ID)
    obs, info = env.reset(seed=seed)
    reward, cross, done = 0.0, [], False
    while not done:
        action, _ = model.predict(normalize.normalize_obs(obs[None, :]), deterministic=True)
        obs, r, terminated, truncated, _ = env.step(action[0])
        reward += r
        cross.append(obs[0])
        done = terminated or truncated
    return {"start": info["start"], "reward": float(reward), "late_rms_m": late_rms(np.array(cross))}


def main(argv: List[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=300_000, help="training steps (default 300000)")
    parser.add_argument("--episodes", type=int, default=20, help="evaluation episodes (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="training seed (default 0)")
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args(argv)
    if args.steps < 1 or args.episodes < 1:
        parser.error("--steps and --episodes must be at least 1")

    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    # Eight vehicles, an update every 2048 steps; γ = 0.995 (a 20 s horizon at 10 Hz: the time to come onto the
    # path); the observations and rewards normalised as they come (VecNormalize).
    train = VecNormalize(make_vec_env(ENV_ID, n_envs=8, seed=args.seed), norm_obs=True, norm_reward=True)
    model = PPO("MlpPolicy", train, n_steps=256, batch_size=256, gamma=0.995, seed=args.seed, device="cpu", verbose=0)
    model.learn(total_timesteps=args.steps)
    train.training = False

    max_rudder_deg = dorsal.Vehicle().as_dict()["limits"]["max_rudder_deg"]
    rows = []
    for k in range(args.episodes):
        ppo = policy_episode(model, train, seed=10_000 + k)
        los = autopilot_episode(ppo["start"], "los", max_rudder_deg)
        alos = autopilot_episode(ppo["start"], "alos", max_rudder_deg)
        rows.append({"seed": 10_000 + k, "ppo": ppo, "los": los, "alos": alos})

    means = {
        name: {
            "reward": float(np.mean([r[name]["reward"] for r in rows])),
            "late_rms_m": float(np.mean([r[name]["late_rms_m"] for r in rows])),
        }
        for name in ("ppo", "los", "alos")
    }
    print(f"PPO trained for {args.steps} steps; {args.episodes} episodes on the same starts")
    print(f"{'policy':8} {'mean reward':>12} {'late cross-track RMS (m)':>26}")
    for name, m in means.items():
        print(f"{name:8} {m['reward']:12.2f} {m['late_rms_m']:26.3f}")
    best = max(means, key=lambda n: means[n]["reward"])
    verdict = "beats" if means["ppo"]["reward"] > means["los"]["reward"] else "does not beat"
    print(f"best by reward: {best}; PPO {verdict} the LOS autopilot")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"steps": args.steps, "episodes": rows, "means": means, "best": best}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
