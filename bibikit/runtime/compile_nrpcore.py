"""Compile a spec's NRP-core part into a frozen :class:`~bibikit.nrpcore.plan.NrpCorePlan`.

Times become integer nanoseconds, every Python file its checked text, py_sim and Gazebo
engines their pybullet worlds (the Gazebo files read as data, NRP models replaced by their
stand-ins). What bibikit does not run (an engine type, a simulator, a second robot) is refused
here, before anything is built, naming what it would need.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from bibikit.errors import UserError
from bibikit.nrpcore import gazebo_world
from bibikit.nrpcore.plan import EnginePlan, FunctionPlan, NrpCorePlan, RecordingChoice, Script
from bibikit.record.manifest import SpecOrigin
from bibikit.seeding import check_seed
from bibikit.simtime import s_to_ns
from bibikit.spec import Spec
from bibikit.spec import model as m
from bibikit.spec.files import display_name
from bibikit.spec.model_nrpcore import FunctionConfig, NrpEngine
from bibikit.spec.nrpcore import gazebo_models, sdf, support
from bibikit.world import plan as w

RUNS_AS = {"python_grpc": "python_json"}
"""Engine types run as another."""


class NrpCoreCompileError(UserError):
    """The NRP-core config is valid but bibikit cannot run it as written."""


def compile_nrpcore(spec: Spec, *, seed: int | None = None,
                    duration_s: float | None = None) -> NrpCorePlan:
    """Resolve the spec's ``nrp_core`` part into a plan.

    Args:
        spec: a loaded spec with an ``nrp_core`` part.
        seed: overrides the experiment seed.
        duration_s: overrides SimulationTimeout (simulated seconds); with neither, the plan
            has no duration (the caller says how long to run).
    """
    core = spec.model.nrp_core
    assert core is not None
    experiment = spec.model.experiment or m.Experiment(name=spec.root.name)
    duration = duration_s if duration_s is not None else experiment.timeout
    duration_ns = None if duration is None else s_to_ns(duration)
    if duration_ns is not None and duration_ns <= 0:
        raise NrpCoreCompileError(f"a run of {duration} s simulates nothing",
                                  hint="give a positive duration (s)")
    engines, stand_ins = [], []
    for index, engine in enumerate(core.engine_configs):
        plan, used = _engine(spec, engine, index)
        engines.append(plan)
        stand_ins += used
    if not engines:
        raise NrpCoreCompileError(f"the NRP-core config has no engines to run "
                                  f"({support.NO_ENGINES})",
                                  hint="give EngineConfigs (docs/nrp_core.md)")
    datapacks = core.recording.datapacks
    return NrpCorePlan(
        name=experiment.name,
        seed=check_seed(experiment.seed if seed is None else seed),
        duration_ns=duration_ns,
        engines=tuple(engines),
        functions=tuple(_function(spec, f, ("nrp_core", "data_pack_processing_functions", i))
                        for i, f in enumerate(core.data_pack_processing_functions)),
        status_function=(_function(spec, core.status_function, ("nrp_core", "status_function"))
                         if core.status_function is not None else None),
        recording=RecordingChoice(
            core.recording.level,
            None if datapacks == "all" else tuple((d.engine, d.name) for d in datapacks),
            core.recording.images_every),
        origin=SpecOrigin.of(spec, tuple(stand_ins)),
    )


def _where(spec: Spec, path: tuple[str | int, ...]) -> str:
    return str(spec.location(path))


def _script(spec: Spec, ref: str | None, what: str, where: str) -> Script:
    if not ref:
        raise NrpCoreCompileError(f"{where}: the engine names no {what}")
    try:
        code = spec.read(ref).decode("utf-8")
    except KeyError:
        raise NrpCoreCompileError(f"{where}: {what} '{ref}' was not there when the spec was "
                                  "loaded") from None
    return Script(display_name(spec.resolve(ref)), code)


def _config(engine: NrpEngine) -> dict[str, Any]:
    """The engine's config as NRP-core's keys spell it, with its schema's defaults."""
    from bibikit.spec.nrpcore.convert import written
    from bibikit.spec.nrpcore.schema_check import engine_schemas

    schema = engine_schemas()[engine.engine_type][1]
    defaults: dict[str, Any] = {}
    stack = [schema]
    while stack:
        part = stack.pop(0)
        for name, prop in part.get("properties", {}).items():
            if isinstance(prop, dict) and "default" in prop:
                defaults.setdefault(name, prop["default"])
        stack += part.get("allOf", [])
    return {**defaults, **written(engine)}


