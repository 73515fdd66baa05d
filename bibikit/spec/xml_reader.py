"""Reading the NRP XML spelling (``.exc``, ``.bibi``) into plain data with a source map.

Untrusted input: lxml runs with entities unresolved, no DTD, no network and no huge trees,
so XXE and entity-expansion documents are refused. Prefixed and default namespaces and any
child order are accepted. NRP elements are mapped to the model's YAML names here; elements
and attributes of the bibikit extension namespace already carry them and are read
generically, guided by the model's field types.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from lxml import etree
from pydantic import BaseModel

from bibikit.spec import model as m
from bibikit.spec.diagnostics import Diagnostic, Location, did_you_mean, make
from bibikit.spec.files import xml_parser
from bibikit.spec.introspect import field_names, literal_value, shape_of
from bibikit.spec.sourcemap import Parsed, PathKey, SourceMap, dotted
from bibikit.spec.versions import FORMAT_KEY
from bibikit.spec.xml_columns import attribute_start, tag_start
from bibikit.spec.xml_names import (
    BIBI_NS,
    BIBI_TF_KINDS,
    BK_NS,
    BODY_MODEL_ATTRIBUTES,
    EXD_NS,
    FORMAT_ATTRIBUTE,
    NRP_BIBI,
    NRP_EXD,
    POSE_ATTRS,
    XSI_NS,
    XSI_TYPE,
)


class _Reader:
    """State of reading one document: the file name, its lines (for columns), findings."""

    def __init__(self, file: str, text: str):
        self.file = file
        self.lines = text.splitlines()
        self.where = SourceMap()
        self.problems: list[Diagnostic] = []

    # ------------------------------------------------------------------ locations
    def loc(self, el: etree._Element) -> Location:
        line = el.sourceline or 1
        local = etree.QName(el).localname
        text = self.lines[line - 1] if 0 < line <= len(self.lines) else ""
        found = tag_start(text, local)
        return Location(self.file, line, found + 1 if found is not None else 1)

    def attr_loc(self, el: etree._Element, name: str) -> Location:
        start = el.sourceline or 1
        for line in range(start, min(start + 40, len(self.lines) + 1)):
            found = attribute_start(self.lines[line - 1], name)
            if found is not None:
                return Location(self.file, line, found + 1)
        return self.loc(el)

    def error(self, where: Location, path: PathKey, message: str, hint: str | None = None):
        self.problems.append(make(where, dotted(path), message, hint))

    # ------------------------------------------------------------------ helpers
    def text(self, el: etree._Element) -> str:
        return (el.text or "").strip()

    def attrs(
        self, el: etree._Element, path: PathKey, mapping: dict[str, str], skip: tuple[str, ...] = ()
    ) -> dict[str, Any]:
        """NRP attributes renamed by ``mapping``; unknown ones are reported."""
        out: dict[str, Any] = {}
        for qname, value in el.attrib.items():
            q = etree.QName(qname)
            if q.namespace == XSI_NS and q.localname in ("type", "schemaLocation"):
                continue
            if q.localname in skip:
                continue
            if q.namespace == BK_NS and q.localname in mapping.values():
                key = q.localname
            elif q.namespace is None and q.localname in mapping:
                key = mapping[q.localname]
            else:
                self.error(
                    self.attr_loc(el, q.localname),
                    path,
                    f"unknown attribute '{q.localname}' on <{etree.QName(el).localname}>",
                    did_you_mean(q.localname, mapping),
                )
                continue
            out[key] = value
            self.where.add(path + (key,), self.attr_loc(el, q.localname))
        return out

    def unknown_element(self, el: etree._Element, path: PathKey, valid: list[str]) -> None:
        q = etree.QName(el)
        known = (EXD_NS, BIBI_NS, BK_NS)
        where = "" if q.namespace in known else f" in namespace '{q.namespace}'"
        self.error(
            self.loc(el),
            path,
            f"unknown element <{q.localname}>{where}",
            did_you_mean(q.localname, valid),
        )

    # ------------------------------------------------------------------ generic (extension)
    def generic(self, el: etree._Element, cls: type[BaseModel], path: PathKey) -> dict[str, Any]:
        """An element of the bibikit namespace read as a model of type ``cls``."""
        self.where.add(path, self.loc(el))
        names = field_names(cls)
        out: dict[str, Any] = {}
        for qname, value in el.attrib.items():
            q = etree.QName(qname)
            if q.namespace is not None:
                continue
            key = q.localname
            self.where.add(path + (key,), self.attr_loc(el, key))
            field = cls.model_fields.get(names.get(key, ""))
            if field is not None and shape_of(field.annotation).kind == "scalars":
                out[key] = value.split()
            else:
                out[key] = value
        for child in el:
            if not isinstance(child.tag, str):
                continue
            key = etree.QName(child).localname
            if etree.QName(child).namespace != BK_NS or key not in names:
                self.unknown_element(child, path, list(names))
                continue
            shape = shape_of(cls.model_fields[names[key]].annotation)
            if shape.kind == "models":
                items = out.setdefault(key, [])
                index = len(items)
                self.where.add(path + (key, index), self.loc(child))
                items.append(
                    self.generic(child, self.choose(shape.models, child), path + (key, index))
                )
            elif shape.kind in ("model", "choice"):
                out[key] = self.generic(child, self.choose(shape.models, child), path + (key,))
            elif shape.kind == "dict":
                self.where.add(path + (key,), self.loc(child))
                out[key] = {etree.QName(a).localname: v for a, v in child.attrib.items()}
                for a in child.attrib:
                    name = etree.QName(a).localname
                    self.where.add(path + (key, name), self.attr_loc(child, name))
            else:
                self.where.add(path + (key,), self.loc(child))
                value = child.text or ""
                out[key] = value.split() if shape.kind == "scalars" else value
        return out

    def choose(
        self, candidates: tuple[type[BaseModel], ...], el: etree._Element
    ) -> type[BaseModel]:
        if len(candidates) == 1:
            return candidates[0]
        keys = set(el.attrib) | {etree.QName(c).localname for c in el if isinstance(c.tag, str)}
        for cls in candidates:
            for name in field_names(cls):
                value = literal_value(cls, name)
                if value is not None and el.get(name) == value:
                    return cls
        for cls in candidates:
            if keys and keys <= set(field_names(cls)):
                return cls
        return candidates[0]


def _localname(el: etree._Element) -> str:
    return etree.QName(el).localname


def _elements(root: etree._Element) -> Iterator[tuple[etree._Element, str | None, str]]:
    """The element children of ``root`` as (element, namespace, local name)."""
    for el in root:
        if isinstance(el.tag, str):
            q = etree.QName(el)
            yield el, q.namespace, q.localname


def parse_xml(data: bytes, file: str) -> Parsed:
    """Parse an ExD or BIBI document; the data has the shape ``{"experiment": ...}`` or
    ``{"bibi": ...}``."""
    text = data.decode("utf-8", errors="replace")
    reader = _Reader(file, text)
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        reader.error(
            Location(file, _line_of(data, b"<!"), 1),
            (),
            "DOCTYPE and ENTITY declarations are not allowed in spec files",
            "remove the <!DOCTYPE ...> block; specs never need entities",
        )
        return Parsed(None, reader.where, reader.problems)
    try:
        root = etree.fromstring(data, xml_parser(remove_comments=True, remove_pis=True))
    except etree.XMLSyntaxError as error:
        line, column = error.position if error.position else (1, 1)
        reader.error(Location(file, line or 1, (column or 0) + 1), (), f"XML syntax: {error.msg}")
        return Parsed(None, reader.where, reader.problems)
    q = etree.QName(root)
    if q.localname == "ExD" and q.namespace == EXD_NS:
        reader.where.add(("experiment",), reader.loc(root))
        data = {"experiment": _read_exd(reader, root)}
        return Parsed(_with_format(reader, root, data), reader.where, reader.problems)
    if q.localname == "bibi" and q.namespace == BIBI_NS:
        reader.where.add(("bibi",), reader.loc(root))
        data = {"bibi": _read_bibi(reader, root)}
        return Parsed(_with_format(reader, root, data), reader.where, reader.problems)
    reader.error(
        reader.loc(root),
        (),
        f"root element <{q.localname}> in namespace '{q.namespace}' is neither an NRP ExD "
        "nor a BIBI",
        f'use <ExD xmlns="{EXD_NS}"> or <bibi xmlns="{BIBI_NS}">',
    )
    return Parsed(None, reader.where, reader.problems)


def _with_format(r: _Reader, root: etree._Element, data: dict[str, Any]) -> dict[str, Any]:
    """``data`` with the document's format version (``bk:format`` on the root), if given."""
    version = root.get(f"{{{BK_NS}}}{FORMAT_ATTRIBUTE}")
    if version is not None:
        data[FORMAT_KEY] = version
        r.where.add((FORMAT_KEY,), r.attr_loc(root, FORMAT_ATTRIBUTE))
    return data


