"""Gazebo SDF files as NRP-core experiments use them, read as data (nothing is loaded).

A Gazebo engine names a world file and model files. bibikit reads from them what its world
can build and what NRP-core's plugins make into datapacks: each model's pose, whether it is
static, its links (pose, box/cylinder/sphere geometry with its Gazebo material, the mesh files
it names), its joints, its camera sensors, and the NRP plugins (camera, joint controller with
each joint's PID and target type, link and model state). Poses are ``x y z roll pitch yaw``
in the parent's frame (SDF 1.7's ``relative_to`` frames are not followed). Parsing is safe:
no DTD, no entities, no network.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from lxml import etree

from bibikit.spec.files import xml_parser

Pose = tuple[float, float, float, float, float, float]
ZERO: Pose = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
CAMERA_PLUGIN = "CameraControllerPlugin"
JOINT_PLUGIN = "JointControllerPlugin"
LINK_PLUGIN = "LinkControllerPlugin"
MODEL_PLUGIN = "ModelControllerPlugin"
NRP_PLUGIN_PREFIXES = ("NRPGazeboGrpc", "NRPGazeboJSON")


class SdfError(ValueError):
    """An SDF file bibikit cannot read (not XML, or a value that is not a number)."""


@dataclass(frozen=True)
class Shape:
    """A box (x y z), cylinder (radius length) or sphere (radius) of a link (m), or a mesh.

    Args:
        role: ``collision`` or ``visual``.
        geometry: ``box``, ``cylinder``, ``sphere``, ``mesh``, ``plane`` (others: their tag).
        material: the Gazebo material script name, if any.
        uri: a mesh's file.
    """

    name: str
    role: str
    geometry: str
    size: tuple[float, ...] = ()
    pose: Pose = ZERO
    material: str | None = None
    uri: str | None = None


@dataclass(frozen=True)
class Camera:
    """A camera sensor on a link: its pose in the link frame, image, field of view (rad),
    clipping (m) and rate (Hz); ``nrp`` when NRP-core's camera plugin makes it a datapack."""

    name: str
    link: str
    pose: Pose = ZERO
    width: int = 320
    height: int = 240
    horizontal_fov: float = 1.047
    near: float = 0.1
    far: float = 100.0
    rate: float = 30.0
    nrp: bool = False


@dataclass(frozen=True)
class Link:
    """A link: its pose in the model frame and its shapes."""

    name: str
    pose: Pose = ZERO
    shapes: tuple[Shape, ...] = ()


@dataclass(frozen=True)
class Joint:
    """A joint between two links, with its effort limit (N or N·m) if the file gives one."""

    name: str
    kind: str
    parent: str
    child: str
    effort: float | None = None


@dataclass(frozen=True)
class JointControl:
    """One joint of NRP-core's joint controller plugin: PID gains and the target type
    (``position`` or ``velocity``)."""

    joint: str
    kind: str
    p: float = 0.0
    i: float = 0.0
    d: float = 0.0
    target: float = 0.0


@dataclass(frozen=True)
class Model:
    """A model of a world or a model file."""

    name: str
    pose: Pose = ZERO
    static: bool = False
    links: tuple[Link, ...] = ()
    joints: tuple[Joint, ...] = ()
    cameras: tuple[Camera, ...] = ()
    joint_controls: tuple[JointControl, ...] = ()
    link_states: bool = False
    model_state: bool = False
    include: str | None = None
    """``<include>``'s URI: the model is another file (``model://name``), not read here."""

    @property
    def meshes(self) -> tuple[str, ...]:
        """Every mesh file its shapes name."""
        return tuple(sorted({s.uri for link in self.links for s in link.shapes if s.uri}))


@dataclass(frozen=True)
class SdfFile:
    """What one SDF file holds: its models, and for a world its physics step (s), gravity
    (m/s²) and the elements bibikit leaves out."""

    models: tuple[Model, ...]
    world: bool = False
    physics_step: float | None = None
    gravity: tuple[float, float, float] | None = None
    left_out: tuple[str, ...] = field(default_factory=tuple)


def _numbers(text: str | None, count: int, what: str) -> tuple[float, ...]:
    parts = (text or "").split()
    try:
        values = tuple(float(part) for part in parts)
    except ValueError:
        raise SdfError(f"{what} '{text}' is not {count} numbers") from None
    if len(values) != count:
        raise SdfError(f"{what} '{text}' is not {count} numbers")
    return values


def pose_of(text: str | None, what: str = "pose") -> Pose:
    """An SDF pose text (``x y z roll pitch yaw``; empty: zero)."""
    if text is None or not text.strip():
        return ZERO
    return _numbers(text, 6, what)  # type: ignore[return-value]


def _float(element: etree._Element | None, path: str, default: float) -> float:
    text = element.findtext(path) if element is not None else None
    if text is None or not text.strip():
        return default
    return _numbers(text, 1, path)[0]


def _geometry(element: etree._Element | None) -> tuple[str, tuple[float, ...], str | None]:
    if element is None or not len(element):
        return "none", (), None
    shape = element[0]
    tag = shape.tag if isinstance(shape.tag, str) else "none"
    if tag == "box":
        return tag, _numbers(shape.findtext("size"), 3, "box size"), None
    if tag == "cylinder":
        return tag, (_float(shape, "radius", 1.0), _float(shape, "length", 1.0)), None
    if tag == "sphere":
        return tag, (_float(shape, "radius", 1.0),), None
    if tag == "mesh":
        return tag, (), (shape.findtext("uri") or "").strip() or None
    return tag, (), None


