"""Writing a model in the NRP XML spelling: an ExD document and a BIBI document.

NRP elements are written as the NRP wrote them (default namespace, NRP schema order);
bibikit extensions go in the ``bk:`` namespace, named as in YAML: scalars and lists of
scalars become attributes, models child elements, lists of models repeated elements.
Only values that differ from the defaults are written, so a file stays as short as its input.
"""

from __future__ import annotations

from typing import Any

from lxml import etree
from pydantic import BaseModel

from bibikit.spec import model as m
from bibikit.spec.files import xml_parser
from bibikit.spec.introspect import shape_of
from bibikit.spec.versions import FORMAT_VERSION
from bibikit.spec.xml_names import (
    BIBI_NS,
    BK_NS,
    EXD_NS,
    FORMAT_ATTRIBUTE,
    POSE_ATTRS,
    XSI_NS,
    XSI_TYPE,
)

_PARSER = xml_parser()


def fmt(value: Any) -> str:
    """A scalar as attribute text that reads back to the same value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if value.is_integer() and abs(value) < 1e15:
            return str(int(value)) if value != 0 or str(value)[0] != "-" else "-0.0"
        return repr(value)
    if isinstance(value, m.NeuronRef):
        return value.text()
    return str(value)


def _changed(node: BaseModel) -> list[tuple[str, str, Any]]:
    """(spelled name, attribute name, value) of the fields that differ from their defaults."""
    out = []
    for name, field in type(node).model_fields.items():
        value = getattr(node, name)
        if not field.is_required():
            default = field.get_default(call_default_factory=True)
            if value == default:
                continue
        out.append((field.alias or name, name, value))
    return out


def _ext(tag: str) -> str:
    return f"{{{BK_NS}}}{tag}"


def write_generic(parent: etree._Element, tag: str, node: BaseModel) -> etree._Element:
    """Append ``node`` as a bibikit-namespace element ``tag`` under ``parent``."""
    el = etree.SubElement(parent, _ext(tag))
    fill_generic(el, node)
    return el


def fill_generic(el: etree._Element, node: BaseModel) -> None:
    """Write the fields of ``node`` as attributes and children of ``el``."""
    for spelled, name, value in _changed(node):
        if value is None:
            continue
        shape = shape_of(type(node).model_fields[name].annotation)
        if isinstance(value, BaseModel) and not isinstance(value, m.NeuronRef):
            write_generic(el, spelled, value)
        elif shape.kind == "models":
            for item in value:
                write_generic(el, spelled, item)
        elif isinstance(value, dict):
            child = etree.SubElement(el, _ext(spelled))
            for key, item in value.items():
                child.set(key, fmt(item))
        elif isinstance(value, (list, tuple)):
            el.set(spelled, " ".join(fmt(v) for v in value))
        else:
            el.set(spelled, fmt(value))


def _nrp(parent: etree._Element, ns: str, tag: str, text: Any = None) -> etree._Element:
    el = etree.SubElement(parent, f"{{{ns}}}{tag}")
    if text is not None:
        el.text = fmt(text)
    return el


def _attrs(el: etree._Element, node: BaseModel, mapping: dict[str, str]) -> None:
    """Set NRP attributes (NRP name → field) that are not None."""
    for xml_name, field in mapping.items():
        value = getattr(node, field)
        if value is not None:
            el.set(xml_name, fmt(value))


_NSMAP_EXD = {None: EXD_NS, "xsi": XSI_NS, "bk": BK_NS}
_NSMAP_BIBI = {None: BIBI_NS, "xsi": XSI_NS, "bk": BK_NS}


def exd_document(e: m.Experiment, bibi_src: str | None) -> bytes:
    """The ExD XML of ``e``; ``bibi_src`` replaces the BIBI reference when given."""
    root = etree.Element(f"{{{EXD_NS}}}ExD", nsmap=_NSMAP_EXD)
    root.set(f"{{{BK_NS}}}{FORMAT_ATTRIBUTE}", str(FORMAT_VERSION))
    _nrp(root, EXD_NS, "name", e.name)
    if e.thumbnail is not None:
        _nrp(root, EXD_NS, "thumbnail", e.thumbnail)
    _nrp(root, EXD_NS, "description", e.description)
    if e.tags:
        _nrp(root, EXD_NS, "tags", " ".join(e.tags))
    if e.timeout is not None:
        el = _nrp(root, EXD_NS, "timeout", e.timeout)
        if e.timeout_time is not None:
            el.set("time", e.timeout_time)
    for conf in e.configurations:
        _attrs(_nrp(root, EXD_NS, "configuration"), conf, {"type": "type", "src": "src"})
    if e.maturity is not None:
        _nrp(root, EXD_NS, "maturity", e.maturity)
    if e.environment is not None:
        env = _nrp(root, EXD_NS, "environmentModel")
        _attrs(env, e.environment, {"src": "src", "model": "model"})
        for pose in e.environment.robot_poses:
            _attrs(_nrp(env, EXD_NS, "robotPose"), pose, POSE_ATTRS)
        if e.environment.world is not None:
            write_generic(env, "world", e.environment.world)
    if e.visual_model is not None:
        vis = _nrp(root, EXD_NS, "visualModel")
        _attrs(vis, e.visual_model, {"src": "src", "scale": "scale"})
        if e.visual_model.visual_pose is not None:
            _attrs(_nrp(vis, EXD_NS, "visualPose"), e.visual_model.visual_pose, POSE_ATTRS)
    if e.skin_model is not None:
        _attrs(_nrp(root, EXD_NS, "skinModel"), e.skin_model, {"src": "src"})
    conf = e.bibi_conf
    if conf is not None or bibi_src is not None:
        el = _nrp(root, EXD_NS, "bibiConf")
        el.set("src", bibi_src if bibi_src is not None else conf.src)
        if conf is not None and conf.processes is not None:
            el.set("processes", fmt(conf.processes))
    for key, tag in (
        ("experiment_control", "experimentControl"),
        ("experiment_evaluation", "experimentEvaluation"),
    ):
        machines = getattr(e, key)
        if machines:
            group = _nrp(root, EXD_NS, tag)
            for sm in machines:
                el = _nrp(group, EXD_NS, "stateMachine")
                el.set(XSI_TYPE, "SMACHStateMachine")
                _attrs(el, sm, {"id": "id", "src": "src"})
    if e.camera_pose is not None:
        cam = _nrp(root, EXD_NS, "cameraPose")
        _attrs(
            _nrp(cam, EXD_NS, "cameraPosition"),
            e.camera_pose.camera_position,
            {"x": "x", "y": "y", "z": "z"},
        )
        _attrs(
            _nrp(cam, EXD_NS, "cameraLookAt"),
            e.camera_pose.camera_look_at,
            {"x": "x", "y": "y", "z": "z"},
        )
    if e.ros_launch is not None:
        _attrs(_nrp(root, EXD_NS, "rosLaunch"), e.ros_launch, {"src": "src"})
    if "seed" in e.model_fields_set or e.seed != 0:
        _nrp(root, EXD_NS, "rngSeed", e.seed)
    if e.physics_engine is not None:
        _nrp(root, EXD_NS, "physicsEngine", e.physics_engine)
    if e.gzbridge_settings is not None:
        gz = _nrp(root, EXD_NS, "gzbridgesettings")
        for name, value in e.gzbridge_settings:
            if value is not None:
                _nrp(gz, EXD_NS, name, value)
    if e.clone_date is not None:
        _nrp(root, EXD_NS, "cloneDate", e.clone_date)
    for name in ("events", "success"):
        if getattr(e, name) is not None:
            write_generic(root, name, getattr(e, name))
    return _serialise(root)


_SELECTOR = {"range": "Range", "list": "List", "population": "Population"}


def bibi_document(b: m.Bibi) -> bytes:
    """The BIBI XML of ``b``."""
    root = etree.Element(f"{{{BIBI_NS}}}bibi", nsmap=_NSMAP_BIBI)
    root.set(f"{{{BK_NS}}}{FORMAT_ATTRIBUTE}", str(FORMAT_VERSION))
    if "timestep" in b.model_fields_set or b.timestep != 20.0:
        _nrp(root, BIBI_NS, "timestep", b.timestep)
    if b.brain_model is not None:
        bm = _nrp(root, BIBI_NS, "brainModel")
        _attrs(bm, b.brain_model, {"model": "model"})
        if b.brain_model.file is not None:
            _nrp(bm, BIBI_NS, "file", b.brain_model.file)
        for sel in b.brain_model.populations:
            el = _nrp(bm, BIBI_NS, "populations")
            el.set("population", sel.population)
            el.set(XSI_TYPE, _SELECTOR[sel.type])
            if isinstance(sel, m.RangeSelector):
                _attrs(el, sel, {"from": "from_", "to": "to", "step": "step"})
            elif isinstance(sel, m.CountSelector):
                el.set("count", fmt(sel.count))
            else:
                for index in sel.elements:
                    _nrp(el, BIBI_NS, "element", index)
    if b.brain is not None:
        write_generic(root, "brain", b.brain)
    for body in b.bodies:
        el = _nrp(root, BIBI_NS, "bodyModel")
        if "robot_id" in body.model_fields_set or body.robot_id != "robot":
            el.set("robotId", body.robot_id)
        _attrs(el, body, {"model": "model", "isCustom": "is_custom"})
        if body.src is not None:
            el.text = body.src
        if body.robot is not None:
            write_generic(el, "robot", body.robot)
    if b.mode is not None:
        _nrp(root, BIBI_NS, "mode", b.mode)
    if b.ext_robot_controller is not None:
        _nrp(root, BIBI_NS, "extRobotController", b.ext_robot_controller)
    for conf in b.configurations:
        _attrs(_nrp(root, BIBI_NS, "configuration"), conf, {"type": "type", "src": "src"})
    for tf in b.transfer_functions:
        _write_tf(root, tf)
    for data_file in b.data_files:
        write_generic(root, "data_files", data_file)
    if b.recording is not None:
        write_generic(root, "recording", b.recording)
    return _serialise(root)


def _write_tf(root: etree._Element, tf: Any) -> None:
    if isinstance(tf, m.XmlTF):
        root.append(etree.fromstring(tf.xml.encode("utf-8"), _PARSER))
        return
    if isinstance(tf, m.PythonTF):
        el = _nrp(root, BIBI_NS, "transferFunction")
        el.set(XSI_TYPE, "PythonTransferFunction")
        _attrs(el, tf, {"src": "src"})
        if not tf.active:
            el.set("active", "false")
        if tf.priority:
            el.set("priority", fmt(tf.priority))
        if tf.on_error != "stop":
            el.set(f"{{{BK_NS}}}on_error", tf.on_error)
        if tf.code is not None:
            el.text = etree.CDATA(tf.code) if "]]>" not in tf.code else tf.code
        return
    el = etree.SubElement(root, _ext(tf.kind))
    fill_generic(el, tf)
    el.attrib.pop("kind", None)


def _serialise(root: etree._Element) -> bytes:
    _indent(root)
    return etree.tostring(root, xml_declaration=True, encoding="utf-8", pretty_print=False) + b"\n"


def _indent(root: etree._Element) -> None:
    """Indent child elements, leaving text content (inline code) untouched."""

    def walk(el: etree._Element, depth: int) -> None:
        children = [c for c in el if isinstance(c.tag, str)]
        if not children:
            return
        pad = "\n" + "  " * (depth + 1)
        if not (el.text and el.text.strip()):
            el.text = pad
        for child in children:
            walk(child, depth + 1)
            child.tail = pad
        children[-1].tail = "\n" + "  " * depth

    walk(root, 0)
