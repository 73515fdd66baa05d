"""Checks across the model: names that must exist, sizes, timing ratios, NEST names, files.

pydantic checks each value alone; these checks need the whole spec (does the population a
projection names exist, is the control period a multiple of the brain resolution, is the
robot model present). Each returns diagnostics; none raises.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from bibikit.spec import model as m
from bibikit.spec.diagnostics import Diagnostic, Location, did_you_mean, make
from bibikit.spec.files import EscapesRoot, ReadFailure, display_name, read_capped, resolve_ref
from bibikit.spec.sourcemap import PathKey, dotted
from bibikit.spec.tfcheck import TFSource, check_tf, normalise_inline

if TYPE_CHECKING:
    from bibikit.spec.loader import _Context

_UNSUPPORTED_MODES = {
    "SynchronousSpinnakerSimulation": "SpiNNaker",
    "SynchronousNengoSimulation": "Nengo",
    "SynchronousRobotRosNest": "a real ROS robot",
}


class _Checks:
    def __init__(self, spec: m.SpecModel, ctx: _Context):
        self.spec = spec
        self.ctx = ctx
        self.out: list[Diagnostic] = []
        self.extended = _uses_extension(spec)

    def where(self, path: PathKey) -> Location:
        return self.ctx.where.locate(path, Location(self.ctx.entry))

    def error(self, path: PathKey, message: str, hint: str | None = None) -> None:
        self.out.append(make(self.where(path), dotted(path), message, hint))

    def warn(self, path: PathKey, message: str, hint: str | None = None) -> None:
        self.out.append(make(self.where(path), dotted(path), message, hint, "warning"))

    def unknown(self, path: PathKey, what: str, name: str, valid: Iterable[str]) -> None:
        valid = list(valid)
        self.error(path, f"unknown {what} '{name}'", did_you_mean(name, valid))

    def unique(self, items: Iterable[tuple[PathKey, str]], what: str) -> None:
        seen: dict[str, PathKey] = {}
        for path, name in items:
            if name in seen:
                first = self.where(seen[name])
                self.error(path, f"duplicate {what} '{name}'", f"first defined at {first}")
            else:
                seen[name] = path

    # ------------------------------------------------------------------ files
    def file(
        self, path: PathKey, ref: str, what: str, required: bool, collect: bool = True
    ) -> Path | None:
        """Resolve a referenced file; report escapes (error) and absence (error or warning)."""
        if ref.startswith("storage:"):
            self.warn(path, f"{what} '{ref}' is in the NRP storage, which bibikit does not have")
            return None
        try:
            resolved = resolve_ref(self.ctx.root, self._base(path), ref)
        except EscapesRoot as escape:
            self.error(
                path,
                f"{what} reference escapes the spec folder: {escape}",
                "keep every file of a spec inside the folder of its .exc/.yaml",
            )
            return None
        if not resolved.path.is_file():
            if required:
                self.error(path, f"{what} '{ref}' does not exist")
            else:
                self.warn(
                    path,
                    f"{what} '{ref}' is not present (NRP models lived in the NRP Models "
                    "repository)",
                )
            return None
        if collect:
            try:
                self.ctx.add_file(resolved.relpath, read_capped(resolved.path))
            except ReadFailure as failure:
                self.error(path, str(failure))
                return None
        return resolved.path

    def unsupported_file(
        self, path: PathKey, ref: str, what: str, why: str, hint: str | None = None
    ) -> None:
        """One warning for an NRP file bibikit does not use, saying also if it is absent."""
        if ref.startswith("storage:"):
            self.warn(
                path,
                f"{what} '{ref}' is in the NRP storage, which bibikit does not have; {why}",
                hint,
            )
            return
        try:
            resolved = resolve_ref(self.ctx.root, self._base(path), ref)
        except EscapesRoot as escape:
            self.error(
                path,
                f"{what} reference escapes the spec folder: {escape}",
                "keep every file of a spec inside the folder of its .exc/.yaml",
            )
            return
        absent = (
            ""
            if resolved.path.is_file()
            else (" (not present: NRP models lived in the NRP Models repository)")
        )
        self.warn(path, f"{what} '{ref}'{absent}: {why}", hint)

    def _base(self, path: PathKey) -> Path:
        if path[:1] == ("bibi",) and self.spec.experiment and self.spec.experiment.bibi_conf:
            bibi_file = self.ctx.where.locate(("bibi",), Location(self.ctx.entry)).file
            return Path(bibi_file).resolve().parent
        return self.ctx.root

    # ------------------------------------------------------------------ experiment
    def experiment(self, e: m.Experiment) -> None:
        base: PathKey = ("experiment",)
        env = e.environment
        if env and env.src:
            self.unsupported_file(
                base + ("environment", "src"),
                env.src,
                "Gazebo world",
                "bibikit does not load Gazebo worlds; it builds a pybullet world from bk:world",
            )
        for key in ("experiment_control", "experiment_evaluation"):
            for i, sm in enumerate(getattr(e, key)):
                self.unsupported_file(
                    base + (key, i, "src"),
                    sm.src,
                    f"SMACH state machine '{sm.id}'",
                    "bibikit does not run state machines",
                    "describe falls and pushes with bk:events",
                )
        if e.ros_launch:
            self.warn(base + ("ros_launch",), "ROS launch files are not run by bibikit")
        if e.physics_engine == "opensim":
            self.warn(base + ("physics_engine",), "OpenSim physics is not supported (pybullet)")
        if e.bibi_conf and e.bibi_conf.processes and e.bibi_conf.processes > 1:
            self.warn(base + ("bibi_conf", "processes"), "bibikit runs in one process")
        robots = self.robot_ids()
        for i, pose in enumerate(env.robot_poses if env else []):
            if pose.robot_id is not None and robots and pose.robot_id not in robots:
                self.unknown(
                    base + ("environment", "robot_poses", i, "robot_id"),
                    "robot id",
                    pose.robot_id,
                    robots,
                )
        if e.events:
            self.events(e.events, robots)

    def robot_ids(self) -> list[str]:
        bibi = self.spec.bibi
        return [b.robot_id for b in bibi.bodies] if bibi else []

    def events(self, ev: m.Events, robots: list[str]) -> None:
        base: PathKey = ("experiment", "events")
        if ev.fall and ev.fall.robot_id not in robots:
            self.unknown(base + ("fall", "robot_id"), "robot id", ev.fall.robot_id, robots)
        for i, push in enumerate(ev.pushes):
            if push.robot_id not in robots:
                self.unknown(base + ("pushes", i, "robot_id"), "robot id", push.robot_id, robots)

    # ------------------------------------------------------------------ bibi
    def bibi(self, b: m.Bibi) -> None:
        base: PathKey = ("bibi",)
        if b.mode in _UNSUPPORTED_MODES:
            self.warn(
                base + ("mode",),
                f"{_UNSUPPORTED_MODES[b.mode]} mode is not supported; "
                "bibikit runs its own engines (numpy or NEST)",
            )
        if b.ext_robot_controller:
            self.warn(
                base + ("ext_robot_controller",),
                "external robot controller scripts are not run by bibikit",
            )
        self.unique(
            ((base + ("bodies", i, "robot_id"), body.robot_id) for i, body in enumerate(b.bodies)),
            "robot id",
        )
        self.timing(b)
        sizes = self.brain(b)
        self.bodies(b)
        self.transfer_functions(b, sizes)
        self.recording(b)

    def timing(self, b: m.Bibi) -> None:
        from bibikit.simtime import ms_to_ns, steps_per

        period = ("bibi", "timestep")
        steps = []
        if b.brain:
            steps.append((("bibi", "brain", "resolution"), b.brain.resolution, "brain resolution"))
        world = (
            self.spec.experiment.environment.world
            if (self.spec.experiment and self.spec.experiment.environment)
            else None
        )
        if world:
            steps.append(
                (
                    ("experiment", "environment", "world", "physics_step"),
                    world.physics_step,
                    "physics step",
                )
            )
        for _, step, what in steps:
            try:
                steps_per(ms_to_ns(b.timestep), ms_to_ns(step))
            except ValueError:
                self.error(
                    period,
                    f"the control period {b.timestep:g} ms is not an integer multiple of the "
                    f"{what} {step:g} ms",
                    f"use a {what} that divides {b.timestep:g} ms",
                )

    def brain(self, b: m.Bibi) -> dict[str, int]:
        """Check the brain; return every population and view name with its size."""
        from bibikit.brain import catalogue

        sizes: dict[str, int] = {}
        base: PathKey = ("bibi", "brain")
        brain = b.brain
        names: list[tuple[PathKey, str]] = []
        if brain:
            for i, pop in enumerate(brain.populations):
                path = base + ("populations", i)
                names.append((path + ("name",), pop.name))
                sizes.setdefault(pop.name, pop.size)
                info = catalogue.NEURON_MODELS.get(pop.model)
                if info is None:
                    self.unknown(
                        path + ("model",), "neuron model", pop.model, catalogue.NEURON_MODELS
                    )
                else:
                    self.params(path + ("params",), info, pop.params)
        circuit = sum(p.size for p in brain.populations) if brain else None
        if b.brain_model:
            bm = b.brain_model
            if bm.file:
                bpath = ("bibi", "brain_model", "file")
                if brain:
                    self.error(bpath, "give either a brain file or a bk:brain, not both")
                self.unsupported_file(
                    bpath,
                    bm.file,
                    "brain script",
                    "bibikit does not run "
                    "PyNN brain scripts; it builds declarative brains "
                    "(bk:brain)",
                )
            for i, sel in enumerate(bm.populations):
                path = ("bibi", "brain_model", "populations", i)
                names.append((path + ("population",), sel.population))
                if isinstance(sel, m.CountSelector):
                    sizes.setdefault(sel.population, sel.count)
                    continue
                indices = sel.indices()
                if isinstance(sel, m.RangeSelector) and sel.to <= sel.from_:
                    self.error(
                        path + ("to",),
                        f"empty range: to ({sel.to}) must be greater than from ({sel.from_})",
                    )
                if circuit is not None and any(i >= circuit for i in indices):
                    self.error(
                        path,
                        f"selector of '{sel.population}' reaches index "
                        f"{max(indices)}, but the brain has {circuit} neurons",
                        f"indices must be in [0, {circuit})",
                    )
                sizes.setdefault(sel.population, len(indices))
        self.unique(names, "population name")
        if brain:
            self.unique(
                (
                    (base + ("volume_transmitters", i, "name"), v.name)
                    for i, v in enumerate(brain.volume_transmitters)
                ),
                "volume transmitter",
            )
            self.unique(
                (
                    (base + ("projections", i, "name"), p.name)
                    for i, p in enumerate(brain.projections)
                ),
                "projection",
            )
            vts = [v.name for v in brain.volume_transmitters]
            for i, vt in enumerate(brain.volume_transmitters):
                if vt.source not in sizes:
                    self.unknown(
                        base + ("volume_transmitters", i, "source"), "population", vt.source, sizes
                    )
            for i, proj in enumerate(brain.projections):
                self.projection(base + ("projections", i), proj, sizes, vts, catalogue)
        return sizes

    def params(self, path: PathKey, info, given: dict[str, float]) -> None:
        for key, value in given.items():
            if key not in info.params:
                self.error(
                    path + (key,),
                    f"'{key}' is not a parameter of {info.name}",
                    did_you_mean(key, info.params),
                )
            elif info.params[key].positive and not value > 0:
                self.error(
                    path + (key,), f"{key} must be > 0 ({info.params[key].unit}), got {value:g}"
                )

    def ref(self, path: PathKey, ref: m.NeuronRef, sizes: dict[str, int]) -> None:
        if ref.population not in sizes:
            self.unknown(path, "population", ref.population, sizes)
            return
        size = sizes[ref.population]
        if ref.indices is not None:
            bad = [i for i in ref.indices if not 0 <= i < size]
            if bad:
                self.error(
                    path,
                    f"index {bad[0]} is out of range for '{ref.population}' ({size} neurons)",
                    f"indices must be in [0, {size})",
                )
            return
        for bound in (ref.start, ref.stop):
            if bound is not None and not -size <= bound <= size:
                self.error(
                    path,
                    f"slice {ref.text()} is out of range for '{ref.population}' ({size} neurons)",
                    f"bounds must be in [0, {size}]",
                )
                return
        if ref.step == 0:
            self.error(path, "slice step must not be 0")
        elif not ref.select(size):
            self.error(path, f"selection {ref.text()} is empty")

    def projection(self, path: PathKey, proj: m.Projection, sizes, vts, catalogue) -> None:
        self.ref(path + ("source",), proj.source, sizes)
        self.ref(path + ("target",), proj.target, sizes)
        syn = proj.synapse
        info = catalogue.SYNAPSE_MODELS.get(syn.model)
        if info is None:
            self.unknown(
                path + ("synapse", "model"), "synapse model", syn.model, catalogue.SYNAPSE_MODELS
            )
        else:
            self.params(path + ("synapse", "params"), info, syn.params)
        if syn.model == "stdp_dopamine_synapse" and syn.volume_transmitter is None:
            self.error(
                path + ("synapse",),
                "stdp_dopamine_synapse needs a volume_transmitter",
                "name one of bibi.brain.volume_transmitters",
            )
        if syn.volume_transmitter is not None:
            if syn.volume_transmitter not in vts:
                self.unknown(
                    path + ("synapse", "volume_transmitter"),
                    "volume transmitter",
                    syn.volume_transmitter,
                    vts,
                )
            if syn.model != "stdp_dopamine_synapse":
                self.warn(
                    path + ("synapse", "volume_transmitter"),
                    f"{syn.model} ignores its volume transmitter",
                )
        delay = proj.delay
        resolution = (
            self.spec.bibi.brain.resolution if self.spec.bibi and self.spec.bibi.brain else 0.1
        )
        if isinstance(delay, float) and delay < resolution:
            self.error(
                path + ("delay",),
                f"delay {delay:g} ms is shorter than the brain resolution {resolution:g} ms",
            )

    # ------------------------------------------------------------------ bodies
    def bodies(self, b: m.Bibi) -> None:
        for i, body in enumerate(b.bodies):
            path: PathKey = ("bibi", "bodies", i)
            if body.src:
                if not body.robot:
                    self.unsupported_file(
                        path + ("src",),
                        body.src,
                        "Gazebo robot model",
                        "bibikit loads robots from a bk:robot (URDF, SDF or MJCF)",
                    )
                else:
                    self.file(path + ("src",), body.src, "robot model", False, collect=False)
            if body.robot:
                model_path = self.file(
                    path + ("robot", "model"), body.robot.model, "robot model", True
                )
                if model_path is not None:
                    self.meshes(path + ("robot", "model"), model_path)

    def meshes(self, path: PathKey, model_path: Path) -> None:
        """Collect the meshes a URDF/SDF/MJCF model names (as spec files)."""
        from lxml import etree

        try:
            tree = etree.fromstring(
                read_capped(model_path),
                etree.XMLParser(
                    resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False
                ),
            )
        except (etree.XMLSyntaxError, ReadFailure) as error:
            self.error(path, f"robot model '{model_path.name}' is not valid XML: {error}")
            return
        refs = [el.get("filename") for el in tree.iter("mesh") if el.get("filename")]
        refs += [el.text.strip() for el in tree.iter("uri") if el.text]
        refs += [
            el.get("file") for el in tree.iter() if el.tag in ("mesh", "texture") and el.get("file")
        ]
        base = model_path.parent
        for ref in sorted(set(refs)):
            if "://" in ref:
                self.warn(path, f"mesh '{ref}' uses a URI scheme bibikit cannot resolve")
                continue
            try:
                resolved = resolve_ref(self.ctx.root, base, ref)
            except EscapesRoot as escape:
                self.error(path, f"mesh reference escapes the spec folder: {escape}")
                continue
            if not resolved.path.is_file():
                self.error(path, f"mesh '{ref}' named by '{model_path.name}' does not exist")
                continue
            self.ctx.add_file(resolved.relpath, read_capped(resolved.path))

    # ------------------------------------------------------------------ transfer functions
    def topics(self, b: m.Bibi) -> tuple[set[str], set[str]]:
        sensors: set[str] = set()
        actuators: set[str] = set()
        for body in b.bodies:
            if not body.robot:
                continue
            s, a = body.robot.sensors, body.robot.actuators
            sensors |= {x.topic for x in (s.imu, s.joint_states, s.base_pose) if x}
            actuators |= {x.topic for x in (a.diff_drive, a.joint_velocity, a.joint_torque) if x}
        return sensors, actuators

    def transfer_functions(self, b: m.Bibi, sizes: dict[str, int]) -> None:
        base: PathKey = ("bibi", "transfer_functions")
        names: list[tuple[PathKey, str]] = []
        signals = [tf.name for tf in b.transfer_functions if isinstance(tf, m.SignalTF)]
        sensors, actuators = self.topics(b)
        has_robot = any(body.robot for body in b.bodies)
        for i, tf in enumerate(b.transfer_functions):
            path = base + (i,)
            if isinstance(tf, m.PythonTF):
                for name in self.python_tf(path, tf):
                    names.append((path, name))
                continue
            if isinstance(tf, m.XmlTF):
                self.warn(
                    path,
                    "NRP 2018-06 XML transfer functions are not run by bibikit",
                    "rewrite it as a PythonTransferFunction or a bk: declarative TF",
                )
                continue
            names.append((path + ("name",), tf.name))
            if isinstance(tf, m.SignalTF):
                for j, term in enumerate(tf.terms):
                    if has_robot and term.topic not in sensors | actuators:
                        self.unknown(
                            path + ("terms", j, "topic"), "topic", term.topic, sensors | actuators
                        )
                continue
            for key in ("signal", "sign_signal"):
                value = getattr(tf, key, None)
                if value is not None and value not in signals:
                    self.unknown(path + (key,), "signal", value, signals)
            self.ref(path + ("population",), tf.population, sizes)
            if isinstance(tf, m.TwistDecoder):
                if tf.multiplier:
                    self.ref(path + ("multiplier", "population"), tf.multiplier.population, sizes)
                if has_robot and tf.topic not in actuators:
                    self.unknown(path + ("topic",), "actuator topic", tf.topic, actuators)
            if isinstance(tf, m.GaussianEncoder) and not tf.range[0] < tf.range[1]:
                self.error(
                    path + ("range",),
                    f"range [{tf.range[0]:g}, {tf.range[1]:g}] must go from low to high",
                )
            if isinstance(tf, m.DopamineRule) and tf.max < tf.min:
                self.error(path + ("max",), f"max ({tf.max:g} Hz) is below min ({tf.min:g} Hz)")
        self.unique(names, "transfer function name")

    def python_tf(self, path: PathKey, tf: m.PythonTF) -> tuple[str, ...]:
        if tf.src:
            file = self.file(path + ("src",), tf.src, "transfer function file", self.extended)
            if file is None:
                return ()
            try:
                code = read_capped(file).decode("utf-8")
            except (ReadFailure, UnicodeDecodeError) as error:
                self.error(path + ("src",), f"cannot read '{tf.src}': {error}")
                return ()
            source = TFSource(code, display_name(file), 1, dotted(path))
        elif tf.code:
            code, dropped = normalise_inline(tf.code)
            where = self.where(path + ("code",))
            source = TFSource(code, where.file, where.line + dropped, dotted(path))
        else:
            self.error(path, "the transfer function has neither src nor inline code")
            return ()
        problems, info = check_tf(source)
        self.out.extend(problems)
        return info.names

    def recording(self, b: m.Bibi) -> None:
        if not b.recording:
            return
        populations = [p.name for p in b.brain.populations] if b.brain else []
        projections = [p.name for p in b.brain.projections] if b.brain else []
        for i, name in enumerate(b.recording.voltages):
            if name not in populations:
                self.unknown(("bibi", "recording", "voltages", i), "population", name, populations)
        for i, name in enumerate(b.recording.weights):
            if name not in projections:
                self.unknown(("bibi", "recording", "weights", i), "projection", name, projections)

    def configurations(self) -> None:
        """NRP frontend files: only checked not to escape the folder."""
        e, b = self.spec.experiment, self.spec.bibi
        refs = [
            (("experiment", "configurations", i, "src"), c.src)
            for i, c in enumerate(e.configurations if e else [])
        ]
        refs += [
            (("bibi", "configurations", i, "src"), c.src)
            for i, c in enumerate(b.configurations if b else [])
        ]
        for path, ref in refs:
            try:
                resolve_ref(self.ctx.root, self.ctx.root, ref)
            except EscapesRoot as escape:
                self.error(path, f"reference escapes the spec folder: {escape}")


def _uses_extension(spec: m.SpecModel) -> bool:
    """Whether the spec says anything only bibikit understands (then it is meant to run)."""
    e, b = spec.experiment, spec.bibi
    if e and (e.events or (e.environment and e.environment.world)):
        return True
    if b and (b.brain or b.recording or any(body.robot for body in b.bodies)):
        return True
    return bool(b and any(not isinstance(tf, (m.PythonTF, m.XmlTF)) for tf in b.transfer_functions))


def check_all(spec: m.SpecModel, ctx: _Context) -> list[Diagnostic]:
    """Every cross-reference, timing, file and transfer-function check of ``spec``."""
    checks = _Checks(spec, ctx)
    if spec.experiment:
        checks.experiment(spec.experiment)
    if spec.bibi:
        checks.bibi(spec.bibi)
    checks.configurations()
    return checks.out
