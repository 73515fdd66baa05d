"""The Husky stand-in drives as a skid-steer robot: both wheels of a side at one speed, forward
at the commanded speed, turning on the spot, wheel speeds limited as the real Husky's."""

from __future__ import annotations

import math

import numpy as np

from bibikit.msgs.geometry import Twist, Vector3
from bibikit.world.world import World
from tests.world.helpers import PERIOD_NS, at_pose, husky_room_plan

CMD = "/husky/husky/cmd_vel"


def _drive(world: World, twist: Twist, seconds: float) -> tuple[np.ndarray, float, float]:
    """Drive for ``seconds``; the base's displacement (m), yaw change (rad, unwrapped) and
    farthest distance from where it started (m)."""
    start = world.base_pose()[0].copy()
    yaw, turned, farthest = world.base_euler()[2], 0.0, 0.0
    for _ in range(round(seconds / 0.02)):
        world.apply(CMD, twist)
        world.advance(PERIOD_NS)
        now = world.base_euler()[2]
        turned += math.remainder(now - yaw, 2 * math.pi)
        yaw = now
        farthest = max(farthest, float(np.linalg.norm(world.base_pose()[0][:2] - start[:2])))
    return world.base_pose()[0] - start, turned, farthest


def test_forward_at_the_commanded_speed() -> None:
    with World(husky_room_plan(), seed=0) as world:
        at_pose(world, 0.0, 0.0, 0.0)
        _drive(world, Twist(linear=Vector3(x=0.5)), 1.0)  # accelerate
        moved, turned, _ = _drive(world, Twist(linear=Vector3(x=0.5)), 2.0)
    assert abs(moved[0] - 1.0) < 0.05 and abs(moved[1]) < 0.05
    assert abs(turned) < 0.05


def test_a_turn_command_turns_it_on_the_spot() -> None:
    with World(husky_room_plan(), seed=0) as world:
        at_pose(world, 0.0, 0.0, 0.0)
        _, turned, farthest = _drive(world, Twist(angular=Vector3(z=2.0)), 4.0)
    assert turned > 4.0  # skidding, it turns slower than commanded (8 rad in 4 s)
    assert farthest < 0.65  # within about half its length (1.0 m) of where it started


def test_wheels_of_a_side_share_one_speed_within_the_limit() -> None:
    with World(husky_room_plan(), seed=0) as world:
        at_pose(world, 0.0, 0.0, 0.0)
        for _ in range(25):
            world.apply(CMD, Twist(linear=Vector3(x=3.0), angular=Vector3(z=-1.0)))
            world.advance(PERIOD_NS)
        joints = world.sensor_messages()["/husky/joint_states"]
        targets = world._actuators[CMD].targets
    speed = dict(zip(joints.name, joints.velocity, strict=True))
    limit = 5.626  # the real Husky's 1 m/s top speed on r = 0.17775 m wheels (husky.yaml)
    assert targets == (limit, limit)  # (3 ∓ 1·1.0406/2)/0.17775 rad/s, both clipped
    assert abs(speed["front_left_wheel"] - speed["rear_left_wheel"]) < 0.2
    assert abs(speed["front_right_wheel"] - speed["rear_right_wheel"]) < 0.2
    assert max(abs(v) for v in speed.values()) < limit * 1.05