def _line_of(data: bytes, needle: bytes) -> int:
    return data[: max(data.find(needle), 0)].count(b"\n") + 1


# ---------------------------------------------------------------------- ExD
_POINT_ATTRS = {"x": "x", "y": "y", "z": "z"}


_EXD_EXTENSIONS: dict[str, type[BaseModel]] = {"events": m.Events, "success": m.Success}
"""The bibikit elements of an ExD, read generically into their models."""


def _read_exd(r: _Reader, root: etree._Element) -> dict[str, Any]:
    base: PathKey = ("experiment",)
    out: dict[str, Any] = {}
    r.attrs(root, base, {}, skip=(FORMAT_ATTRIBUTE,))
    for el, namespace, name in _elements(root):
        if namespace == BK_NS:
            if name not in _EXD_EXTENSIONS:
                r.unknown_element(el, base, list(_EXD_EXTENSIONS))
                continue
            out[name] = r.generic(el, _EXD_EXTENSIONS[name], base + (name,))
            continue
        if namespace != EXD_NS or name not in NRP_EXD:
            r.unknown_element(el, base, list(NRP_EXD) + [f"bk:{n}" for n in _EXD_EXTENSIONS])
            continue
        key = NRP_EXD[name]
        path = base + (key,)
        where = r.loc(el)
        if key not in ("configurations",):
            r.where.add(path, where)
        if name in ("name", "thumbnail", "maturity", "physicsEngine", "cloneDate"):
            r.attrs(el, path, {})
            out[key] = r.text(el) if name != "name" else (el.text or "").strip()
        elif name == "description":
            r.attrs(el, path, {})
            out[key] = (el.text or "").strip()
        elif name == "tags":
            r.attrs(el, path, {})
            out[key] = (el.text or "").split()
        elif name == "timeout":
            got = r.attrs(el, path, {"time": "timeout_time"})
            out[key] = r.text(el)
            if "timeout_time" in got:
                out["timeout_time"] = got["timeout_time"]
                r.where.add(base + ("timeout_time",), r.attr_loc(el, "time"))
        elif name == "rngSeed":
            r.attrs(el, path, {})
            out[key] = r.text(el)
        elif name == "configuration":
            items = out.setdefault(key, [])
            r.where.add(path + (len(items),), where)
            items.append(r.attrs(el, path + (len(items),), {"src": "src", "type": "type"}))
        elif name == "environmentModel":
            out[key] = _read_environment(r, el, path)
        elif name == "visualModel":
            got = r.attrs(el, path, {"src": "src", "scale": "scale"})
            for child in el:
                if _localname(child) == "visualPose":
                    r.where.add(path + ("visual_pose",), r.loc(child))
                    got["visual_pose"] = r.attrs(child, path + ("visual_pose",), POSE_ATTRS)
                else:
                    r.unknown_element(child, path, ["visualPose"])
            out[key] = got
        elif name in ("skinModel", "rosLaunch"):
            out[key] = r.attrs(el, path, {"src": "src"})
        elif name == "bibiConf":
            out[key] = r.attrs(el, path, {"src": "src", "processes": "processes"})
        elif name in ("experimentControl", "experimentEvaluation"):
            r.attrs(el, path, {})
            items = []
            for child in el:
                if _localname(child) != "stateMachine":
                    r.unknown_element(child, path, ["stateMachine"])
                    continue
                item_path = path + (len(items),)
                r.where.add(item_path, r.loc(child))
                kind = _xsi_type(child)
                if kind != "SMACHStateMachine":
                    r.error(
                        r.attr_loc(child, "type"),
                        item_path,
                        f"unknown state machine type '{kind}'",
                        "valid: 'SMACHStateMachine'",
                    )
                items.append(r.attrs(child, item_path, {"id": "id", "src": "src"}))
            out[key] = items
        elif name == "cameraPose":
            r.attrs(el, path, {})
            got: dict[str, Any] = {}
            for child in el:
                cname = _localname(child)
                if cname in ("cameraPosition", "cameraLookAt"):
                    ckey = "camera_position" if cname == "cameraPosition" else "camera_look_at"
                    r.where.add(path + (ckey,), r.loc(child))
                    got[ckey] = r.attrs(child, path + (ckey,), _POINT_ATTRS)
                else:
                    r.unknown_element(child, path, ["cameraPosition", "cameraLookAt"])
            out[key] = got
        elif name == "gzbridgesettings":
            r.attrs(el, path, {})
            got = {}
            valid = list(m.GzBridgeSettings.model_fields)
            for child in el:
                cname = _localname(child)
                if cname not in valid:
                    r.unknown_element(child, path, valid)
                    continue
                r.where.add(path + (cname,), r.loc(child))
                r.attrs(child, path + (cname,), {})
                got[cname] = r.text(child)
            out[key] = got
    return out


