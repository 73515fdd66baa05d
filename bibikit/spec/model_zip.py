"""A robot model given as a zip file, read like the folder it packs.

The NRP let a body model be a zip of a model folder (``husky_zipped/husky_model.zip``: the
folder ``husky_model/`` with its ``model.config``, ``model.sdf`` and meshes). bibikit reads
such a zip as untrusted input: no more than :data:`MAX_MEMBERS` files and
:data:`MAX_UNPACKED_BYTES` unpacked (checked on the sizes the archive declares, then on what
is actually read), no member that is a link, absolute, or leads out of the archive (``..``),
no two members of one name. The model file is the one ``model.config`` names (``<sdf>``), else
the only URDF, SDF or MJCF file.
"""

import io
import stat
import zipfile
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from lxml import etree

from bibikit.errors import UserError
from bibikit.spec.files import xml_parser
from bibikit.spec.robot_files import RobotFile, read_robot

MAX_MEMBERS = 2000
MAX_UNPACKED_BYTES = 200 * 1024 * 1024
MODEL_SUFFIXES = (".urdf", ".sdf", ".xml")


class BadModelZip(UserError):
    """A zipped model that is unsafe or holds no model."""


@dataclass(frozen=True)
class ModelZip:
    """The files of a zipped model folder.

    Args:
        name: the zip's file name (for messages).
        files: member path (POSIX, relative) → bytes, directories left out.
        model: the member holding the model.
    """

    name: str
    files: dict[str, bytes]
    model: str

    @property
    def folder(self) -> str:
        """The model's folder inside the zip (``husky_model``), or ``""`` at its top."""
        parent = PurePosixPath(self.model).parent
        return "" if str(parent) == "." else str(parent)

    def missing(self, refs: tuple[str, ...]) -> list[str]:
        """The mesh references (as the model writes them) that no member holds: relative to
        the model's folder, or ``model://<folder>/...`` with the folder in the zip."""
        here = PurePosixPath(self.model).parent
        gone = []
        for ref in refs:
            if "://" in ref and not ref.startswith("model://"):
                continue  # another scheme (pybullet_data://, package://) is not the zip's
            member = PurePosixPath(ref.removeprefix("model://"))
            if not {str(here / member), str(member)} & set(self.files):
                gone.append(ref)
        return gone

    def unpack(self, into: Path) -> Path:
        """Write the files below ``into``; the model file's path there."""
        for member, data in self.files.items():
            target = into.joinpath(*PurePosixPath(member).parts)
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        return into.joinpath(*PurePosixPath(self.model).parts)


def _safe_name(info: zipfile.ZipInfo, zip_name: str) -> str:
    name = info.filename.replace("\\", "/")
    parts = PurePosixPath(name).parts
    if name.startswith("/") or (parts and parts[0].endswith(":")) or ".." in parts:
        raise BadModelZip(f"{zip_name}: the member '{info.filename}' leads out of the archive",
                          hint="pack the model folder with relative paths only")
    if stat.S_ISLNK(info.external_attr >> 16):
        raise BadModelZip(f"{zip_name}: the member '{info.filename}' is a link",
                          hint="pack files, not links")
    return str(PurePosixPath(*parts)) if parts else ""


def read_model_zip(data: bytes, zip_name: str) -> ModelZip:
    """The zipped model in ``data``, checked.

    Raises:
        BadModelZip: for a broken or unsafe archive, or one without a model file.
    """
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
    except (zipfile.BadZipFile, OSError) as error:
        raise BadModelZip(f"{zip_name} is not a zip archive: {error}") from None
    with archive:
        infos = [info for info in archive.infolist() if not info.is_dir()]
        if len(infos) > MAX_MEMBERS:
            raise BadModelZip(f"{zip_name} holds {len(infos)} files, over the limit of "
                              f"{MAX_MEMBERS}")
        if sum(info.file_size for info in infos) > MAX_UNPACKED_BYTES:
            raise BadModelZip(f"{zip_name} unpacks to over {MAX_UNPACKED_BYTES // 2**20} MB")
        files: dict[str, bytes] = {}
        total = 0
        for info in infos:
            name = _safe_name(info, zip_name)
            if not name:
                continue
            if name in files:
                raise BadModelZip(f"{zip_name} holds '{name}' twice")
            with archive.open(info) as member:
                content = member.read(info.file_size + 1)
            total += len(content)
            if len(content) > info.file_size or total > MAX_UNPACKED_BYTES:
                raise BadModelZip(f"{zip_name}: '{name}' unpacks to more than it declares")
            files[name] = content
    return ModelZip(zip_name, files, _model_member(files, zip_name))


def read_zipped_robot(data: bytes, zip_name: str) -> tuple[ModelZip, RobotFile]:
    """The zipped model and what its model file names (links, joints, meshes).

    Raises:
        BadModelZip: as :func:`read_model_zip`, or when the model file is not XML.
    """
    packed = read_model_zip(data, zip_name)
    try:
        return packed, read_robot(packed.files[packed.model])
    except etree.XMLSyntaxError as error:
        raise BadModelZip(f"the model {packed.model} in {zip_name} is not valid XML: "
                          f"{error}") from None


def _model_member(files: dict[str, bytes], zip_name: str) -> str:
    """The model file: what a model.config names, else the only model file."""
    for config in sorted(name for name in files if PurePosixPath(name).name == "model.config"):
        named = _config_sdf(files[config])
        if named:
            member = str(PurePosixPath(config).parent / named).removeprefix("./")
            if member in files:
                return member
    models = sorted(name for name in files if PurePosixPath(name).suffix in MODEL_SUFFIXES
                    and len(PurePosixPath(name).parts) <= 2)
    if len(models) != 1:
        found = ", ".join(models) or "none"
        raise BadModelZip(f"{zip_name} holds no single robot model (found: {found})",
                          hint="pack one .urdf, .sdf or .xml model, or a model.config naming "
                          "it in <sdf>")
    return models[0]


def _config_sdf(data: bytes) -> str | None:
    """The ``<sdf>`` file a Gazebo model.config names."""
    if b"<!DOCTYPE" in data or b"<!ENTITY" in data:
        return None
    try:
        root = etree.fromstring(data, xml_parser())
    except etree.XMLSyntaxError:
        return None
    found = root.find("sdf")
    text = (found.text or "").strip() if found is not None else ""
    parts = PurePosixPath(text).parts
    return text if text and ".." not in parts and not text.startswith("/") else None
