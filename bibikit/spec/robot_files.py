"""What a robot model file names: its links, joints and mesh files (URDF, SDF or MJCF).

Read with the same hardened XML parser as specs, so the spec can check the links and joints it
names exist and attach the meshes to recordings, without loading any physics.
"""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree


@dataclass(frozen=True)
class RobotFile:
    """Names found in a robot model.

    Args:
        links: link (URDF/SDF) or body (MJCF) names.
        joints: joint names.
        meshes: mesh and texture file references, as written.
    """

    links: frozenset[str]
    joints: frozenset[str]
    meshes: tuple[str, ...]


def read_robot(data: bytes) -> RobotFile:
    """Parse a robot model; ``etree.XMLSyntaxError`` when it is not XML."""
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise etree.XMLSyntaxError("DOCTYPE and ENTITY declarations are not allowed", 0, 1, 1)
    parser = etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False
    )
    root = etree.fromstring(data, parser)
    links = {el.get("name") for el in root.iter("link", "body") if el.get("name")}
    joints = {el.get("name") for el in root.iter("joint") if el.get("name")}
    meshes = [el.get("filename") for el in root.iter("mesh") if el.get("filename")]
    meshes += [el.text.strip() for el in root.iter("uri") if el.text and el.text.strip()]
    meshes += [el.get("file") for el in root.iter("mesh", "texture") if el.get("file")]
    return RobotFile(frozenset(links), frozenset(joints), tuple(sorted(set(meshes))))
