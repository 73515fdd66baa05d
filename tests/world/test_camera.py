"""The camera: frames at its own rate, what it sees of the world (a red screen where the
screen is, material changes, not its own robot), and the same pixels every time."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from bibikit.errors import UserError
from bibikit.world.world import World
from tests.world.helpers import PERIOD_NS, at_pose, husky_room_plan

CAMERA = "/husky/husky/camera"
SCREEN_Y = 2.44  # the right screen's y in the virtual room (NRP world file)


def _pixels(image) -> np.ndarray:
    return np.frombuffer(image.data, np.uint8).reshape(image.height, image.width, 3)


def _red(image) -> np.ndarray:
    """Which pixels are pure red (a glowing red material: green and blue exactly 0)."""
    pixels = _pixels(image).astype(int)
    return (pixels[:, :, 0] > 60) & (pixels[:, :, 1] == 0) & (pixels[:, :, 2] == 0)


def _frame(world: World):
    return world.cameras[0].render(world.time_ns)


@pytest.mark.parametrize("rate", [10.0, 30.0])
def test_frames_come_at_the_cameras_rate(rate: float) -> None:
    with World(husky_room_plan(rate=rate, width=16, height=12), seed=0) as world:
        periods = [0]
        seen = [CAMERA in world.sensor_messages()]
        for k in range(1, 51):
            world.advance(PERIOD_NS)
            periods.append(k)
            seen.append(CAMERA in world.sensor_messages())
    due = [round(i * 1e9 / rate) for i in range(100)]
    expected = [k == 0 or any((k - 1) * PERIOD_NS < t <= k * PERIOD_NS for t in due)
                for k in periods]
    assert seen == expected
    assert sum(seen) == (11 if rate == 10.0 else 31)


def test_an_image_is_rgb8_of_the_cameras_size() -> None:
    with World(husky_room_plan(width=40, height=30), seed=0) as world:
        image = world.sensor_messages()[CAMERA]
    assert (image.width, image.height, image.encoding, image.step) == (40, 30, "rgb8", 120)
    assert len(image.data) == 40 * 30 * 3
    assert image.header.frame_id == "camera" and image.header.stamp == 0.0


def test_the_red_screen_is_seen_where_it_is() -> None:
    with World(husky_room_plan(), seed=0) as world:
        world.set_material("right_vr_screen", "screen_glass", "Gazebo/RedGlow")
        at_pose(world, 0.0, 0.0, np.pi / 2)  # facing the right screen (+y)
        facing = _red(_frame(world))
        at_pose(world, 0.0, 0.0, np.pi / 2 + 0.5)  # turned left: the screen is on the right
        turned = _red(_frame(world))
        at_pose(world, 0.0, 0.0, -np.pi / 2)  # facing the left screen, still blue
        away = _red(_frame(world))
    half = facing.shape[1] // 2
    assert facing.sum() > 0.05 * facing.size
    assert abs(int(facing[:, :half].sum()) - int(facing[:, half:].sum())) < 0.1 * facing.sum()
    assert turned[:, half:].sum() > 3 * turned[:, :half].sum()
    assert turned[:, half:].sum() > 0
    assert away.sum() == 0


def test_a_material_change_shows_in_the_next_frame() -> None:
    with World(husky_room_plan(), seed=0) as world:
        at_pose(world, 0.0, 0.0, np.pi / 2)
        blue = _frame(world)
        world.set_material("right_vr_screen", "screen_glass", "Gazebo/RedGlow")
        red = _frame(world)
        world.set_material("right_vr_screen", "screen_glass", "Gazebo/BlueGlow")
        blue_again = _frame(world)
    assert _red(blue).sum() == 0 and _red(red).sum() > 0
    assert blue_again.data == blue.data


def test_the_camera_does_not_see_its_own_robot_unless_asked() -> None:
    # looking down at the robot from above its rear: the top plate is yellow (0.8, 0.8, 0)
    look_down = {"xyz": (-0.8, 0.0, 1.2), "rpy": (0.0, 0.9, 0.0)}

    def yellow(**changes: object) -> int:
        with World(husky_room_plan(**look_down, **changes), seed=0) as world:
            pixels = _pixels(_frame(world)).astype(int)
        return int(((pixels[:, :, 0] > 80) & (pixels[:, :, 0] == pixels[:, :, 1])
                    & (pixels[:, :, 2] == 0)).sum())

    assert yellow(sees_own_robot=True) > 100
    assert yellow() == 0


def test_frames_are_the_same_every_time() -> None:
    def frames() -> list[bytes]:
        with World(husky_room_plan(), seed=3) as world:
            world.set_material("left_vr_screen", "screen_glass", "Gazebo/RedGlow")
            out = []
            for _ in range(30):
                world.apply("/husky/husky/cmd_vel", _turn())
                world.advance(PERIOD_NS)
                image = world.sensor_messages().get(CAMERA)
                if image is not None:
                    out.append(image.data)
        return out

    first = frames()  # frames due at 0 (taken at 20 ms), 100, ..., 600 ms
    assert len(first) == 7 and first == frames()


def _turn():
    from bibikit.msgs.geometry import Twist, Vector3

    return Twist(angular=Vector3(z=1.0))


@pytest.mark.parametrize("changes, message", [
    ({"link": "mast"}, "camera 'camera' link 'mast' is not a link"),
    ({"horizontal_fov": 3.2}, "horizontal_fov must be below π"),
    ({"far": 0.01}, "far > near"),
    ({"rate": 0.0}, "camera 'camera' rate (Hz) must be > 0"),
])
def test_a_bad_camera_is_an_error_naming_it(changes: dict, message: str) -> None:
    plan = husky_room_plan(**changes)
    with pytest.raises(UserError) as error:
        World(dataclasses.replace(plan), seed=0)
    assert message in error.value.message