def _read_environment(r: _Reader, el: etree._Element, path: PathKey) -> dict[str, Any]:
    out = r.attrs(el, path, {"src": "src", "model": "model"})
    poses: list[dict[str, Any]] = []
    for child in el:
        q = etree.QName(child)
        if q.namespace == BK_NS and q.localname == "world":
            out["world"] = r.generic(child, m.World, path + ("world",))
        elif q.namespace == EXD_NS and q.localname == "robotPose":
            pose_path = path + ("robot_poses", len(poses))
            r.where.add(pose_path, r.loc(child))
            poses.append(r.attrs(child, pose_path, POSE_ATTRS))
        else:
            r.unknown_element(child, path, ["robotPose", "bk:world"])
    if poses:
        out["robot_poses"] = poses
    return out


def _xsi_type(el: etree._Element) -> str | None:
    value = el.get(XSI_TYPE)
    return value.split(":")[-1] if value else None


# ---------------------------------------------------------------------- BIBI
_SELECTOR_ATTRS = {
    "Range": ({"population": "population", "from": "from", "to": "to", "step": "step"}, "range"),
    "List": ({"population": "population"}, "list"),
    "Population": ({"population": "population", "count": "count"}, "population"),
}
_BK_BIBI = {"brain": m.Brain, "recording": m.Recording}