def _engine(spec: Spec, engine: NrpEngine, index: int) -> tuple[EnginePlan, list[dict]]:
    path = ("nrp_core", "engine_configs", index)
    where = _where(spec, path)
    kind = engine.engine_type
    support_of = support.ENGINES.get(kind)
    if support_of is None or not support_of.runs:
        note = support_of.note if support_of else "NRP-core's schemas have no such engine"
        raise NrpCoreCompileError(f"{where}: engine '{engine.engine_name}' is a {kind} "
                                  f"engine, which bibikit does not run: {note}")
    timestep_ns = s_to_ns(engine.engine_timestep)
    common = {"name": engine.engine_name, "kind": RUNS_AS.get(kind, kind),
              "timestep_ns": timestep_ns, "config": _config(engine), "where": where}
    if kind in ("python_json", "python_grpc"):
        return EnginePlan(script=_script(spec, engine.python_file_name, "PythonFileName",
                                         where), **common), []
    if kind == "nest_json":
        return EnginePlan(script=_script(spec, engine.nest_init_file_name,
                                         "NestInitFileName", where), **common), []
    if kind == "py_sim":
        if engine.simulator not in support.SIMULATORS:
            raise NrpCoreCompileError(
                f"{where}: engine '{engine.engine_name}' runs the simulator "
                f"'{engine.simulator}': bibikit runs py_sim engines on Bullet (its pybullet "
                "world) only, not OpenSim, OpenAI Gym or MuJoCo",
                hint="set Simulator to Bullet with a URDF WorldFileName")
        ref = engine.world_file_name or ""
        model = support.pybullet_data_world(spec.root, ref) or spec.resolve(ref)
        world = w.WorldPlan(robot=w.RobotPlan(model=model, robot_id=engine.engine_name),
                            physics_step_ms=timestep_ns / 1e6, gravity=(0.0, 0.0, -9.8))
        return EnginePlan(script=_script(spec, engine.python_file_name, "PythonFileName",
                                         where), world=world, **common), []
    if kind in ("gazebo_grpc", "gazebo_json"):
        return _gazebo(spec, engine, common, where)
    return EnginePlan(**common), []


def _sdf(spec: Spec, ref: str, where: str) -> sdf.SdfFile:
    try:
        return sdf.read_sdf(spec.read(ref))
    except KeyError:
        raise NrpCoreCompileError(f"{where}: '{ref}' was not there when the spec was "
                                  "loaded") from None
    except sdf.SdfError as error:
        raise NrpCoreCompileError(f"{where}: '{ref}': {error}") from None


def _gazebo(spec: Spec, engine: NrpEngine, common: dict[str, Any], where: str
            ) -> tuple[EnginePlan, list[dict]]:
    world = _sdf(spec, engine.gazebo_world_file or "", where)
    world_dir = spec.resolve(engine.gazebo_world_file or "").parent
    robots: list[tuple[gazebo_world.Spawned, gazebo_models.RobotSource]] = []

    def source(model: sdf.Model, folder: Path) -> gazebo_models.RobotSource:
        def exists(uri: str) -> bool:
            try:
                relative = (folder / uri.removeprefix("file://")).resolve().relative_to(
                    spec.root)
            except ValueError:
                return False
            return any(f.relpath == relative.as_posix() for f in spec.files)

        return gazebo_models.robot_source(model, exists)

    for model in world.models:
        if gazebo_models.is_robot(model):
            spawned = gazebo_world.Spawned(model, model.name, model.pose,
                                           spec.resolve(engine.gazebo_world_file or ""))
            robots.append((spawned, source(model, world_dir)))
    for entry in engine.gazebo_sdf_models or ():
        found = _sdf(spec, entry.file, where)
        path = spec.resolve(entry.file)
        for model in found.models[:1]:
            pose = sdf.pose_of(entry.init_pose, f"InitPose of '{entry.name}'")
            robots.append((gazebo_world.Spawned(model, entry.name, pose, path),
                           source(model, path.parent)))
    try:
        plan, mapping = gazebo_world.world_plan(world, robots, common["timestep_ns"],
                                                spec.robot_model)
    except UserError as error:
        raise NrpCoreCompileError(f"{where}: {error.message}", hint=error.hint) from None
    used = []
    for _, robot_source in robots:
        if robot_source.stand_in is not None:
            used.append({"nrp": robot_source.stand_in.nrp, "kind": "robot",
                         "bibikit": f"bibikit.robots/{robot_source.stand_in.robot}",
                         "note": robot_source.stand_in.note})
    return EnginePlan(world=plan, gazebo=mapping, **common), used


def _function(spec: Spec, function: FunctionConfig, path: tuple[str | int, ...]
              ) -> FunctionPlan:
    where = _where(spec, path)
    return FunctionPlan(function.name, _script(spec, function.file_name, "function file",
                                               where), function.is_active, where)
