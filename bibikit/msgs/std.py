"""std_msgs/msg: scalar messages and the header."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Header:
    """``stamp`` is simulated time in seconds."""

    stamp: float = 0.0
    frame_id: str = ""


@dataclass
class Float64:
    data: float = 0.0


@dataclass
class Float32:
    data: float = 0.0


@dataclass
class Int32:
    data: int = 0


@dataclass
class Bool:
    data: bool = False


@dataclass
class String:
    data: str = ""


@dataclass
class ColorRGBA:
    """A colour, each channel in [0, 1]."""

    r: float = 0.0
    g: float = 0.0
    b: float = 0.0
    a: float = 0.0
