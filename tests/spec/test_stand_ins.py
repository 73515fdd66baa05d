"""NRP model names get bibikit's stand-ins: said by validate, changed by a spec's partial
bk:robot or bk:world, refused clearly where the library has none; state machines are checked
with ast against the state library and the stand-in world."""

from __future__ import annotations

from pathlib import Path

import pytest

from bibikit.errors import UserError
from bibikit.runtime.compile import compile_spec
from bibikit.spec import SpecError, load, validate
from bibikit.spec.stand_ins import STAND_INS, body_robot, environment_world, stand_in_data

from .conftest import NRP_MINI

EXC = """
<ExD xmlns="http://schemas.humanbrainproject.eu/SP10/2014/ExDConfig"
     xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xmlns:bk="https://bibikit.dev/ns/1">
  <name>x</name>
  <environmentModel src="{world}">{extra}</environmentModel>
  <bibiConf src="x.bibi"/>{control}
</ExD>
"""
BIBI = """
<bibi xmlns="http://schemas.humanbrainproject.eu/SP10/2014/BIBI">
  <bodyModel robotId="husky">{robot}</bodyModel>
</bibi>
"""
MACHINE = """
<experimentControl>
  <stateMachine xsi:type="SMACHStateMachine" id="screens" src="m.exd"/>
</experimentControl>"""


def _spec(write, robot="husky_model/model.sdf", world="virtual_room/virtual_room.sdf",
          extra="", machine: str | None = None) -> Path:
    write("x.bibi", BIBI.format(robot=robot))
    if machine is not None:
        write("m.exd", machine)
    return write("x.exc", EXC.format(world=world, extra=extra,
                                     control=MACHINE if machine is not None else ""))


def test_every_stand_in_file_is_a_valid_robot_or_world() -> None:
    from bibikit.spec import model as m

    for name, found in STAND_INS.items():
        body = m.Body(src=name) if found.kind == "robot" else None
        resolved = (body_robot(body) if body else environment_world(m.Environment(src=name)))
        assert resolved.stand_in is found and resolved.node is not None


def test_validate_names_the_stand_ins_and_attaches_them(write) -> None:
    spec = load(_spec(write))
    notes = [d.message for d in spec.warnings]
    assert any(n.startswith("NRP robot model 'husky_model/model.sdf': bibikit runs its "
                            "stand-in bibikit.robots/clearpath_husky/husky.yaml") for n in notes)
    assert any(n.startswith("NRP world 'virtual_room/virtual_room.sdf': bibikit runs its "
                            "stand-in bibikit.worlds/virtual_room.yaml") for n in notes)
    plan = compile_spec(spec, duration_s=1.0)
    assert [s["bibikit"] for s in plan.origin.stand_ins] == [
        "bibikit.robots/clearpath_husky/husky.yaml", "bibikit.worlds/virtual_room.yaml"]
    assert plan.world.robot.robot_id == "husky"
    assert plan.world.cameras[0].topic == "/husky/husky/camera"
    assert "right_vr_screen" in [model.name for model in plan.world.models]


def test_a_spec_changes_a_stand_in_field_by_field(write) -> None:
    path = _spec(write, extra='<bk:world physics_step="2"/>')
    spec = load(path, overrides=["bibi.bodies.0.robot.sensors.camera.width=80",
                                 "bibi.bodies.0.robot.sensors.camera.height=60"])
    camera = compile_spec(spec, duration_s=1.0).world.cameras[0]
    assert (camera.width, camera.height, camera.rate, camera.topic) == (
        80, 60, 10.0, "/husky/husky/camera")
    world = compile_spec(spec, duration_s=1.0).world
    room = stand_in_data(STAND_INS["virtual_room/virtual_room.sdf"])
    assert world.physics_step_ms == 2.0 != room["physics_step"]
    assert [model.name for model in world.models] == [model["name"] for model in room["models"]]


def test_a_bad_change_is_a_diagnostic_at_the_override(write) -> None:
    with pytest.raises(SpecError) as error:
        load(_spec(write), overrides=["bibi.bodies.0.robot.sensors.camera.width=0"])
    rendered = [d.render() for d in error.value.diagnostics if d.severity == "error"]
    assert len(rendered) == 1 and rendered[0].startswith(
        "--set bibi.bodies.0.robot.sensors.camera.width=0:1:1: error:")


