"""gazebo_msgs/srv: the NRP's Gazebo services' request and response types.

Each service is a class holding its ``_request_class`` and ``_response_class`` (as rospy's
generated service classes do); requests and responses are dataclasses with the fields, in
the order, of the NRP's ``gazebo_msgs`` (positional calls of a proxy fill them in that order).
``/gazebo/spawn_sdf_entity`` and ``/gazebo/set_visual_properties`` are the NRP's own services.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from bibikit.msgs.gazebo import ModelState
from bibikit.msgs.geometry import Point, Pose, Twist, Wrench
from bibikit.msgs.rostime import Duration, Time
from bibikit.msgs.std import ColorRGBA, Header


@dataclass
class StatusResponse:
    """What most services answer: whether the call worked and, if not, why."""

    success: bool = False
    status_message: str = ""


@dataclass
class SetModelStateRequest:
    model_state: ModelState = field(default_factory=ModelState)


class SetModelStateResponse(StatusResponse):
    pass


@dataclass
class GetModelStateRequest:
    """``relative_entity_name``: ``world`` (or empty) or another model, whose frame the pose
    and twist are in."""

    model_name: str = ""
    relative_entity_name: str = ""


@dataclass
class GetModelStateResponse:
    header: Header = field(default_factory=Header)
    pose: Pose = field(default_factory=Pose)
    twist: Twist = field(default_factory=Twist)
    success: bool = False
    status_message: str = ""


@dataclass
class SpawnEntityRequest:
    """An SDF model (``entity_xml``) spawned as ``entity_name`` at ``initial_pose`` in
    ``reference_frame`` (the NRP's ``/gazebo/spawn_sdf_entity``)."""

    entity_name: str = ""
    entity_xml: str = ""
    robot_namespace: str = ""
    initial_pose: Pose = field(default_factory=Pose)
    reference_frame: str = ""


class SpawnEntityResponse(StatusResponse):
    pass


@dataclass
class SpawnModelRequest:
    """gazebo_ros's ``/gazebo/spawn_sdf_model``: the same as :class:`SpawnEntityRequest`."""

    model_name: str = ""
    model_xml: str = ""
    robot_namespace: str = ""
    initial_pose: Pose = field(default_factory=Pose)
    reference_frame: str = ""


class SpawnModelResponse(StatusResponse):
    pass


@dataclass
class DeleteModelRequest:
    model_name: str = ""


class DeleteModelResponse(StatusResponse):
    pass


@dataclass
class ApplyBodyWrenchRequest:
    """A wrench on ``body_name`` (``model::link``, or a model's only link by the model's
    name): force (N) and torque (N·m) in ``reference_frame`` (``world`` or empty, or a
    model's frame), the force acting at ``reference_point`` of that frame (m), from
    ``start_time`` (0: now) for ``duration`` (negative: until the run ends)."""

    body_name: str = ""
    reference_frame: str = ""
    reference_point: Point = field(default_factory=Point)
    wrench: Wrench = field(default_factory=Wrench)
    start_time: Time = field(default_factory=Time)
    duration: Duration = field(default_factory=Duration)


class ApplyBodyWrenchResponse(StatusResponse):
    pass


@dataclass
class SetVisualPropertiesRequest:
    """The NRP's visual change: ``property_name`` ``material:script:name`` gives the visual a
    Gazebo material (``property_value`` ``Gazebo/RedGlow``)."""

    model_name: str = ""
    link_name: str = ""
    visual_name: str = ""
    property_name: str = ""
    property_value: str = ""


class SetVisualPropertiesResponse(StatusResponse):
    pass


@dataclass
class GetWorldPropertiesRequest:
    pass


@dataclass
class GetWorldPropertiesResponse:
    sim_time: float = 0.0
    model_names: list[str] = field(default_factory=list)
    rendering_enabled: bool = True
    success: bool = False
    status_message: str = ""


@dataclass
class SetLightPropertiesRequest:
    light_name: str = ""
    diffuse: ColorRGBA = field(default_factory=ColorRGBA)
    attenuation_constant: float = 0.0
    attenuation_linear: float = 0.0
    attenuation_quadratic: float = 0.0


class SetLightPropertiesResponse(StatusResponse):
    pass


@dataclass
class GetLightPropertiesRequest:
    light_name: str = ""


@dataclass
class GetLightPropertiesResponse:
    diffuse: ColorRGBA = field(default_factory=ColorRGBA)
    attenuation_constant: float = 0.0
    attenuation_linear: float = 0.0
    attenuation_quadratic: float = 0.0
    success: bool = False
    status_message: str = ""


class Service:
    """A Gazebo service type: what a ``rospy.ServiceProxy`` is made with."""

    _type = ""
    _request_class: type = object
    _response_class: type = object


def _service(name: str, request: type, response: type) -> type[Service]:
    return type(name, (Service,), {"_type": f"gazebo_msgs/{name}", "_request_class": request,
                                   "_response_class": response,
                                   "__doc__": f"gazebo_msgs/srv/{name}."})


SetModelState = _service("SetModelState", SetModelStateRequest, SetModelStateResponse)
GetModelState = _service("GetModelState", GetModelStateRequest, GetModelStateResponse)
SpawnEntity = _service("SpawnEntity", SpawnEntityRequest, SpawnEntityResponse)
SpawnModel = _service("SpawnModel", SpawnModelRequest, SpawnModelResponse)
DeleteModel = _service("DeleteModel", DeleteModelRequest, DeleteModelResponse)
ApplyBodyWrench = _service("ApplyBodyWrench", ApplyBodyWrenchRequest, ApplyBodyWrenchResponse)
SetVisualProperties = _service("SetVisualProperties", SetVisualPropertiesRequest,
                               SetVisualPropertiesResponse)
GetWorldProperties = _service("GetWorldProperties", GetWorldPropertiesRequest,
                              GetWorldPropertiesResponse)
SetLightProperties = _service("SetLightProperties", SetLightPropertiesRequest,
                              SetLightPropertiesResponse)
GetLightProperties = _service("GetLightProperties", GetLightPropertiesRequest,
                              GetLightPropertiesResponse)

SERVICES: dict[str, type[Service]] = {
    "/gazebo/set_model_state": SetModelState,
    "/gazebo/get_model_state": GetModelState,
    "/gazebo/spawn_sdf_entity": SpawnEntity,
    "/gazebo/spawn_sdf_model": SpawnModel,
    "/gazebo/delete_model": DeleteModel,
    "/gazebo/apply_body_wrench": ApplyBodyWrench,
    "/gazebo/set_visual_properties": SetVisualProperties,
    "/gazebo/get_world_properties": GetWorldProperties,
    "/gazebo/set_light_properties": SetLightProperties,
    "/gazebo/get_light_properties": GetLightProperties,
}
"""The Gazebo services bibikit has, by name, with their types."""

SRV_NAMES = tuple(sorted({cls.__name__ for cls in SERVICES.values()}
                         | {c.__name__ for s in SERVICES.values()
                            for c in (s._request_class, s._response_class)}))
"""What ``gazebo_msgs.srv`` holds."""