def _shapes(link: etree._Element) -> tuple[Shape, ...]:
    shapes = []
    for role in ("collision", "visual"):
        for element in link.findall(role):
            geometry, size, uri = _geometry(element.find("geometry"))
            material = element.findtext("material/script/name")
            shapes.append(Shape(element.get("name", role), role, geometry, size,
                                pose_of(element.findtext("pose"), f"{role} pose"),
                                material.strip() if material else None, uri))
    return tuple(shapes)


def _camera(sensor: etree._Element, link: str) -> Camera:
    camera = sensor.find("camera")
    nrp = any(_plugin_kind(plugin) == CAMERA_PLUGIN for plugin in sensor.findall("plugin"))
    return Camera(
        name=sensor.get("name", "camera"), link=link,
        pose=pose_of(sensor.findtext("pose"), "camera pose"),
        width=int(_float(camera, "image/width", 320)),
        height=int(_float(camera, "image/height", 240)),
        horizontal_fov=_float(camera, "horizontal_fov", 1.047),
        near=_float(camera, "clip/near", 0.1), far=_float(camera, "clip/far", 100.0),
        rate=_float(sensor, "update_rate", 30.0), nrp=nrp)


def _plugin_kind(plugin: etree._Element) -> str | None:
    """Which NRP-core plugin a ``<plugin>`` is (``CameraControllerPlugin``, ...), if one."""
    filename = (plugin.get("filename") or "").removesuffix(".so").removeprefix("lib")
    for prefix in NRP_PLUGIN_PREFIXES:
        if filename.startswith(prefix):
            return filename[len(prefix):]
    return None


def _joint_controls(plugin: etree._Element) -> tuple[JointControl, ...]:
    controls = []
    for element in plugin:
        if not isinstance(element.tag, str):
            continue
        values = {key: _numbers(element.get(key, "0"), 1, f"{element.tag} {key}")[0]
                  for key in ("P", "I", "D", "Target")}
        controls.append(JointControl(element.tag, (element.get("Type") or "position").lower(),
                                     values["P"], values["I"], values["D"], values["Target"]))
    return tuple(controls)


def _model(element: etree._Element) -> Model:
    name = element.get("name", "model")
    links, cameras = [], []
    for link in element.findall("link"):
        link_name = link.get("name", "link")
        links.append(Link(link_name, pose_of(link.findtext("pose"), "link pose"), _shapes(link)))
        cameras += [_camera(s, link_name) for s in link.findall("sensor")
                    if s.get("type") in ("camera", "depth")]
    joints = []
    for joint in element.findall("joint"):
        effort = joint.findtext("axis/limit/effort")
        joints.append(Joint(joint.get("name", "joint"), joint.get("type", "revolute"),
                            (joint.findtext("parent") or "").strip(),
                            (joint.findtext("child") or "").strip(),
                            _numbers(effort, 1, "effort")[0] if effort else None))
    kinds = {_plugin_kind(p): p for p in element.findall("plugin")}
    controls = _joint_controls(kinds[JOINT_PLUGIN]) if JOINT_PLUGIN in kinds else ()
    static = (element.findtext("static") or "0").strip().lower() in ("1", "true")
    return Model(name, pose_of(element.findtext("pose"), f"model '{name}' pose"), static,
                 tuple(links), tuple(joints), tuple(cameras), controls,
                 LINK_PLUGIN in kinds, MODEL_PLUGIN in kinds)


def _include(element: etree._Element) -> Model:
    uri = (element.findtext("uri") or "").strip()
    name = (element.findtext("name") or "").strip() or uri.removeprefix("model://")
    return Model(name, pose_of(element.findtext("pose"), "include pose"),
                 static=(element.findtext("static") or "0").strip() in ("1", "true"),
                 include=uri)


def read_sdf(data: bytes) -> SdfFile:
    """The models of an SDF file (a world's, or a model file's).

    Raises:
        SdfError: when it is not SDF bibikit can read.
    """
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise SdfError("DOCTYPE and ENTITY declarations are not allowed")
    try:
        root = etree.fromstring(data, xml_parser(remove_comments=True))
    except etree.XMLSyntaxError as error:
        raise SdfError(f"not XML: {error}") from None
    world = root.find("world") if root.tag == "sdf" else (root if root.tag == "world" else None)
    holder = world if world is not None else root
    models = [_model(m) for m in holder.findall("model")]
    models += [_include(i) for i in holder.findall("include")]
    if world is None:
        if root.tag == "model":
            models = [_model(root)]
        return SdfFile(tuple(models))
    step = world.findtext("physics/max_step_size")
    gravity = world.findtext("gravity")
    left_out = sorted({child.tag for child in world if isinstance(child.tag, str)
                       and child.tag not in ("model", "include", "physics", "gravity",
                                             "plugin")})
    return SdfFile(tuple(models), True, _numbers(step, 1, "max_step_size")[0] if step else None,
                   _numbers(gravity, 3, "gravity") if gravity else None,  # type: ignore[arg-type]
                   tuple(left_out))
