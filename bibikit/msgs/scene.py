"""What a 3D view draws: the visual shapes of the robot's links and of the world's static
objects (plain values, so the world can describe them and the recorder encode them)."""

from __future__ import annotations

from dataclasses import dataclass

WORLD_FRAME = "world"
"""The fixed frame link poses and static objects are expressed in."""


@dataclass(frozen=True)
class VisualShape:
    """One visual shape.

    Args:
        frame: the frame it is fixed in (a link's name, or ``world``).
        kind: ``box``, ``sphere``, ``cylinder`` (axis along z) or ``mesh``.
        size: full extents x, y, z (m) of the box, sphere or cylinder; a mesh's scale.
        position: its origin in ``frame`` (m).
        orientation: quaternion x, y, z, w in ``frame``.
        rgba: colour, each 0–1.
        mesh: a mesh file's bytes and media type (``model/stl``, ``model/obj``, ...).
    """

    frame: str
    kind: str
    size: tuple[float, float, float]
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)
    mesh: tuple[bytes, str] | None = None
