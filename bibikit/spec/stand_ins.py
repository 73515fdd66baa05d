"""Stand-ins for the models NRP experiments name from the NRP Models repository.

An NRP BIBI names its robot as ``husky_model/model.sdf`` and its ExD names a Gazebo world as
``virtual_room/virtual_room.sdf``; those files lived in the NRP's Models repository, which
bibikit does not have and pybullet could not load. bibikit runs a stand-in of its own for the
names in :data:`STAND_INS`: a robot of its library (sensors and actuators with the NRP's
topics) or a world of its library (the same models, named as the NRP named them). A spec may
change a stand-in: a ``bk:robot`` without a ``model`` (or a ``bk:world``) on an NRP body (or
environment) gives the fields that replace the stand-in's, e.g.
``--set bibi.bodies.0.robot.sensors.camera.width=80``.

The stand-ins are files, read here without running anything: a robot's is
``robots/<robot>/<name>.yaml`` (a ``robot:`` mapping in the spec's YAML spelling, its ``model``
relative to the robot's folder), a world's ``bibikit/spec/worlds/<name>.yaml`` (a ``world:``
mapping; ``extends: <other>.yaml`` beside it starts from that world, its models followed by
these).
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ValidationError

from bibikit.errors import UserError
from bibikit.spec import model as m
from bibikit.spec.library import ROBOTS_PACKAGE, WORLDS_LIBRARY, robots_root, worlds_root


@dataclass(frozen=True)
class StandIn:
    """What bibikit runs for one NRP model name.

    Args:
        nrp: the name as NRP files write it.
        kind: ``robot`` (a bodyModel) or ``world`` (an environmentModel).
        file: the stand-in's file in the library (``<robot>/<file>`` or ``<file>``).
        note: what the stand-in is, for messages and the manifest.
        namespace: a robot's: the robot id its file's topics are written for (``/<id>/...``);
            a body with another robot id gets them under ``/<its id>/``, as the NRP put each
            robot's topics under its robot id.
        needs_no: the NRP external robot controllers (BIBI ``extRobotController``) this
            stand-in does not need, with why.
    """

    nrp: str
    kind: Literal["robot", "world"]
    file: str
    note: str
    namespace: str = ""
    needs_no: tuple[tuple[str, str], ...] = ()

    @property
    def library_name(self) -> str:
        """How recordings name the stand-in's file (``bibikit.robots/...``)."""
        package = ROBOTS_PACKAGE if self.kind == "robot" else WORLDS_LIBRARY
        return f"{package}/{self.file}"

    @property
    def path(self) -> Path:
        """The stand-in's file."""
        root = robots_root() if self.kind == "robot" else worlds_root()
        return root.joinpath(*self.file.split("/"))

    def manifest(self) -> dict[str, str]:
        """The stand-in as the run's manifest records it."""
        return {"nrp": self.nrp, "kind": self.kind, "bibikit": self.library_name,
                "note": self.note}


