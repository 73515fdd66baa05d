"""gazebo_msgs/msg: the model states the NRP's Gazebo published for transfer functions."""

from __future__ import annotations

from dataclasses import dataclass, field

from bibikit.msgs.geometry import Pose, Twist


@dataclass
class ModelStates:
    """Every model of the world: ``name[i]`` is at ``pose[i]`` (its model frame in the world,
    m) moving with ``twist[i]`` (m/s, rad/s, world frame). The robot is named by its robot
    id, as the NRP spawned it (``husky``)."""

    name: list[str] = field(default_factory=list)
    pose: list[Pose] = field(default_factory=list)
    twist: list[Twist] = field(default_factory=list)