def _read_bibi(r: _Reader, root: etree._Element) -> dict[str, Any]:
    base: PathKey = ("bibi",)
    out: dict[str, Any] = {}
    r.attrs(root, base, {}, skip=(FORMAT_ATTRIBUTE,))
    tfs: list[Any] = []
    bodies: list[Any] = []
    confs: list[Any] = []
    data_files: list[Any] = []
    for el, namespace, name in _elements(root):
        if namespace == BK_NS:
            if name in _BK_BIBI:
                out[name] = r.generic(el, _BK_BIBI[name], base + (name,))
            elif name == "data_files":
                data_files.append(r.generic(el, m.DataFile, base + (name, len(data_files))))
            elif name in BIBI_TF_KINDS:
                tf_path = base + ("transfer_functions", len(tfs))
                item = r.generic(el, BIBI_TF_KINDS[name], tf_path)
                item["kind"] = name
                tfs.append(item)
            else:
                r.unknown_element(el, base, [*_BK_BIBI, "data_files", *BIBI_TF_KINDS])
            continue
        if namespace != BIBI_NS or name not in NRP_BIBI:
            r.unknown_element(el, base, list(NRP_BIBI))
            continue
        key = NRP_BIBI[name]
        path = base + (key,)
        if name in ("timestep", "mode", "extRobotController"):
            r.where.add(path, r.loc(el))
            r.attrs(el, path, {})
            out[key] = r.text(el)
        elif name == "brainModel":
            r.where.add(path, r.loc(el))
            out[key] = _read_brain_model(r, el, path)
        elif name == "bodyModel":
            body_path = path + (len(bodies),)
            r.where.add(body_path, r.loc(el))
            body = r.attrs(el, body_path, BODY_MODEL_ATTRIBUTES)
            if r.text(el):
                body["src"] = r.text(el)
                r.where.add(body_path + ("src",), r.loc(el))
            for child in el:
                cq = etree.QName(child)
                if cq.namespace == BK_NS and cq.localname == "robot":
                    body["robot"] = r.generic(child, m.Robot, body_path + ("robot",))
                else:
                    r.unknown_element(child, body_path, ["bk:robot"])
            bodies.append(body)
        elif name == "configuration":
            conf_path = path + (len(confs),)
            r.where.add(conf_path, r.loc(el))
            confs.append(r.attrs(el, conf_path, {"src": "src", "type": "type"}))
        elif name == "transferFunction":
            tfs.append(_read_tf(r, el, base + ("transfer_functions", len(tfs))))
    if bodies:
        out["bodies"] = bodies
    if confs:
        out["configurations"] = confs
    if tfs:
        out["transfer_functions"] = tfs
    if data_files:
        out["data_files"] = data_files
    return out


