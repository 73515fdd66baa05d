"""Models spawned at run time from an SDF string (the NRP's ``/gazebo/spawn_sdf_entity``).

The SDF is untrusted input, parsed like a spec: no DTD, no entities, no network, a size cap.
A model is one or more ``<link>``s, each a rigid body of its own (joints between spawned links
are refused): its ``<inertial>`` (mass (kg), inertia (kg·m²), pose), its ``<collision>`` and
``<visual>`` shapes (``box`` size, ``sphere`` radius, ``cylinder`` radius and length, or a
``mesh``: an ``.obj`` or ``.stl`` file, ``scale``), poses as SDF writes them (x y z roll pitch
yaw, in the model's frame), colours from a Gazebo material name (``Gazebo/Green``) or a
``<diffuse>`` colour, ``<gravity>``, and ``<static>`` for a model that does not move. A mesh is
read only from inside the spec's folder (a relative path) or bibikit's model library
(``model://<robot>/<file>``): nothing else, no ``file://``, no absolute path.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from lxml import etree

from bibikit.spec.files import EscapesRoot, resolve_ref, xml_parser
from bibikit.spec.library import robots_root
from bibikit.vocabulary import GAZEBO_MATERIALS

MAX_SDF_CHARS = 1_000_000
MESH_SUFFIXES = (".obj", ".stl")
Pose6 = tuple[float, float, float, float, float, float]


class SpawnError(ValueError):
    """The SDF cannot be spawned; the message says why (the service answers it)."""


@dataclass(frozen=True)
class Geometry:
    """One shape: ``kind`` box | sphere | cylinder | mesh; ``size`` the box's extents, the
    sphere's radius, the cylinder's (radius, length) (m), or a mesh's scale; ``mesh`` its
    file."""

    kind: str
    size: tuple[float, ...]
    mesh: Path | None = None


@dataclass(frozen=True)
class Shape:
    """A collision or visual shape of a link, at ``pose`` in the link's frame."""

    name: str
    geometry: Geometry
    pose: Pose6 = (0.0,) * 6
    rgba: tuple[float, float, float, float] = (0.7, 0.7, 0.7, 1.0)


@dataclass(frozen=True)
class Link:
    """A spawned link: ``pose`` in the model's frame, its inertial (mass (kg), principal
    frame pose in the link's frame, inertia tensor (ixx, ixy, ixz, iyy, iyz, izz), kg·m²)."""

    name: str
    pose: Pose6
    mass: float
    inertial_pose: Pose6
    inertia: tuple[float, float, float, float, float, float]
    collisions: tuple[Shape, ...] = ()
    visuals: tuple[Shape, ...] = ()
    gravity: bool = True


@dataclass(frozen=True)
class ModelDescription:
    """A model to spawn: its links, and whether it is ``static`` (never moves)."""

    name: str
    links: tuple[Link, ...]
    pose: Pose6 = (0.0,) * 6
    static: bool = False
    meshes: tuple[Path, ...] = field(default=())


def _numbers(el: etree._Element | None, count: int, what: str,
             default: tuple[float, ...] | None = None) -> tuple[float, ...]:
    if el is None or not (el.text or "").strip():
        if default is None:
            raise SpawnError(f"<{what}> is missing")
        return default
    try:
        values = tuple(float(v) for v in el.text.split())
    except ValueError:
        raise SpawnError(f"<{what}> '{el.text.strip()}' is not {count} numbers") from None
    if len(values) != count or any(v != v or abs(v) == float("inf") for v in values):
        raise SpawnError(f"<{what}> '{el.text.strip()}' is not {count} finite numbers")
    return values


def _pose(el: etree._Element) -> Pose6:
    return _numbers(el.find("pose"), 6, "pose", (0.0,) * 6)  # type: ignore[return-value]


def parse_sdf(text: str, name: str, spec_root: Path | None) -> ModelDescription:
    """The model an SDF string describes, named ``name`` (or the SDF's own name).

    Raises:
        SpawnError: not SDF, a model bibikit cannot build, or a mesh outside the allowed
            folders.
    """
    if len(text) > MAX_SDF_CHARS:
        raise SpawnError(f"the SDF is {len(text)} characters, over the {MAX_SDF_CHARS} limit")
    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise SpawnError("DOCTYPE and ENTITY declarations are not allowed in a spawned SDF")
    try:
        root = etree.fromstring(text.strip().encode("utf-8"), xml_parser(remove_comments=True))
    except etree.XMLSyntaxError as error:
        raise SpawnError(f"the SDF is not valid XML: {error}") from None
    model = root if root.tag == "model" else root.find("model")
    if model is None:
        raise SpawnError("the SDF holds no <model>")
    if model.find("joint") is not None or model.find("include") is not None:
        raise SpawnError("bibikit spawns models of unjointed links only (no <joint>, no "
                         "<include>)")
    links = tuple(_link(el, spec_root) for el in model.findall("link"))
    if not links:
        raise SpawnError("the model has no <link>")
    static = (model.findtext("static") or "").strip().lower() in ("1", "true")
    meshes = tuple(s.geometry.mesh for link in links for s in (*link.collisions, *link.visuals)
                   if s.geometry.mesh is not None)
    return ModelDescription(name or model.get("name", ""), links, _pose(model), static, meshes)


