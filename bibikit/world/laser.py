"""A planar laser scanner cast by pybullet, published as sensor_msgs/LaserScan.

Each scan is one ``rayTestBatch`` call: ``samples`` beams in the scanner's x-y plane, from
``min_angle`` to ``max_angle`` (both included), each starting ``range_min`` from the scanner
and ending ``range_max`` from it, as Gazebo's ray sensor casts them. A beam reads the distance
from the scanner to the first surface it meets, +inf when it meets none (ROS REP 117). The
scanner scans at its own rate, as a camera renders: scan k is due at round(k·1e9/rate) ns of
simulated time, and a period that reaches one or more due scans casts one (of the world at
the end of that period). Noise, when asked for, is Gaussian on each range that hit something,
from the seeded stream ``world.laser.<name>``.
"""

from __future__ import annotations

import math

import numpy as np

from bibikit.msgs.sensor import LaserScan
from bibikit.msgs.std import Header
from bibikit.seeding import stream
from bibikit.simtime import NS_PER_S
from bibikit.world.body import Body
from bibikit.world.errors import WorldError, check_positive
from bibikit.world.plan import LaserPlan
from bibikit.world.pybullet_import import pybullet
from bibikit.world.rate import LinkSensor
from bibikit.world.rotation import (
    matrix_from_quaternion,
    quaternion_from_euler,
    rotate,
    rotate_rows,
)

p = pybullet()

MAX_BEAMS = 16384
"""pybullet's largest ray batch."""


def _check(plan: LaserPlan) -> None:
    where = f" (defined at {plan.where})" if plan.where else ""
    check_positive(plan.rate, f"laser '{plan.name}' rate (Hz)", plan.where)
    check_positive(plan.range_max, f"laser '{plan.name}' range_max (m)", plan.where)
    check_positive(plan.noise, f"laser '{plan.name}' noise (m)", plan.where, allow_zero=True)
    if not 1 <= plan.samples <= MAX_BEAMS:
        raise WorldError(f"laser '{plan.name}' needs 1 to {MAX_BEAMS} samples, got "
                         f"{plan.samples}{where}")
    if not 0 <= plan.range_min < plan.range_max:
        raise WorldError(f"laser '{plan.name}' needs 0 <= range_min < range_max, got "
                         f"{plan.range_min} m and {plan.range_max} m{where}")
    if not -math.pi <= plan.min_angle <= plan.max_angle <= math.pi:
        raise WorldError(f"laser '{plan.name}' needs -π <= min_angle <= max_angle <= π, got "
                         f"{plan.min_angle} and {plan.max_angle} rad{where}")


class LaserSensor(LinkSensor[LaserPlan]):
    """One laser scanner fixed to a link of a robot."""

    def __init__(self, plan: LaserPlan, body: Body, seed: int) -> None:
        _check(plan)
        super().__init__(plan, body, "laser")
        angles = np.linspace(plan.min_angle, plan.max_angle, plan.samples)
        self.increment = (
            (plan.max_angle - plan.min_angle) / (plan.samples - 1) if plan.samples > 1 else 0.0
        )
        in_scanner = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1)
        mount = matrix_from_quaternion(quaternion_from_euler(*plan.rpy))
        self._directions = rotate_rows(mount, in_scanner)  # beam directions in the link frame
        self._offset = np.array(plan.xyz, dtype=np.float64)
        self._rng = stream(seed, f"world.laser.{plan.name}")

    def read(self, time_ns: int) -> LaserScan | None:
        """A new scan if one is due at ``time_ns`` (the scans skipped over are dropped), else
        None."""
        return self.scan(time_ns) if self._rate.take(time_ns) else None

    def scan(self, time_ns: int) -> LaserScan:
        """The ranges the scanner reads now (m)."""
        plan, body = self.plan, self._body
        frame = body.frame(self._link)
        rotation = matrix_from_quaternion(frame.orientation)
        origin = np.asarray(frame.position) + rotate(rotation, self._offset)
        directions = rotate_rows(rotation, self._directions)
        starts = origin + directions * plan.range_min
        ends = origin + directions * plan.range_max
        hits = p.rayTestBatch(starts.tolist(), ends.tolist(), numThreads=1,
                              physicsClientId=body.client)
        span = plan.range_max - plan.range_min
        ranges = np.array([plan.range_min + hit[2] * span if hit[0] >= 0 else math.inf
                           for hit in hits])
        if plan.noise > 0:
            ranges += self._rng.normal(0.0, plan.noise, len(ranges))  # inf stays inf
        return LaserScan(
            header=Header(stamp=time_ns / NS_PER_S, frame_id=plan.name),
            angle_min=plan.min_angle, angle_max=plan.max_angle, angle_increment=self.increment,
            time_increment=0.0, scan_time=1.0 / plan.rate, range_min=plan.range_min,
            range_max=plan.range_max, ranges=ranges.tolist(), intensities=[],
        )
