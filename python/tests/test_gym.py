"""The Gymnasium environments: the checker passes, episodes are deterministic per seed, the vector environment
steps N vehicles as N single ones would."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import dorsal  # noqa: E402,F401  (registers the environments)
from dorsal import gym as dgym  # noqa: E402


ENV_IDS = ["dorsal/HeadingKeeping-v0", "dorsal/PathFollowing-v0", "dorsal/DepthKeeping-v0"]


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_checker_passes(env_id):
    check_env(gymnasium.make(env_id).unwrapped, skip_render_check=True)


@pytest.mark.parametrize("env, shape", [(dgym.HeadingKeeping, 6), (dgym.PathFollowing, 8)])
def test_the_fin_adds_an_action_and_an_observation(env, shape):
    env = env(fin=True)
    check_env(env, skip_render_check=True)
    assert env.action_space.shape == (2,) and env.observation_space.shape == (shape,)


def episode(env, seed):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trace, done, steps = [obs], False, 0
    while not done:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        trace.append(np.append(obs, reward))
        done = terminated or truncated
        steps += 1
    return trace, steps, info


def test_episodes_are_deterministic_per_seed_and_last_60_s_at_10_hz():
    a, steps, info = episode(gymnasium.make("dorsal/HeadingKeeping-v0"), 7)
    b, _, _ = episode(gymnasium.make("dorsal/HeadingKeeping-v0"), 7)
    c, _, _ = episode(gymnasium.make("dorsal/HeadingKeeping-v0"), 8)
    assert steps == 600 and info["time_s"] == pytest.approx(60.0)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0])


def test_a_heading_autopilot_earns_more_than_a_held_rudder():
    env = dgym.HeadingKeeping()
    totals = []
    for policy in (lambda o: np.array([0.0]), lambda o: np.clip([-2.0 * o[0] - 3.0 * o[1]], -1, 1)):
        obs, _ = env.reset(seed=3)
        total, done = 0.0, False
        while not done:
            obs, r, term, trunc, _ = env.step(policy(obs))
            total += r
            done = term or trunc
        totals.append(total)
    held, controlled = totals
    assert controlled > 0.5 * held, totals  # rewards are negative: the controller's penalty is under half
    assert abs(obs[0]) < np.radians(2.0), obs


def test_the_vector_environment_steps_each_vehicle_as_a_single_one():
    n = 4
    vec = dgym.HeadingKeepingVector(n)
    obs, _ = vec.reset(seed=11)
    assert obs.shape == (n, 5)
    actions = np.tile(np.linspace(-0.5, 0.5, n)[:, None], (1, 1))
    single = dgym.HeadingKeeping()
    # Vehicle 0's start (the vector's first draws) replayed in a single environment with the same draws.
    single._core.reset_one(0, np.random.default_rng(11))
    for _ in range(20):
        obs, rewards, term, trunc, _ = vec.step(actions)
        r1, _, _ = single._core.step(actions[:1])
    np.testing.assert_allclose(obs[0], single._core.task.observation(single._core.rows)[0], rtol=0, atol=1e-12)
    assert rewards.shape == (n,) and not term.any() and not trunc.any()
    # Next-step autoreset: after the 600th step each vehicle is truncated, the next step starts it again.
    for _ in range(580):
        obs, rewards, term, trunc, _ = vec.step(actions)
    assert trunc.all()
    obs, rewards, term, trunc, _ = vec.step(actions)
    assert (rewards == 0).all() and not trunc.any()


def test_depth_keeping_is_6_dof_with_the_heading_held():
    env = gymnasium.make("dorsal/DepthKeeping-v0")
    obs, _ = env.reset(seed=0)
    assert abs(obs[0]) <= 3.0
    for _ in range(50):
        obs, *_ = env.step(np.array([-0.3], dtype=np.float32))
    assert obs[5] == pytest.approx(-0.3 * np.radians(30.0), abs=1e-6)  # the float32 action's rounding


def depth_keeping_swing(waves, target_depth_m):
    """The standard deviation of the depth error under a plain PD planes law (nose up when deep, damped by the
    pitch) over the last 40 s of 60 s, starting on depth."""
    env = dgym.DepthKeeping(target_depth_m=target_depth_m, max_depth_error_m=0, waves=waves)
    obs, _ = env.reset(seed=3)
    errors = []
    for step in range(600):
        obs, _, terminated, truncated, _ = env.step(np.clip([-1.0 * obs[0] + 2.0 * obs[1]], -1, 1))
        assert not terminated
        if step >= 200:
            errors.append(obs[0])
    return float(np.std(errors))


def test_depth_keeping_in_waves_is_harder_near_the_surface():
    # A 1 m, 8 s head sea: in calm water the law settles, in the sea the swing falls with depth as e^(−kz)
    # (measured 0.283 m at 3 m and 0.202 m at 8 m: 0.713 against e^(−5k) = 0.730).
    calm = depth_keeping_swing(None, 3.0)
    shallow = depth_keeping_swing("height=1,period=8,direction=180", 3.0)
    deep = depth_keeping_swing("height=1,period=8,direction=180", 8.0)
    assert calm < 0.02 and shallow > 10 * calm, (calm, shallow)
    k = (2 * np.pi / 8.0) ** 2 / 9.81
    assert deep / shallow == pytest.approx(np.exp(-k * 5.0), rel=0.1), (shallow, deep)
    # An irregular sea without a seed is a new sea every episode; with one, the same.
    env = dgym.DepthKeeping(waves="spectrum=jonswap,hs=1,tp=8")
    _, a = env.reset(seed=1)
    _, b = env.reset(seed=2)
    assert a["start"]["waves"] != b["start"]["waves"]


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("action", [np.array([np.nan]), np.array([np.inf]), np.array([0.1, 0.2]), "left", None, [[0.1]]])
def test_an_invalid_action_is_refused_naming_the_action(env_id, action):
    env = gymnasium.make(env_id).unwrapped
    env.reset(seed=1)
    with pytest.raises(dorsal.ParameterError) as raised:
        env.step(action)
    assert raised.value.field == "action", str(raised.value)


def test_a_vector_environments_actions_are_checked_as_one_batch():
    env = dgym.HeadingKeepingVector(3)
    env.reset(seed=2)
    good = np.zeros((3, 1))
    env.step(good)
    for bad in (np.zeros((2, 1)), np.array([[0.0], [np.nan], [0.0]]), np.zeros(3)):
        with pytest.raises(dorsal.ParameterError, match="action"):
            env.step(bad)


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: dgym.HeadingKeeping(rate_hz=0), "rate_hz"),
        (lambda: dgym.HeadingKeeping(rate_hz=1e9), "rate_hz"),
        (lambda: dgym.HeadingKeeping(duration_s=-1), "duration_s"),
        (lambda: dgym.HeadingKeeping(duration_s=float("nan")), "duration_s"),
        (lambda: dgym.HeadingKeeping(duration_s=0.05), "rate_hz"),
        (lambda: dgym.PathFollowing(max_current_m_s=10), "max_current_m_s"),
        (lambda: dgym.PathFollowing(max_cross_track_m=-1), "max_cross_track_m"),
        (lambda: dgym.PathFollowing(max_cross_track_m=float("inf")), "max_cross_track_m"),
        (lambda: dgym.PathFollowingVector(2, max_heading_error_deg=181), "max_heading_error_deg"),
        (lambda: dgym.HeadingKeeping(max_current_m_s=0.3), "max_current_m_s"),
        (lambda: dgym.HeadingKeeping(target_depth_m=5), "target_depth_m"),
        (lambda: dgym.DepthKeeping(max_cross_track_m=5), "max_cross_track_m"),
        (lambda: dgym.HeadingKeeping(max_heading_error_deg=1e9), "max_heading_error_deg"),
        (lambda: dgym.HeadingKeeping(effort_weight=-1), "effort_weight"),
        (lambda: dgym.HeadingKeeping(fin="yes"), "fin"),
        (lambda: dgym.DepthKeeping(target_depth_m=0), "target_depth_m"),
        (lambda: dgym.DepthKeeping(max_depth_error_m=20), "max_depth_error_m"),
        (lambda: dgym.HeadingKeepingVector(0), "num_envs"),
        (lambda: dgym.DepthKeepingVector(2.5), "num_envs"),
        (lambda: dgym.DepthKeeping(waves="height=-1,period=8"), "waves"),
        (lambda: dgym.DepthKeeping(waves=1.0), "waves"),
        (lambda: dgym.HeadingKeeping(waves="height=1,period=8"), "waves"),
    ],
)
def test_every_environment_setting_is_checked_with_the_clis_bounds(make, field):
    with pytest.raises(dorsal.ParameterError) as raised:
        make()
    assert raised.value.field == field, str(raised.value)


def held_offset_return(offset_deg, current):
    """Path following's return over 120 s on the path, heading along it, for a policy holding the heading at
    `offset_deg` off the path (a PD law on the observed heading), in `current` (speed, direction) or still water."""
    env = dgym.PathFollowing(max_cross_track_m=0, max_heading_error_deg=0, max_current_m_s=0, duration_s=120)
    core = env._core
    core.rows[0] = core.stepper.reset(0, heading_deg=0.0, current=current)
    obs, total = core.task.observation(core.rows)[0], 0.0
    for _ in range(1200):
        action = np.clip([[-2.0 * (obs[2] - np.radians(offset_deg)) - 3.0 * obs[3]]], -1, 1)
        rewards, _, _ = core.step(action)
        obs = core.task.observation(core.rows)[0]
        total += rewards[0]
    return total


def test_the_current_changes_path_followings_best_action():
    """In still water the best held heading is along the path; in 0.5 m/s across it, the crab into the current,
    −asin(V_c/U) = −20.3° at the 1.44 m/s the vehicle makes (Fossen 2021 §12.4)."""
    still = max(range(-8, 9, 2), key=lambda c: held_offset_return(c, None))
    crossed = max(range(-30, 1, 2), key=lambda c: held_offset_return(c, (0.5, 90.0)))
    assert still == 0
    assert abs(crossed - np.degrees(-np.arcsin(0.5 / 1.44))) <= 2.0, crossed


def test_path_following_observes_the_current_over_ground_and_nothing_else_of_it():
    """The same start in still water and in a current: the motion through the water is the same (a uniform
    current changes nothing through the water), the cross-track error and the course over ground are not."""
    runs = []
    for max_current in (0.0, 1.0):
        env = dgym.PathFollowing(max_current_m_s=max_current)
        obs, info = env.reset(seed=5)
        for _ in range(100):
            obs, *_ = env.step(np.array([0.2], dtype=np.float32))
        runs.append((obs, info["start"]))
    (still, s0), (moving, s1) = runs
    assert s0["current"] is None and s1["current"][0] > 0.1
    assert s0["path_east_m"] == s1["path_east_m"] and s0["heading_deg"] == s1["heading_deg"]
    np.testing.assert_allclose(still[2:], moving[2:], rtol=0, atol=1e-9)  # heading, r, v, u, rudder
    assert abs(still[0] - moving[0]) > 1.0 and abs(still[1] - moving[1]) > 0.05
    speed, direction = s1["current"]
    psi, v, u, beta = moving[2], moving[4], moving[5], np.radians(direction)
    north = u * np.cos(psi) - v * np.sin(psi) + speed * np.cos(beta)
    east = u * np.sin(psi) + v * np.cos(psi) + speed * np.sin(beta)
    course = np.arctan2(east, north)
    assert course == pytest.approx(moving[1], abs=1e-9)  # χ = atan2(ẏ, ẋ) of the velocity over ground


def test_the_path_following_vector_steps_each_vehicle_as_a_single_one():
    vec = dgym.PathFollowingVector(3)
    obs, _ = vec.reset(seed=4)
    single = dgym.PathFollowing()
    rng = np.random.default_rng(4)
    start = single._core.reset_one(0, rng)
    assert start["path_east_m"] == vec._core.task.path_east_m[0]
    actions = np.array([[0.3], [-0.2], [0.0]])
    for _ in range(30):
        obs, *_ = vec.step(actions)
        single._core.step(actions[:1])
    np.testing.assert_allclose(obs[0], single._core.task.observation(single._core.rows)[0], rtol=0, atol=1e-12)
