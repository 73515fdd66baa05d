"""bibikit.gym.SpecEnv: Gymnasium's own checker on the shipped worlds, reproducible resets,
falls as terminated and the timeout as truncated (real pybullet worlds)."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import bibikit.gym
from bibikit.errors import UserError
from tests.runtime.helpers import SPECS

BALANCING = SPECS / "self_balancing" / "self_balancing.exc"
PID_WORLD = SPECS / "pid_balancer" / "pid_balancer.yaml"
PITCH = ["/robot/imu:pitch", "/robot/imu:angular_velocity.y"]
SPEED = ["/robot/cmd_vel:linear.x"]


@pytest.mark.parametrize("spec", [BALANCING, PID_WORLD], ids=lambda p: p.name)
def test_gymnasium_checker_passes(spec) -> None:
    env = gymnasium.make(bibikit.gym.ENV_ID, spec=spec)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_spaces_come_from_the_spec() -> None:
    env = bibikit.gym.SpecEnv(PID_WORLD)
    assert env.action_names == ["/robot/cmd_vel:linear.x", "/robot/cmd_vel:angular.z"]
    assert "/robot/imu:pitch" in env.observation_names
    assert "/robot/pose:position.x" in env.observation_names
    assert env.observation_space.shape == (len(env.observation_names),)
    assert env.action_bounds[0].tolist() == [-1.5, 1.5]  # the balancers' speed clip
    with pytest.raises(UserError, match="imu:pitchh"):
        bibikit.gym.SpecEnv(PID_WORLD, observation=["/robot/imu:pitchh"])


def _rollout(env, seed: int, actions: np.ndarray) -> np.ndarray:
    observations = [env.reset(seed=seed)[0]]
    for action in actions:
        observations.append(env.step(action)[0])
    return np.array(observations)


def test_reset_with_a_seed_is_reproducible() -> None:
    env = bibikit.gym.SpecEnv(BALANCING, observation=PITCH, action=SPEED)
    actions = np.random.default_rng(0).uniform(-1, 1, (60, 1)).astype(np.float32)
    first = _rollout(env, 5, actions)
    again = _rollout(env, 5, actions)
    other = _rollout(env, 6, actions)
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)  # the IMU noise comes from the seed
    env.close()


def test_a_fall_terminates_and_the_timeout_truncates() -> None:
    env = bibikit.gym.SpecEnv(PID_WORLD, observation=PITCH, action=SPEED)
    _, start = env.reset(seed=1)
    assert 0 < abs(start["tilt"]) <= 0.08  # as the spec's reset_tilt puts it back after falls
    assert env.reset(seed=1)[1]["tilt"] == start["tilt"]
    terminated = truncated = False
    while not (terminated or truncated):
        _, reward, terminated, truncated, info = env.step(np.zeros(1, np.float32))
    assert terminated and not truncated and "fall" in info["events"]
    assert info["time_s"] < 60.0  # a tilted robot left alone falls
    short = bibikit.gym.SpecEnv(BALANCING, observation=PITCH, action=SPEED, duration=0.2)
    short.reset(seed=1)
    outcomes = [short.step(np.zeros(1, np.float32))[2:4] for _ in range(10)]
    assert outcomes[-1] == (False, True) and all(o == (False, False) for o in outcomes[:-1])
    env.close()
    short.close()
