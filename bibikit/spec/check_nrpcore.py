"""Checks of an NRP-core config after NRP-core's schemas passed it: names that must exist,
files, the Python's linked engines and datapacks, what bibikit runs, and what it does instead
of the keys it does not use (warnings, never silent). Nothing is executed."""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import TYPE_CHECKING

from bibikit.spec.check_report import Reporter
from bibikit.spec.diagnostics import Location, did_you_mean, make
from bibikit.spec.files import ReadFailure, display_name, read_capped, resolve_ref
from bibikit.spec.model_nrpcore import FunctionConfig, NrpCore, NrpEngine
from bibikit.spec.nrpcore import support
from bibikit.spec.python_files import PythonSource
from bibikit.spec.sourcemap import PathKey, dotted

if TYPE_CHECKING:  # the SDF reader and the Python scan are imported when a config needs them
    from bibikit.spec.nrpcore import sdf
    from bibikit.spec.nrpcore.python_scan import DataPackUse, FunctionInfo, Scanned

BASE: PathKey = ("nrp_core",)
PYTHON_ENGINES = ("python_json", "python_grpc", "py_sim")


class NrpCoreChecks(Reporter):
    """The checks of ``nrp_core``."""

    def nrp_core(self, core: NrpCore) -> None:
        if self.spec.bibi is not None:
            self.error(("bibi",), "a spec has a BIBI or an NRP-core config, not both",
                       "keep one of them")
        self.config_notes(core)
        engines = core.engine_configs
        if not engines:
            self.warn(BASE + ("engine_configs",), f"the config has no engines: bibikit run "
                      f"refuses it ({support.NO_ENGINES})", "give EngineConfigs "
                      "(docs/nrp_core.md)")
        self.unique(((BASE + ("engine_configs", i, "engine_name"), e.engine_name)
                     for i, e in enumerate(engines)), "engine name")
        registered: dict[str, tuple[str, ...] | None] = {}
        for i, engine in enumerate(engines):
            registered[engine.engine_name] = self.engine(BASE + ("engine_configs", i), engine)
        self.timesteps(engines)
        functions = [(BASE + ("data_pack_processing_functions", i), f)
                     for i, f in enumerate(core.data_pack_processing_functions)]
        if core.status_function is not None:
            functions.append((BASE + ("status_function",), core.status_function))
        self.unique(((path + ("name",), f.name) for path, f in functions), "function name")
        for path, function in functions:
            self.function_file(path, function, registered)
        datapacks = core.recording.datapacks
        for i, ref in enumerate(datapacks if isinstance(datapacks, list) else ()):
            if ref.engine not in registered:
                self.unknown(BASE + ("recording", "datapacks", i, "engine"), "engine",
                             ref.engine, registered)

    def config_notes(self, core: NrpCore) -> None:
        for field, note in support.CONFIG_NOTES.items():
            given = field in core.model_fields_set
            value = getattr(core, field)
            default = support.CONFIG_DEFAULTS.get(field)
            if given and value not in (default, [], None):
                self.warn(BASE + (field,), f"not used: {note}")

    def timesteps(self, engines: list[NrpEngine]) -> None:
        """NRP-core's advice: every engine timestep a multiple of the smallest."""
        if not engines:
            return
        steps = {e.engine_name: round(e.engine_timestep * 1e9) for e in engines}
        smallest = min(steps.values())
        for i, engine in enumerate(engines):
            if smallest and steps[engine.engine_name] % smallest:
                self.warn(BASE + ("engine_configs", i, "engine_timestep"),
                          f"EngineTimestep {engine.engine_timestep:g} s is not a multiple of "
                          f"the smallest, {smallest / 1e9:g} s: engines meet less often "
                          "than NRP-core's loop advises")

    # ------------------------------------------------------------------- engines
    def engine(self, path: PathKey, engine: NrpEngine) -> tuple[str, ...] | None:
        """Check one engine; the datapacks it registers as far as validate can tell (None:
        unknown)."""
        from bibikit.spec.nrpcore.schema_check import engine_schemas, property_names

        kind = engine.engine_type
        schemas = engine_schemas()
        if kind not in schemas:
            self.error(path + ("engine_type",), f"EngineType '{kind}' is not an engine type "
                       "of NRP-core", did_you_mean(kind, schemas))
            return None
        self.engine_keys(path, engine, property_names(schemas[kind][1]))
        runs = support.ENGINES.get(kind)
        if runs is not None and not runs.runs:
            self.warn(path + ("engine_type",), f"bibikit run refuses {kind} engines: "
                      f"{runs.note}")
            return None
        if kind in PYTHON_ENGINES:
            return self.python_engine(path, engine)
        if kind == "nest_json":
            return self.script(path + ("nest_init_file_name",), engine.nest_init_file_name,
                               "NRP-core PyNEST script", ("nest",))
        if kind in ("gazebo_grpc", "gazebo_json"):
            return self.gazebo(path, engine)
        return None

    def engine_keys(self, path: PathKey, engine: NrpEngine, valid: set[str]) -> None:
        from bibikit.spec.nrpcore.convert import field_keys

        names = field_keys(NrpEngine)
        for field in sorted(engine.model_fields_set, key=list(NrpEngine.model_fields).index):
            nrp = names.get(field, field)
            if nrp not in valid:
                close = difflib.get_close_matches(nrp, sorted(valid), n=1)
                self.warn(path + (field,), f"'{nrp}' is not a key of {engine.engine_type} "
                          "engines (NRP-core's schema): ignored",
                          f"did you mean '{close[0]}'?" if close else None)
            elif field in support.ENGINE_NOTES:
                only = support.ENGINE_NOTE_ONLY_IF.get(field)
                if only is None or getattr(engine, field) == only:
                    self.warn(path + (field,), f"not used: {support.ENGINE_NOTES[field]}")

    def python_engine(self, path: PathKey, engine: NrpEngine) -> tuple[str, ...] | None:
        if engine.engine_type == "py_sim":
            if engine.simulator not in support.SIMULATORS:
                self.warn(path + ("simulator",), f"bibikit run refuses the py_sim simulator "
                          f"'{engine.simulator}': bibikit runs Bullet (on its pybullet world), "
                          "not OpenSim, OpenAI Gym or MuJoCo")
            elif engine.world_file_name:
                self.world_model(path + ("world_file_name",), engine.world_file_name)
        scanned = self.scanned(path + ("python_file_name",), engine.python_file_name,
                               "NRP-core engine script")
        if scanned is None:
            return None
        if "Script" not in scanned.classes:
            self.error(path + ("python_file_name",), f"{engine.python_file_name} defines no "
                       "class Script", "NRP-core runs the script's Script class (a subclass "
                       "of EngineScript)")
        return scanned.registered

    def world_model(self, path: PathKey, ref: str) -> None:
        """A py_sim world file: a robot model whose meshes come with it, beside the config or
        (as NRP-core's Bullet interface searches it too) in the installed pybullet_data."""
        if support.pybullet_data_world(self.ctx.root, ref) is not None:
            self.warn(path, f"world file '{ref}' is not beside the config: bibikit runs "
                      f"pybullet_data's {ref}, as pybullet finds it on NRP-core's search path")
            return
        found = self.file(path, ref, "world file", True)
        if found is None:
            return
        robot = self.read_model(path, found, f"world file '{ref}'")
        if robot is None:
            return
        for mesh in robot.meshes:
            self.mesh(path, found, self.ctx.root, mesh, self.ctx.add_file)  # type: ignore[attr-defined]

    def gazebo(self, path: PathKey, engine: NrpEngine) -> tuple[str, ...]:
        names: list[str] = []
        robots = 0
        files = [(path + ("gazebo_world_file",), engine.gazebo_world_file, None)]
        files += [(path + ("gazebo_sdf_models", i, "file"), model.file, model)
                  for i, model in enumerate(engine.gazebo_sdf_models or ())]
        for at, ref, spawned in files:
            read = self.sdf_file(at, ref) if ref else None
            if read is None:
                continue
            found, folder = read
            from bibikit.spec.nrpcore import gazebo_models

            for model in found.models:
                name = spawned.name if spawned is not None else model.name
                names += datapack_names(model, name)
                if gazebo_models.is_robot(model):
                    robots += 1
                    self.gazebo_robot(at, model, folder, name)
        if robots > 1:
            self.warn(path, f"the Gazebo engine has {robots} robots: bibikit run refuses more "
                      "than one robot per experiment for now")
        return tuple(names)

    def sdf_file(self, path: PathKey, ref: str) -> tuple[sdf.SdfFile, Path] | None:
        found = self.file(path, ref, "SDF file", True)
        if found is None:
            return None
        from bibikit.spec.nrpcore import sdf

        try:
            return sdf.read_sdf(read_capped(found)), found.parent
        except (sdf.SdfError, ReadFailure) as error:
            self.error(path, f"'{ref}': {error}")
            return None

    def gazebo_robot(self, path: PathKey, model: sdf.Model, folder: Path, name: str) -> None:
        def exists(uri: str) -> bool:
            try:
                return resolve_ref(self.ctx.root, folder, uri.removeprefix("file://")
                                   ).path.is_file()
            except Exception:  # noqa: BLE001 (an escaping or odd URI is simply not there)
                return False

        from bibikit.spec.nrpcore import gazebo_models

        source = gazebo_models.robot_source(model, exists)
        if source.refusal:
            self.warn(path, f"bibikit run refuses the robot '{name}': {source.refusal}")
        elif source.stand_in is not None:
            from bibikit.spec.library import ROBOTS_PACKAGE, library_model

            self.warn(path, f"robot '{name}': bibikit runs its stand-in "
                      f"{source.stand_in.robot}, {source.stand_in.note}")
            found = library_model(source.stand_in.robot)
            if found is not None:
                self.ctx.add_library_file(f"{ROBOTS_PACKAGE}/{found[0]}", read_capped(found[1]))
            for control in model.joint_controls:
                if control.kind != "velocity":
                    self.warn(path, f"joint '{control.joint}' of '{name}' is controlled "
                              f"by {control.kind}: bibikit run refuses it (its world drives "
                              "joints by velocity)")

    # ------------------------------------------------------------------- python
    def scanned(self, path: PathKey, ref: str | None, kind: str,
                imports: tuple[str, ...] = ()) -> Scanned | None:
        """Read a Python file the config names, list it for the policy's verdict, scan it."""
        if not ref:
            return None
        found = self.file(path, ref, "Python file", True)
        if found is None:
            return None
        try:
            code = read_capped(found).decode("utf-8")
        except (ReadFailure, UnicodeDecodeError) as error:
            self.error(path, f"cannot read '{ref}': {error}")
            return None
        shown = display_name(found)
        self.ctx.python.append(PythonSource(kind, code, shown, 1, self.spelled(path),
                                            imports=imports))
        from bibikit.spec.nrpcore.python_scan import scan

        scanned = scan(code, shown)
        if scanned.syntax_error:
            line, message = scanned.syntax_error
            self.out.append(make(Location(shown, line, 1), self.spelled(path),
                                 f"syntax error: {message}"))
            return None
        for module, name, line in scanned.imports:
            why = support.missing_import(module, name)
            if why is not None:
                self.out.append(make(Location(shown, line, 1), self.spelled(path),
                                     f"bibikit run refuses this import: {why}", None,
                                     "warning"))
        return scanned

    def spelled(self, path: PathKey) -> str:
        """``path`` as the spec's own spelling names it (NRP-core's keys in a JSON spec), for
        diagnostics located in other files."""
        if self.ctx.entry.lower().endswith(".json"):
            from bibikit.spec.nrpcore.convert import json_path

            return dotted(json_path(path))
        return dotted(path)

    def script(self, path: PathKey, ref: str | None, kind: str,
               imports: tuple[str, ...] = ()) -> tuple[str, ...] | None:
        scanned = self.scanned(path, ref, kind, imports)
        if scanned is None or scanned.registered is None:
            return None
        return (*scanned.registered, "kernel")

    def function_file(self, path: PathKey, function: FunctionConfig,
                      registered: dict[str, tuple[str, ...] | None]) -> None:
        scanned = self.scanned(path + ("file_name",), function.file_name, "NRP-core function")
        if scanned is None:
            return
        file = display_name(self.ctx.root / function.file_name)
        status = path[-1] == "status_function"
        kinds = {f.kind for f in scanned.functions}
        if "status" not in kinds if status else not {"transceiver", "preprocessing"} & kinds:
            what = ("@StatusFunction" if status
                    else "@TransceiverFunction or @PreprocessingFunction")
            self.warn(path + ("file_name",), f"{function.file_name} defines no {what} "
                      "function")
        for info in scanned.functions:
            if info.engine is not None and info.engine not in registered:
                self.located(file, info.line, path, f"{info.name} is linked to engine "
                             f"'{info.engine}', which the config does not have",
                             did_you_mean(info.engine, registered))
            for use in info.inputs:
                self.datapack_use(file, path, info, use, registered)

    def datapack_use(self, file: str, path: PathKey, info: FunctionInfo, use: DataPackUse,
                     registered: dict[str, tuple[str, ...] | None]) -> None:
        engine, name, line = use.engine, use.name, use.line
        if engine is None:
            return
        if engine not in registered:
            self.located(file, line, path, f"datapack '{name}' is of engine '{engine}', which "
                         "the config does not have", did_you_mean(engine, registered))
            return
        if (info.kind == "preprocessing" and use.decorator == "EngineDataPack"
                and info.engine is not None and engine != info.engine):
            self.located(file, line, path, f"preprocessing function {info.name} takes "
                         f"datapack '{name}' of engine '{engine}': NRP-core's preprocessing "
                         f"functions take datapacks of their own engine ('{info.engine}') "
                         "only")
        known = registered[engine]
        if (use.decorator == "EngineDataPack" and name is not None and known is not None
                and name not in known):
            self.out.append(make(Location(file, line, 1), self.spelled(path),
                                 f"engine '{engine}' registers no datapack '{name}' that "
                                 "validate can see", did_you_mean(name, known), "warning"))

    def located(self, file: str, line: int, path: PathKey, message: str,
                hint: str | None = None) -> None:
        self.out.append(make(Location(file, line, 1), self.spelled(path), message, hint))


def datapack_names(model: sdf.Model, name: str) -> list[str]:
    """The datapacks NRP-core's Gazebo plugins register for a model named ``name``."""
    names = [f"{name}::{camera.link}::{camera.name}" for camera in model.cameras if camera.nrp]
    names += [f"{name}::{control.joint}" for control in model.joint_controls]
    if model.link_states:
        names += [f"{name}::{link.name}" for link in model.links]
    if model.model_state:
        names.append(name)
    return names
