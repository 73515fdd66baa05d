"""Link frames are read once per physics state and never outlive it; the cheap divergence
test passes only frames the exact test passes."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from bibikit.world.body import BASE, LinkFrame
from bibikit.world.world import MAX_POSITION_M, MAX_RATE_RAD_S, MAX_SPEED_M_S, _clearly_sane

PERIOD_NS = 20_000_000


def same_frame(a: LinkFrame, b: LinkFrame) -> bool:
    return all(
        np.array_equal(np.asarray(getattr(a, name)), np.asarray(getattr(b, name)))
        for name in ("position", "orientation", "com_position", "linear_velocity",
                     "angular_velocity")
    )


def test_frames_follow_the_physics_state(world):
    body = world.body
    links = [BASE, *body.all_joints]
    for _ in range(3):
        world.advance(PERIOD_NS)
        for link in links:
            assert same_frame(body.frame(link), body._read_frame(link))
    moved = body.frame(body.base_link)
    world.reset_robot(tilt=0.1)
    assert same_frame(body.frame(body.base_link), body._read_frame(body.base_link))
    assert not same_frame(body.frame(body.base_link), moved)


def test_kept_frames_are_read_only(world):
    world.advance(PERIOD_NS)
    frame = world.body.frame(BASE)
    with pytest.raises(ValueError):
        frame.linear_velocity[0] = 1.0


def frame(position, velocity, rate) -> LinkFrame:
    return LinkFrame(np.array(position, float), (0.0, 0.0, 0.0, 1.0), np.array(position, float),
                     np.array(velocity, float), np.array(rate, float))


def test_cheap_divergence_test_never_passes_what_the_exact_test_refuses():
    assert _clearly_sane(frame([0.1, 0.0, 0.3], [1.0, 0.0, 0.0], [0.0, 2.0, 0.0]))
    limits = (MAX_POSITION_M, MAX_SPEED_M_S, MAX_RATE_RAD_S)
    for which, axis, bad in itertools.product(range(3), range(3), [
            math.nan, math.inf, -math.inf, 1.01, -1.01]):
        vectors = [[0.0, 0.0, 0.0] for _ in range(3)]
        vectors[which][axis] = bad * limits[which] if abs(bad) < 2 else bad
        assert not _clearly_sane(frame(*vectors)), (which, axis, bad)