def test_a_model_less_robot_needs_a_stand_in(write) -> None:
    write("x.bibi", '<bibi xmlns="http://schemas.humanbrainproject.eu/SP10/2014/BIBI" '
          'xmlns:bk="https://bibikit.dev/ns/1"><bodyModel><bk:robot base_link="a"/>'
          '</bodyModel></bibi>')
    path = write("x.exc", EXC.format(world="empty_world/empty_world.sdf", extra="", control=""))
    messages = [d.message for d in validate(path) if d.severity == "error"]
    assert messages == ["a bk:robot without a model needs an NRP bodyModel bibikit has a "
                        "stand-in for"]


@pytest.mark.parametrize("robot, world, message, hint", [
    ("nao_model/model.sdf", "empty_world/empty_world.sdf",
     "bibikit's model library has no stand-in for the NRP robot 'nao_model/model.sdf'",
     "give the body a bk:robot with a URDF, SDF or MJCF model"),
    ("husky_model/model.sdf", "biologylab_world/biologylab.sdf",
     "bibikit's model library has no stand-in for the NRP world "
     "'biologylab_world/biologylab.sdf' (the biology lab of the mouse demos)",
     "give the environment a bk:world"),
])
def test_a_model_without_stand_in_is_refused_by_name(write, robot, world, message, hint) -> None:
    spec = load(_spec(write, robot=robot, world=world))
    assert [d for d in spec.warnings if d.message == f"{message}: bibikit run will fail"]
    with pytest.raises(UserError) as error:
        compile_spec(spec, duration_s=1.0)
    assert error.value.message == message and error.value.hint.startswith(hint)


RED = ("import smach\nfrom hbp_nrp_excontrol.nrp_states import SetMaterialColorServiceState\n"
       "sm = smach.StateMachine(outcomes=['F'])\nwith sm:\n"
       "    smach.StateMachine.add('R', SetMaterialColorServiceState({model!r}, 'body', "
       "{visual!r}, {material!r}), transitions={{'succeeded': 'F', 'aborted': 'F', "
       "'preempted': 'F'}})\n")


@pytest.mark.parametrize("names, message", [
    (("right_vr_screen", "screen_glass", "Gazebo/RedGlow"), None),
    (("right_screen", "screen_glass", "Gazebo/RedGlow"), "the world has no model 'right_screen'"),
    (("right_vr_screen", "glass", "Gazebo/RedGlow"),
     "model 'right_vr_screen' has no visual 'glass'"),
    (("right_vr_screen", "screen_glass", "Gazebo/Redglow"), "unknown material 'Gazebo/Redglow'"),
])
def test_a_material_state_names_a_model_visual_and_material(write, names, message) -> None:
    model, visual, material = names
    path = _spec(write, machine=RED.format(model=model, visual=visual, material=material))
    found = [d for d in validate(path) if "state machine" in d.message]
    if message is None:
        assert found == []
    else:
        assert [(d.file.endswith("m.exd"), d.line, d.severity, d.message) for d in found] == [
            (True, 5, "warning", f"state machine 'screens': {message}: bibikit run will fail")]


def test_state_machine_problems_are_errors_in_a_spec_meant_for_bibikit(write) -> None:
    code = ("import smach_ros\nfrom gazebo_msgs.srv import SetLightProperties\n"
            "from smach import Concurrence\n")
    path = _spec(write, extra="<bk:world/>", machine=code)
    found = [(d.line, d.severity, d.message) for d in validate(path)
             if "state machine" in d.message]
    assert found == [
        (1, "error", "state machine 'screens': the file defines no state machine 'sm'"),
        (3, "error", "state machine 'screens': state 'smach.Concurrence' is not in bibikit's "
                     "state library"),
    ]


def test_the_mini_experiments_state_machines_validate() -> None:
    for exc in ("braitenberg_red.exc", "room_default.exc"):
        assert not [d for d in validate(NRP_MINI / exc) if "state machine" in d.message]


def test_declarative_transfer_functions_see_the_stand_ins_topics(write) -> None:
    write("x.bibi", '<bibi xmlns="http://schemas.humanbrainproject.eu/SP10/2014/BIBI" '
          'xmlns:bk="https://bibikit.dev/ns/1"><bodyModel robotId="husky">'
          'husky_model/model.sdf</bodyModel><bk:signal name="s">'
          '<bk:terms topic="/husky/husky/cmd_vel" field="angular.z"/>'
          '<bk:terms topic="/husky/cmd_vel" field="angular.z"/></bk:signal></bibi>')
    path = write("x.exc", EXC.format(world="empty_world/empty_world.sdf", extra="", control=""))
    errors = [(d.message, d.hint) for d in validate(path) if d.severity == "error"]
    assert errors == [("unknown topic '/husky/cmd_vel'", "did you mean '/husky/husky/cmd_vel'?")]
