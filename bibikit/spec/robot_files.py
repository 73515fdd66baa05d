"""What a robot model file names: its links, joints and mesh files (URDF, SDF or MJCF).

Read with the same hardened XML parser as specs, so the spec can check the links and joints it
names exist and attach the meshes to recordings, without loading any physics. A URDF built on
an installed package's model (:mod:`bibikit.spec.urdf_overlay`) is read as assembled: the
world loads the same bytes.
"""

from __future__ import annotations

from dataclasses import dataclass

from lxml import etree

from bibikit.errors import UserError
from bibikit.spec.files import ReadFailure, read_capped, xml_parser
from bibikit.spec.library import ICUB_MODELS, ICUB_MODELS_HINT, installed_file
from bibikit.spec.urdf_overlay import OverlayError, assemble, overlay_base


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


class ModelUnavailable(UserError):
    """A robot model is built on a package's model that cannot be read (not installed)."""


def parse_robot(data: bytes) -> etree._Element:
    """The root element of a robot model; ``etree.XMLSyntaxError`` when it is not XML."""
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        raise etree.XMLSyntaxError("DOCTYPE and ENTITY declarations are not allowed", 0, 1, 1)
    return etree.fromstring(data, xml_parser())


def _installed(ref: str) -> bytes:
    path = installed_file(ref)
    if path is None:
        hint = ICUB_MODELS_HINT if ref.startswith(ICUB_MODELS) else None
        raise ModelUnavailable(f"the robot model is built on '{ref}', which is not a file of "
                               "an installed package", hint=hint)
    try:
        return read_capped(path)
    except ReadFailure as error:
        raise ModelUnavailable(f"the robot model's base '{ref}': {error}") from None


def model_root(data: bytes) -> etree._Element:
    """A robot model's root element, an overlay assembled (module docstring).

    Raises:
        etree.XMLSyntaxError: not XML (the model or its base).
        OverlayError: an overlay that cannot be assembled.
        ModelUnavailable: its base is not installed.
    """
    root = parse_robot(data)
    if overlay_base(root) is None:
        return root
    return assemble(root, _installed, parse_robot)


def read_robot(data: bytes) -> RobotFile:
    """Parse a robot model (:func:`model_root`)."""
    root = model_root(data)
    links = {el.get("name") for el in root.iter("link", "body") if el.get("name")}
    joints = {el.get("name") for el in root.iter("joint") if el.get("name")}
    meshes = [el.get("filename") for el in root.iter("mesh") if el.get("filename")]
    meshes += [el.text.strip() for el in root.iter("uri") if el.text and el.text.strip()]
    meshes += [el.get("file") for el in root.iter("mesh", "texture") if el.get("file")]
    return RobotFile(frozenset(links), frozenset(joints), tuple(sorted(set(meshes))))


__all__ = ["ModelUnavailable", "OverlayError", "RobotFile", "model_root", "parse_robot",
           "read_robot"]
