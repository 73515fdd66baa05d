"""Helpers for the world tests: the control period and a seeded command sequence."""

from __future__ import annotations

import numpy as np

from bibikit.msgs.geometry import Twist, Vector3
from bibikit.seeding import stream
from bibikit.world.world import World

PERIOD_NS = 20_000_000


def command_sequence(seed: int, periods: int) -> list[Twist]:
    """A reproducible sequence of wheel commands (m/s, rad/s) from a seeded stream."""
    rng = stream(seed, "tests.world.commands")
    speeds = rng.uniform(-0.3, 0.3, periods)
    turns = rng.uniform(-1.0, 1.0, periods)
    return [
        Twist(linear=Vector3(x=float(v)), angular=Vector3(z=float(w)))
        for v, w in zip(speeds, turns, strict=True)
    ]


def drive(world: World, commands: list[Twist]) -> list[np.ndarray]:
    """Apply each command for one period; the states after every period."""
    states = []
    for command in commands:
        world.apply("/robot/cmd_vel", command)
        world.advance(PERIOD_NS)
        states.append(world.state())
    return states