def _read_brain_model(r: _Reader, el: etree._Element, path: PathKey) -> dict[str, Any]:
    out = r.attrs(el, path, {"model": "model"})
    selectors: list[Any] = []
    for child in el:
        cname = _localname(child)
        if etree.QName(child).namespace != BIBI_NS or cname not in ("file", "populations"):
            r.unknown_element(child, path, ["file", "populations"])
            continue
        if cname == "file":
            r.where.add(path + ("file",), r.loc(child))
            r.attrs(child, path + ("file",), {})
            out["file"] = r.text(child)
            continue
        sel_path = path + ("populations", len(selectors))
        r.where.add(sel_path, r.loc(child))
        kind = _xsi_type(child)
        if kind not in _SELECTOR_ATTRS:
            r.error(
                r.attr_loc(child, "type"),
                sel_path,
                f"unknown population selector type '{kind}'",
                did_you_mean(kind or "", _SELECTOR_ATTRS)
                if kind
                else "set xsi:type to 'Range', 'List' or 'Population'",
            )
            continue
        mapping, type_name = _SELECTOR_ATTRS[kind]
        item = {"type": type_name, **r.attrs(child, sel_path, mapping)}
        r.where.add(sel_path + ("type",), r.attr_loc(child, "type"))
        if kind == "List":
            elements = []
            for element in child:
                if _localname(element) != "element":
                    r.unknown_element(element, sel_path, ["element"])
                    continue
                r.where.add(sel_path + ("elements", len(elements)), r.loc(element))
                r.attrs(element, sel_path + ("elements", len(elements)), {})
                elements.append(r.text(element))
            item["elements"] = elements
        selectors.append(item)
    if selectors:
        out["populations"] = selectors
    return out


def _read_tf(r: _Reader, el: etree._Element, path: PathKey) -> dict[str, Any]:
    r.where.add(path, r.loc(el))
    kind = _xsi_type(el)
    if kind in ("Robot2Neuron", "Neuron2Robot", "Neuron2Monitor"):
        r.where.add(path + ("xml",), r.loc(el))
        return {"kind": "nrp_xml", "xml": canonical_tf_xml(el)}
    if kind != "PythonTransferFunction":
        r.error(
            r.attr_loc(el, "type"),
            path,
            f"unknown transfer function type '{kind}'",
            "valid: 'PythonTransferFunction' (or bibikit's bk:signal, bk:gaussian_encoder, "
            "bk:dopamine_rule, bk:twist_decoder)",
        )
        return {"kind": "python"}
    out: dict[str, Any] = {"kind": "python"}
    out.update(
        r.attrs(
            el,
            path,
            {"src": "src", "active": "active", "priority": "priority", "on_error": "on_error"},
        )
    )
    code = "".join(el.itertext())
    if code.strip():
        out["code"] = code
        r.where.add(path + ("code",), r.loc(el))
    return out


def canonical_tf_xml(el: etree._Element) -> str:
    """A 2018-06 XML transfer function as canonical text: default BIBI namespace, no
    prefixes in ``xsi:type``, whitespace-only text dropped (stable across round trips)."""

    def copy(src: etree._Element, parent: etree._Element | None) -> etree._Element:
        tag = f"{{{BIBI_NS}}}{etree.QName(src).localname}"
        nsmap = {None: BIBI_NS, "xsi": XSI_NS}
        out = etree.Element(tag, nsmap=nsmap) if parent is None else etree.SubElement(parent, tag)
        for name, value in sorted(src.attrib.items()):
            out.set(name, value.split(":")[-1] if name == XSI_TYPE else value)
        if src.text and src.text.strip():
            out.text = src.text
        for child in src:
            if isinstance(child.tag, str):
                made = copy(child, out)
                if child.tail and child.tail.strip():
                    made.tail = child.tail
        return out

    return etree.tostring(copy(el, None), encoding="unicode")
