"""Static models: built at their poses, listed in the model states with the robot, and their
visuals' materials changed by name (errors naming what exists)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from bibikit.world.errors import WorldError
from bibikit.world.plan import ShapePlan, StaticModelPlan
from bibikit.world.world import World
from bibikit.msgs.geometry import Twist, Vector3
from tests.world.helpers import PERIOD_NS, at_pose, husky_room_plan


def test_model_states_list_every_model_then_the_robot() -> None:
    plan = husky_room_plan()
    with World(plan, seed=0) as world:
        world.advance(PERIOD_NS)
        states = world.sensor_messages()["/gazebo/model_states"]
        base, _ = world.base_pose()
    assert states.name == [m.name for m in plan.models] + ["husky"]
    screen = states.pose[states.name.index("right_vr_screen")]
    assert (screen.position.x, screen.position.y, screen.position.z) == (0.0, 2.44, 0.65)
    left = states.pose[states.name.index("left_vr_screen")].orientation
    assert math.isclose(2 * math.atan2(left.z, left.w), 3.14159, abs_tol=1e-9)
    husky = states.pose[-1].position
    assert (husky.x, husky.y, husky.z) == tuple(float(v) for v in base)


def test_a_static_model_collides() -> None:
    wall = StaticModelPlan("wall", (ShapePlan("block", "box", (0.2, 2.0, 1.0)),), xyz=(1.2, 0, 0.5))
    plan = dataclasses.replace(husky_room_plan(), models=(wall,))
    with World(plan, seed=0) as world:
        at_pose(world, 0.0, 0.0, 0.0)
        for _ in range(150):  # 3 s at 1 m/s towards a wall 1.1 m ahead of the chassis front
            world.apply("/husky/husky/cmd_vel", Twist(linear=Vector3(x=1.0)))
            world.advance(PERIOD_NS)
        x = float(world.base_pose()[0][0])
    assert 0.3 < x < 1.1 - 0.5  # stopped by the wall (its face at 1.1 m, the bumper 0.5 m ahead)


@pytest.mark.parametrize("model, visual, material, message, hint", [
    ("right_screen", "screen_glass", "Gazebo/RedGlow", "the world has no model 'right_screen'",
     "did you mean 'right_vr_screen'?"),
    ("right_vr_screen", "glass", "Gazebo/RedGlow", "model 'right_vr_screen' has no visual "
     "'glass'", "visuals: screen, screen_glass"),
    ("right_vr_screen", "screen_glass", "Gazebo/RedGlo", "unknown material 'Gazebo/RedGlo'",
     "did you mean 'Gazebo/RedGlow'?"),
])
def test_a_material_change_names_what_exists(model: str, visual: str, material: str,
                                             message: str, hint: str) -> None:
    with World(husky_room_plan(), seed=0) as world, pytest.raises(WorldError) as error:
        world.set_material(model, visual, material)
    assert error.value.message == message
    assert hint in error.value.hint


def test_two_models_of_one_name_are_an_error() -> None:
    plan = husky_room_plan()
    plan = dataclasses.replace(plan, models=(*plan.models, plan.models[-1]))
    with pytest.raises(WorldError, match="two static models are named 'screensupport_1'"):
        World(plan, seed=0)
