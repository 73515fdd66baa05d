"""A camera rendered headless by pybullet's TinyRenderer, published as sensor_msgs/Image (rgb8).

The camera renders at its own rate, not every control period: frame k is due at
round(k·1e9/rate) ns of simulated time, and a period that reaches one or more due frames
renders one image (of the world at the end of that period). Rendering costs what the scene
costs (a 160×120 frame of boxes ~3-6 ms here, and ~5-12 ms more for the Husky's meshes), so
by default the camera does not render the robot it sits on: the robot's visual shapes are made
transparent for the frame. Headless, with no camera that sees the robot, they stay
transparent (only cameras render); otherwise they are made transparent around each frame and
given back one colour per link (a link whose visuals differ in colour shows its first one's).
The image is the same either way, so a run with ``--gui`` sees what a headless one sees.
"""

from __future__ import annotations

import math

import numpy as np

from bibikit.msgs.sensor import Image
from bibikit.msgs.std import Header
from bibikit.simtime import NS_PER_S
from bibikit.world.body import Body
from bibikit.world.errors import WorldError, check_positive
from bibikit.world.plan import CameraPlan
from bibikit.world.pybullet_import import pybullet
from bibikit.world.rate import LinkSensor
from bibikit.world.rotation import matrix_from_quaternion, quaternion_from_euler

p = pybullet()

_HIDDEN = [0.0, 0.0, 0.0, 0.0]


def _check(plan: CameraPlan) -> None:
    where = plan.where
    for what, value in (("rate (Hz)", plan.rate), ("near (m)", plan.near),
                        ("far (m)", plan.far), ("horizontal_fov (rad)", plan.horizontal_fov)):
        check_positive(value, f"camera '{plan.name}' {what}", where)
    if plan.width < 1 or plan.height < 1 or plan.far <= plan.near:
        raise WorldError(
            f"camera '{plan.name}' needs a positive size and far > near, got "
            f"{plan.width}×{plan.height}, near {plan.near} m, far {plan.far} m"
            + (f" (defined at {where})" if where else "")
        )
    if plan.horizontal_fov >= math.pi:
        raise WorldError(f"camera '{plan.name}' horizontal_fov must be below π rad, got "
                         f"{plan.horizontal_fov}" + (f" (defined at {where})" if where else ""))


class CameraSensor(LinkSensor[CameraPlan]):
    """One camera fixed to a link of the robot.

    Args:
        plan: the camera.
        body: the robot carrying it.
        keep_hidden: hide the robot once for good (headless, when no camera sees it), not
            around each frame.
    """

    def __init__(self, plan: CameraPlan, body: Body, keep_hidden: bool) -> None:
        _check(plan)
        super().__init__(plan, body, "camera")
        self._offset = (list(plan.xyz), list(quaternion_from_euler(*plan.rpy)))
        aspect = plan.width / plan.height
        vertical_fov = 2.0 * math.atan(math.tan(plan.horizontal_fov / 2.0) / aspect)
        self._projection = p.computeProjectionMatrixFOV(
            math.degrees(vertical_fov), aspect, plan.near, plan.far,
            physicsClientId=body.client)
        self._colours = self._link_colours() if not plan.sees_own_robot else {}
        self._toggle = bool(self._colours) and not keep_hidden
        if keep_hidden:
            self._show(hidden=True)
        self.frames_rendered = 0

    def _link_colours(self) -> dict[int, list[float]]:
        """Each robot link's colour (the first of its visual shapes)."""
        colours: dict[int, list[float]] = {}
        for shape in p.getVisualShapeData(self._body.id, physicsClientId=self._body.client):
            colours.setdefault(shape[1], list(shape[7]))
        return colours

    def _show(self, hidden: bool) -> None:
        for link, colour in self._colours.items():
            p.changeVisualShape(self._body.id, link, rgbaColor=_HIDDEN if hidden else colour,
                                physicsClientId=self._body.client)

    def read(self, time_ns: int) -> Image | None:
        """A new frame if one is due at ``time_ns`` (the frames skipped over are dropped),
        else None."""
        return self.render(time_ns) if self._rate.take(time_ns) else None

    def render(self, time_ns: int) -> Image:
        """The image the camera sees now."""
        plan, body = self.plan, self._body
        frame = body.frame(self._link)
        eye, orientation = p.multiplyTransforms(frame.position, frame.orientation,
                                                *self._offset)
        rotation = matrix_from_quaternion(orientation)
        forward, up = rotation[:, 0], rotation[:, 2]
        view = p.computeViewMatrix(list(eye), (np.array(eye) + forward).tolist(), up.tolist(),
                                   physicsClientId=body.client)
        if self._toggle:
            self._show(hidden=True)
        try:
            _, _, pixels, _, _ = p.getCameraImage(
                plan.width, plan.height, view, self._projection, shadow=0,
                renderer=p.ER_TINY_RENDERER, flags=p.ER_NO_SEGMENTATION_MASK,
                physicsClientId=body.client)
        finally:
            if self._toggle:
                self._show(hidden=False)
        rgb = np.asarray(pixels, dtype=np.uint8).reshape(plan.height, plan.width, 4)[:, :, :3]
        self.frames_rendered += 1
        return Image(
            header=Header(stamp=time_ns / NS_PER_S, frame_id=plan.name),
            height=plan.height, width=plan.width, encoding="rgb8", is_bigendian=0,
            step=3 * plan.width, data=rgb.tobytes(),
        )
