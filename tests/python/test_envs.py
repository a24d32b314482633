"""fuselab.envs.Corridor against the contract Gymnasium documents (docs/python.md): spaces, seeded
resets, terminated and truncated; Gymnasium itself is not needed."""
import numpy as np
import pytest

import fuselab
from conftest import SOURCE

SCENARIO1 = str(SOURCE / "config" / "scenario1.yaml")


@pytest.fixture(scope="module")
def env():
    return fuselab.envs.Corridor(SCENARIO1, "narrow")


def test_the_spaces_give_shape_dtype_and_bounds(env):
    assert env.action_space.shape == (2,) and env.action_space.dtype == np.float32
    # the robot config's top speeds: 1.2 m/s and 300 deg/s
    assert env.action_space.high[0] == pytest.approx(1.2) and env.action_space.low[0] == pytest.approx(-1.2)
    assert env.action_space.high[1] == pytest.approx(np.radians(300), rel=1e-6)
    assert env.observation_space.shape == (181 + 2 * 2,) and env.observation_space.dtype == np.float32
    obs, info = env.reset(seed=5)
    assert obs.shape == env.observation_space.shape and obs.dtype == np.float32
    assert np.all(obs[:181] >= 0) and np.all(obs[:181] <= env.observation_space.high[:181])
    assert info["pose"][0] == pytest.approx(-3.0, abs=0.01)  # the narrow demonstration's start


def episode(env, seed, steps, policy_seed):
    rng = np.random.default_rng(policy_seed)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        a = rng.uniform(env.action_space.low, env.action_space.high).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(a)
        out.append(np.concatenate([obs, [reward]]))
        if terminated or truncated:
            break
    return out


def test_the_same_seed_gives_the_same_episode(env):
    a, b = episode(env, 7, 60, 1), episode(env, 7, 60, 1)
    assert all(np.array_equal(x, y) for x, y in zip(a, b)) and len(a) == len(b)
    c = episode(env, 8, 60, 1)
    assert not all(np.array_equal(x, y) for x, y in zip(a, c)), "the seed made no difference to the noise"


def test_driving_the_route_is_rewarded_by_its_progress(env):
    env.reset(seed=1)
    total = 0.0
    for _ in range(30):  # 3 s straight along the corridor's axis at 0.3 m/s
        _, reward, terminated, truncated, info = env.step(np.array([0.3, 0.0], dtype=np.float32))
        total += reward
        assert not terminated and not truncated
    assert total == pytest.approx(info["progress_m"])
    # the route's first leg runs from the start (-3, 0) to (-1.5, -3): driving along +x advances along it
    # by the projection, cos = 1.5 / hypot(1.5, 3)
    x, y, _ = info["pose"]
    assert 0.7 < x + 3.0 < 0.95  # 0.9 m less the wheels' spin-up
    assert total == pytest.approx(((x + 3.0) * 1.5 - y * 3.0) / np.hypot(1.5, 3.0), abs=1e-9)


def test_standing_still_is_a_stall_and_terminates(env):
    env.reset(seed=1)
    for i in range(200):
        _, _, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated
    assert info["end_reason"] == "stalled"
    assert info["time_s"] == pytest.approx(5.1, abs=0.15)  # the stall window (5 s) after the first tick
    with pytest.raises(fuselab.RunError):
        env.step(np.zeros(2, dtype=np.float32))


def test_an_episode_longer_than_the_demonstration_is_truncated():
    env = fuselab.envs.Corridor(SCENARIO1, "narrow")
    env._info["max_duration_s"] = 3.0  # a short demonstration: the duration ends it, not the route
    env.reset(seed=1)
    for _ in range(100):
        _, _, terminated, truncated, info = env.step(np.array([0.3, 0.2], dtype=np.float32))
        if terminated or truncated:
            break
    assert truncated and not terminated and info["end_reason"] == "duration"


@pytest.mark.parametrize("action, match", [
    (np.zeros(3), "shape"), (np.array([[0.1, 0.2]]), "shape"), (np.array([np.nan, 0.0]), "finite"),
])
def test_a_bad_action_is_input_error(env, action, match):
    env.reset(seed=1)
    with pytest.raises(fuselab.InputError, match=match):
        env.step(action)


def test_a_thousand_random_steps(env):
    rng = np.random.default_rng(2)
    env.reset(seed=2)
    for _ in range(1000):
        _, _, terminated, truncated, _ = env.step(rng.uniform(env.action_space.low, env.action_space.high))
        if terminated or truncated:
            env.reset()
