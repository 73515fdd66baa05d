"""Minimal ROS-style message classes for the topics transfer functions use.

NRP transfer functions build and read ROS messages (``geometry_msgs.msg.Twist()``,
``sensor_msgs.msg.Imu``); these classes keep those names and fields so NRP code runs
unchanged without ROS. Each message is a mutable dataclass (ROS messages are mutable) and
``to_dict`` gives its JSON form for the recording.
"""

from __future__ import annotations

from dataclasses import asdict, fields, is_dataclass
from types import SimpleNamespace
from typing import Any

from bibikit.msgs import cle, geometry, sensor, std

geometry_msgs = SimpleNamespace(msg=geometry)
sensor_msgs = SimpleNamespace(msg=sensor)
std_msgs = SimpleNamespace(msg=std)
cle_ros_msgs = SimpleNamespace(msg=cle)


def to_dict(message: Any) -> dict[str, Any]:
    """The JSON-ready dict of a message (nested messages become nested dicts)."""
    if not is_dataclass(message):
        raise TypeError(f"{type(message).__name__} is not a bibikit message")
    return asdict(message)


def field_names(message_type: type) -> list[str]:
    """The field names of a message class, in declaration order."""
    return [f.name for f in fields(message_type)]