_ROOM = "the virtual room: floor, walls and the screens left_vr_screen and right_vr_screen"
STAND_INS: dict[str, StandIn] = {
    stand_in.nrp: stand_in
    for stand_in in (
        StandIn("husky_model/model.sdf", "robot", "clearpath_husky/husky.yaml",
                "pybullet's Husky with the NRP Husky's topics (/husky/husky/cmd_vel, "
                "/husky/husky/camera, /husky/joint_states)", "husky"),
        StandIn("p3dx/pioneer3dx.sdf", "robot", "adept_pioneer3dx/p3dx.yaml",
                "a Pioneer 3-DX at the real robot's dimensions, without meshes or sonars, with "
                "the NRP Pioneer's topics (/robot/cmd_vel, /robot/p3dx/laser/scan, /robot/odom, "
                "/robot/joint_states)", "robot"),
        StandIn("icub_model/model.sdf", "robot", "iit_icub/icub.yaml",
                "icub-models' iCub (iCubGazeboV2_5, from the installed package: pip install "
                "'bibikit[icub]') with the NRP's eyes and eye cameras, fixed at its root, on "
                "the NRP 3 topics (/icub/<joint>/pos and /vel, eye_version, eye_vergence, "
                "/icub/joints, /icub/icub_model/left_eye_camera/image_raw and right); no "
                "hands, skin, force-torque or IMU sensors, camera noise or Gazebo PIDs",
                "icub"),
        StandIn("mouse_v1_model/model.sdf", "robot", "hbp_mouse/mouse_v1.yaml",
                "a life-size mouse body and head with the NRP mouse's head joint "
                "(/mouse/mouse_head_joint/cmd_pos) and eye cameras "
                "(/mouse/mouse_left_eye/mouse/left_eye, right); no legs, tail or soft skin",
                "mouse"),
        StandIn("mouse_v2_model/model.sdf", "robot", "hbp_mouse/mouse_v2.yaml",
                "the life-size mouse of mouse_v1_model with v2's camera /camera/image_raw; "
                "none of v2's leg, spine and tail joints", "mouse",
                (("mouse_v2_model/mousev2_ext_controller.sh",
                  "the NRP's prototype docked controller of v2's legs (a Docker container); "
                  "the stand-in has no legs to move"),)),
        StandIn("cdp1_mouse_w_sled/model.sdf", "robot", "hbp_mouse/cdp1_mouse_w_sled.yaml",
                "the mouse on the CDP1 sled (prismatic joint cdp1_msled::world_sled, "
                "/mouse/cdp1_msled__world_sled/cmd_pos); no muscles", "mouse"),
        StandIn("arm_robot/arm_robot.sdf", "robot", "fzi_hollie_arm/arm_robot.yaml",
                "the Hollie arm on a pedestal, its seven joints hollie_real_left_arm_<n>_joint "
                "and hand position-controlled (/robot/<joint>/cmd_pos, /robot/joint_states); "
                "boxes and cylinders, not the NRP's meshes", "robot"),
        StandIn("arm_robot/arm_robot_gripper.sdf", "robot", "fzi_hollie_arm/arm_robot_gripper.yaml",
                "the Hollie arm of arm_robot/arm_robot.sdf, its hand's nine finger joints "
                "commanded like the arm's", "robot"),
        StandIn("arm_robot_force/arm_robot_force.sdf", "robot",
                "fzi_hollie_arm/arm_robot_force.yaml",
                "the Hollie arm of arm_robot/arm_robot.sdf with its joint states on "
                "/joint_states; no joint effort service", "robot"),
        StandIn("virtual_room/virtual_room.sdf", "world", "virtual_room.yaml", _ROOM),
        StandIn("virtual_room_lausanne/virtual_room.sdf", "world", "virtual_room.yaml",
                _ROOM + ", as for virtual_room/virtual_room.sdf"),
        StandIn("empty_world/empty_world.sdf", "world", "empty_world.yaml", "a ground plane"),
        *(StandIn(name, "world", "virtual_room_tracking_icub.yaml",
                  _ROOM + ", and the iCub tracking experiments' green disc 'Target' in front "
                  "of the right screen")
          for name in ("virtual_room_lausanne/virtual_room_tracking_icub.sdf",
                       "virtual_room_tracking_icub.sdf")),
        StandIn("spacebotcup_world_labyrinth/spacebotcup_world.sdf", "world",
                "spacebotcup_labyrinth.yaml",
                "a corridor labyrinth through demo_husky_sbc's hot spots with the lamps "
                "future_lamp_0 to future_lamp_7 (visual screen_glass), on a floor at 0.94 m; "
                "not the SpaceBotCup terrain, whose mesh bibikit does not have"),
        StandIn("mooc_arena/mooc_arena.sdf", "world", "mooc_arena.yaml",
                "a 10 m square arena (model mooc_arena: four walls 0.5 m high), no obstacles"),
        StandIn("mouse_ymaze_world/mouse_lab.sdf", "world", "mouse_ymaze.yaml",
                "a mouse-size Y-maze (model ymaze) whose two forward arms end in the screens "
                "left_vr_screen and right_vr_screen (visual screen_glass), on a floor at "
                "z = -1.5 m; the rest of the lab is left out"),
    )
}
"""NRP model name → stand-in."""

MISSING: dict[str, str] = {
    "lauron_model/model.sdf": "the Lauron hexapod",
    "biologylab_world/biologylab.sdf": "the biology lab of the mouse demos",
}
"""NRP models of the public corpus bibikit has no stand-in for, with what they are."""


EXTERNAL_CONTROLLERS: dict[str, str] = {
    "lauron_model/lauron_ext_controller.sh":
        "Lauron walks by it: a ROS node the NRP started beside its simulation, which turns "
        "the robot's cmd_vel into the gait of its six legs",
}
"""NRP external robot controllers bibikit knows, with what they did."""


def external_controller_problem(bibi: m.Bibi) -> tuple[str, str] | None:
    """(message, hint) when the BIBI names an external robot controller (a shell script the
    NRP started with the experiment) that none of its bodies' stand-ins does without; None
    when there is none, or the stand-in needs none."""
    script = bibi.ext_robot_controller
    if not script:
        return None
    for body in bibi.bodies:
        found = stand_in(body.src, "robot")
        if found is not None and script in dict(found.needs_no):
            return None
    what = EXTERNAL_CONTROLLERS.get(script)
    why = f" ({what})" if what else ""
    return (f"the BIBI's external robot controller '{script}'{why} is a program outside the "
            "simulation; bibikit runs no program a spec names and has no stand-in for it, so "
            "it cannot run the robot as the NRP did",
            "drive the robot from transfer functions and bibikit's actuators instead (a "
            "bk:robot with diff_drive or joint actuators, docs/spec.md)")


def stand_in(ref: str | None, kind: Literal["robot", "world"]) -> StandIn | None:
    """The stand-in of an NRP model name, if bibikit has one of that kind. A zipped NRP
    model (``husky_zipped/husky_model.zip``, the folder ``husky_model/`` packed) is the model
    of the folder it packs (``husky_model/model.sdf``)."""
    ref = ref or ""
    if kind == "robot" and ref.endswith(".zip"):
        ref = f"{ref.rsplit('/', 1)[-1].removesuffix('.zip')}/model.sdf"
    found = STAND_INS.get(ref)
    return found if found is not None and found.kind == kind else None


