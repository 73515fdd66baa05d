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


def husky_room_plan(**changes: object):
    """The NRP Husky stand-in in the virtual room stand-in, as the project's NRP-format
    Braitenberg experiment (``tests/spec/data/nrp_mini/braitenberg_red.exc``) compiles them;
    ``changes`` replace fields of the Husky's camera."""
    import dataclasses
    from pathlib import Path

    from bibikit.runtime.compile_world import compile_world
    from bibikit.spec import load

    spec = load(Path(__file__).resolve().parents[1] / "spec" / "data" / "nrp_mini"
                / "braitenberg_red.exc")
    plan = compile_world(spec, spec.model.experiment, spec.model.bibi).plan
    camera = dataclasses.replace(plan.cameras[0], **changes)
    return dataclasses.replace(plan, cameras=(camera,))


def at_pose(world: World, x: float, y: float, yaw: float) -> None:
    """Put the robot at (x, y) on the ground facing ``yaw`` (rad), at rest, and let it settle
    for 0.2 s."""
    from bibikit.world.rotation import quaternion_from_euler

    world.body.place_base((x, y, 0.145), quaternion_from_euler(0.0, 0.0, yaw))
    for _ in range(10):
        world.advance(PERIOD_NS)