def _link(el: etree._Element, spec_root: Path | None) -> Link:
    name = el.get("name", "link")
    inertial = el.find("inertial")
    mass, inertial_pose, inertia = 1.0, (0.0,) * 6, (1.0, 0.0, 0.0, 1.0, 0.0, 1.0)
    if inertial is not None:
        mass = _numbers(inertial.find("mass"), 1, "mass", (1.0,))[0]
        inertial_pose = _pose(inertial)
        tensor = inertial.find("inertia")
        if tensor is not None:
            inertia = tuple(_numbers(tensor.find(k), 1, k, (d,))[0] for k, d in (
                ("ixx", 1.0), ("ixy", 0.0), ("ixz", 0.0), ("iyy", 1.0), ("iyz", 0.0),
                ("izz", 1.0)))  # type: ignore[assignment]
    if mass <= 0:
        raise SpawnError(f"link '{name}' has mass {mass} kg; a spawned link needs a positive "
                         "mass (make the model <static> instead)")
    gravity = (el.findtext("gravity") or "true").strip().lower() not in ("0", "false")
    return Link(name, _pose(el), mass, inertial_pose, inertia,
                tuple(_shape(s, spec_root) for s in el.findall("collision")),
                tuple(_shape(s, spec_root) for s in el.findall("visual")), gravity)


def _shape(el: etree._Element, spec_root: Path | None) -> Shape:
    name = el.get("name", el.tag)
    geometry = el.find("geometry")
    kind = next((c for c in geometry if isinstance(c.tag, str)), None) if geometry is not None \
        else None
    if kind is None:
        raise SpawnError(f"{el.tag} '{name}' has no <geometry>")
    if kind.tag == "box":
        found = Geometry("box", _numbers(kind.find("size"), 3, "size"))
    elif kind.tag == "sphere":
        found = Geometry("sphere", _numbers(kind.find("radius"), 1, "radius"))
    elif kind.tag == "cylinder":
        found = Geometry("cylinder", (_numbers(kind.find("radius"), 1, "radius")[0],
                                      _numbers(kind.find("length"), 1, "length")[0]))
    elif kind.tag == "mesh":
        found = Geometry("mesh", _numbers(kind.find("scale"), 3, "scale", (1.0, 1.0, 1.0)),
                         _mesh_file((kind.findtext("uri") or "").strip(), spec_root))
    else:
        raise SpawnError(f"{el.tag} '{name}' has a <{kind.tag}>; bibikit spawns box, sphere, "
                         "cylinder and mesh shapes")
    if any(v <= 0 for v in found.size):
        raise SpawnError(f"{el.tag} '{name}': its {kind.tag}'s sizes must be positive")
    return Shape(name, found, _pose(el), _colour(el.find("material")))


def _colour(material: etree._Element | None) -> tuple[float, float, float, float]:
    if material is None:
        return (0.7, 0.7, 0.7, 1.0)
    named = (material.findtext("script/name") or "").strip()
    if named:
        if named not in GAZEBO_MATERIALS:
            raise SpawnError(f"unknown material '{named}'; materials: "
                             f"{', '.join(GAZEBO_MATERIALS)}")
        return GAZEBO_MATERIALS[named]
    for key in ("diffuse", "ambient"):
        if material.find(key) is not None:
            r, g, b, a = _numbers(material.find(key), 4, key)
            return (r, g, b, a)
    return (0.7, 0.7, 0.7, 1.0)


def _mesh_file(uri: str, spec_root: Path | None) -> Path:
    """The mesh file a spawned SDF names: ``model://<robot>/<file>`` in the robot library,
    or a path relative to the spec's folder."""
    if not uri.lower().endswith(MESH_SUFFIXES):
        raise SpawnError(f"mesh '{uri}': bibikit spawns .obj and .stl meshes")
    if uri.startswith("model://"):
        parts = PurePosixPath(uri.removeprefix("model://")).parts
        if len(parts) < 2 or ".." in parts:
            raise SpawnError(f"mesh '{uri}' is not a file of bibikit's model library")
        path = robots_root().joinpath(*parts)
    elif "://" in uri or spec_root is None:
        raise SpawnError(f"mesh '{uri}': a spawned model's meshes come from the spec's folder "
                         "(a relative path) or bibikit's model library (model://<robot>/...)")
    else:
        try:
            path = resolve_ref(spec_root, spec_root, uri).path
        except EscapesRoot as escape:
            raise SpawnError(f"mesh '{uri}': {escape}") from None
    if not path.is_file():
        raise SpawnError(f"mesh '{uri}' does not exist")
    return path