def missing_message(ref: str, kind: Literal["robot", "world"]) -> tuple[str, str]:
    """(message, hint) for an NRP model bibikit has no stand-in for."""
    what = MISSING.get(ref)
    named = f" ({what})" if what else ""
    known = ", ".join(s.nrp for s in STAND_INS.values() if s.kind == kind)
    if kind == "robot":
        hint = ("give the body a bk:robot with a URDF, SDF or MJCF model of your own "
                f"(docs/spec.md, Bodies); stand-ins: {known}")
    else:
        hint = ("give the environment a bk:world (ground, walls, static models; "
                f"docs/spec.md); stand-ins: {known}")
    return f"bibikit's model library has no stand-in for the NRP {kind} '{ref}'{named}", hint


@functools.cache
def _library_yaml(path: Path) -> Any:
    """A library file's content, read once a process (bibikit's own files, which a run and
    its checks each read): PyYAML's C safe loader where it has one."""
    import yaml

    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(path.read_text(encoding="utf-8"), Loader=loader)  # noqa: S506 (safe)


def stand_in_data(found: StandIn) -> dict[str, Any]:
    """The stand-in's mapping (``robot`` or ``world``) as its file holds it; a robot's
    ``model`` is made a library reference (``clearpath_husky/husky.urdf``)."""
    data = copy.deepcopy(_library_yaml(found.path))
    if not isinstance(data, dict) or not isinstance(data.get(found.kind), dict):
        raise UserError(f"{found.library_name} holds no '{found.kind}:' mapping")
    content: dict[str, Any] = data[found.kind]
    if found.kind == "world" and data.get("extends"):
        base = stand_in_data(StandIn(found.nrp, "world", str(data["extends"]), found.note))
        models = [*base.get("models", []), *content.get("models", [])]
        content = {**merged(base, content), "models": models}
    if found.kind == "robot":
        folder = found.file.split("/")[0]
        content = {**content, "model": f"{folder}/{content['model']}"}
    return content


def merged(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``override``'s entries replacing its own, mappings merged key by key
    (lists are replaced whole)."""
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merged(out[key], value)
        else:
            out[key] = value
    return out


def given_fields(node: BaseModel) -> dict[str, Any]:
    """The fields a spec wrote in ``node`` (defaults left out), as plain data."""
    return node.model_dump(mode="json", exclude_unset=True)


@dataclass(frozen=True)
class Resolved:
    """A body's robot or an environment's world as bibikit runs it.

    Args:
        node: the robot (``m.Robot``) or world (``m.World``); None when there is none.
        stand_in: the stand-in it was built from, if any.
    """

    node: Any
    stand_in: StandIn | None = None


def in_namespace(data: Any, old: str, new: str) -> Any:
    """``data`` with every ``topic`` under ``/<old>/`` moved under ``/<new>/``; a moved
    topic's ``aliases`` (an older NRP's names, from when it ran one robot) are dropped, so that
    two robots do not publish on one topic."""
    if isinstance(data, list):
        return [in_namespace(item, old, new) for item in data]
    if not isinstance(data, dict):
        return data
    out = {key: in_namespace(value, old, new) for key, value in data.items()}
    topic = out.get("topic")
    if isinstance(topic, str) and topic.startswith(f"/{old}/"):
        out["topic"] = f"/{new}/{topic.removeprefix(f'/{old}/')}"
        out.pop("aliases", None)
    return out


def _with_stand_in(found: StandIn, given: BaseModel | None, cls: type[BaseModel],
                   robot_id: str = "") -> Resolved:
    data = stand_in_data(found)
    if found.namespace and robot_id and robot_id != found.namespace:
        data = in_namespace(data, found.namespace, robot_id)
    if given is not None:
        data = merged(data, given_fields(given))
    try:
        return Resolved(cls.model_validate(data), found)
    except ValidationError as error:
        raise UserError(f"the stand-in {found.library_name} with the spec's changes is not a "
                        f"valid {found.kind}: {error.errors()[0]['msg']}") from None


def body_robot(body: m.Body) -> Resolved:
    """The robot of ``body``: its own ``robot`` when that names a model, else the stand-in of
    its NRP ``src`` (its topics under the body's robot id, changed by a model-less
    ``robot``), else none."""
    if body.robot is not None and body.robot.model is not None:
        return Resolved(body.robot)
    found = stand_in(body.src, "robot")
    if found is None:
        return Resolved(None)
    return _with_stand_in(found, body.robot, m.Robot, body.robot_id)


def environment_world(environment: m.Environment | None) -> Resolved:
    """The world of ``environment``: the stand-in of its NRP ``src`` (changed by its
    ``world``) when bibikit has one, else its own ``world`` (or none)."""
    if environment is None:
        return Resolved(None)
    found = stand_in(environment.src, "world")
    if found is None:
        return Resolved(environment.world)
    return _with_stand_in(found, environment.world, m.World)
