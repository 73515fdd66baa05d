"""Checks across the model: names that must exist, sizes, timing ratios, NEST names, files.

pydantic checks each value alone; these checks need the whole spec (does the population a
projection names exist, is the control period a multiple of the brain resolution, is the
robot model present). Each records diagnostics; none raises. The brain and transfer function
checks live in ``check_brain`` and ``check_tfs``; this module checks the experiment, bodies
and recording, and runs them all.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from bibikit.errors import UserError
from bibikit.spec import model as m
from bibikit.spec.check_brain import BrainChecks
from bibikit.spec.check_machines import MachineChecks
from bibikit.spec.check_nrpcore import NrpCoreChecks
from bibikit.spec.check_tfs import TransferFunctionChecks
from bibikit.spec.diagnostics import Diagnostic, did_you_mean
from bibikit.spec.files import EscapesRoot, ReadFailure, read_capped, resolve_ref
from bibikit.spec.sourcemap import PathKey
from bibikit.vocabulary import UNSUPPORTED_MODES, Mode

if TYPE_CHECKING:
    from bibikit.spec.loader import _Context



class _Checks(BrainChecks, TransferFunctionChecks, MachineChecks, NrpCoreChecks):
    """All checks of one spec."""

    def experiment(self, e: m.Experiment) -> None:
        base: PathKey = ("experiment",)
        env = e.environment
        if env and env.src:
            self.world(base + ("environment",), env)
        self.state_machines(e, self.world_of(env))
        if e.timeout_time == "real":
            self.warn(
                base + ("timeout_time",),
                "bibikit times out in simulated time only; the timeout counts simulated seconds",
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

    def world(self, path: PathKey, env: m.Environment) -> None:
        """An NRP world: say which stand-in runs (and check it), or that there is none."""
        from bibikit.spec.stand_ins import environment_world, missing_message, stand_in

        found = stand_in(env.src, "world")
        if found is None:
            if env.world is not None:
                self.unsupported_file(path + ("src",), env.src or "", "Gazebo world",
                                      "bibikit builds the world from bk:world")
            else:
                message, hint = missing_message(env.src or "", "world")
                outcome = "bibikit run will fail" if self.robot_ids() else "it runs brain only"
                self.warn(path + ("src",), f"{message}: {outcome}", hint)
            return
        self.warn(path + ("src",), f"NRP world '{env.src}': bibikit runs its stand-in "
                  f"{found.library_name}, {found.note}")
        try:
            environment_world(env)
        except UserError as error:
            self.error(path + ("world",), error.message, error.hint)
            return
        self.ctx.add_library_file(found.library_name, read_capped(found.path))

    def world_of(self, env: m.Environment | None) -> m.World | None:
        """The world the experiment runs in (a stand-in's, changed by a bk:world), if it
        can be resolved."""
        from bibikit.spec.stand_ins import environment_world

        try:
            return environment_world(env).node
        except UserError:
            return None  # reported by world()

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
            links = self.links.get(push.robot_id)
            if push.link is not None and links is not None and push.link not in links:
                self.unknown(base + ("pushes", i, "link"), "link", push.link, links)

    def bibi(self, b: m.Bibi) -> None:
        base: PathKey = ("bibi",)
        if b.mode in UNSUPPORTED_MODES:
            self.warn(
                base + ("mode",),
                f"{UNSUPPORTED_MODES[Mode(b.mode)]} mode is not supported; "
                "bibikit runs its own engines (numpy or NEST)",
            )
        if b.ext_robot_controller:
            self.external_controller(base + ("ext_robot_controller",), b)
        self.unique(
            ((base + ("bodies", i, "robot_id"), body.robot_id) for i, body in enumerate(b.bodies)),
            "robot id",
        )
        self.timing(b)
        sizes = self.brain(b)
        self.bodies(b)
        self.data_files(b)
        self.transfer_functions(b, sizes)
        self.recording(b)

    def external_controller(self, path: PathKey, b: m.Bibi) -> None:
        """An NRP external robot controller: not run; fatal unless the stand-in needs none."""
        from bibikit.spec.stand_ins import external_controller_problem, stand_in

        problem = external_controller_problem(b)
        if problem is not None:
            self.warn(path, f"{problem[0]}: bibikit run will fail", problem[1])
            return
        notes = [dict(found.needs_no)[b.ext_robot_controller] for body in b.bodies
                 if (found := stand_in(body.src, "robot")) is not None
                 and b.ext_robot_controller in dict(found.needs_no)]
        self.warn(path, f"the external robot controller '{b.ext_robot_controller}' is not "
                  f"run: {notes[0]}")

    def bodies(self, b: m.Bibi) -> None:
        for i, body in enumerate(b.bodies):
            path: PathKey = ("bibi", "bodies", i)
            if body.robot is not None and body.robot.model is not None:
                if body.src:
                    self.file(path + ("src",), body.src, "robot model", False, collect=False)
                self.robot_model(path, body.robot_id, body.robot)
            else:
                self.stand_in_robot(path, body)

    def stand_in_robot(self, path: PathKey, body: m.Body) -> None:
        """An NRP bodyModel without a bk:robot model: say which stand-in runs (and check it),
        or that there is none."""
        from bibikit.spec.stand_ins import body_robot, missing_message, stand_in

        found = stand_in(body.src, "robot")
        if found is None:
            if body.robot is not None:
                self.error(path + ("robot",), "a bk:robot without a model needs an NRP "
                           "bodyModel bibikit has a stand-in for" +
                           (f" ('{body.src}' has none)" if body.src else ""),
                           "give the robot a model (a URDF, SDF or MJCF file)")
            elif body.src:
                message, hint = missing_message(body.src, "robot")
                self.warn(path + ("src",), f"{message}: bibikit run will fail", hint)
            return
        self.warn(path + ("src",), f"NRP robot model '{body.src}': bibikit runs its stand-in "
                  f"{found.library_name}, {found.note}")
        try:
            robot = body_robot(body).node
        except UserError as error:
            self.error(path + ("robot",), error.message, error.hint)
            return
        self.ctx.add_library_file(found.library_name, read_capped(found.path))
        self.robot_model(path, body.robot_id, robot)

    def robot_model(self, path: PathKey, robot_id: str, robot: m.Robot) -> None:
        """Find the robot model in the spec folder, else in bibikit's robot library, and check
        it; a model in neither is an error listing the library's robots."""
        from bibikit.spec.library import ROBOTS_PACKAGE, library_model, robot_names

        ref, at = robot.model or "", path + ("robot", "model")
        resolved = self.inside(at, ref, "robot model")
        if resolved is None:
            return
        if resolved.path.is_file():
            model_path = self.file(at, ref, "robot model", True)
            if model_path is not None:
                self.robot_file(path, robot_id, robot, model_path, self.ctx.root,
                                self.ctx.add_file)
            return
        found = library_model(ref)
        if found is None:
            self.error(at, f"robot model '{ref}' does not exist",
                       f"give a model file inside the spec folder, or a library robot: "
                       f"{', '.join(robot_names()) or 'none'}")
            return
        name, model_path = found
        self.ctx.add_library_file(f"{ROBOTS_PACKAGE}/{name}", read_capped(model_path))
        folder = model_path.parent
        self.robot_file(path, robot_id, robot, model_path, folder,
                        lambda rel, data: self.ctx.add_library_file(
                            f"{ROBOTS_PACKAGE}/{folder.name}/{rel}", data))

    def robot_file(self, path: PathKey, robot_id: str, robot: m.Robot, model_path: Path,
                   root: Path, collect: Callable[[str, bytes], None]) -> None:
        """Check the links and joints the robot names exist; collect its meshes (which must
        stay inside ``root``, the spec folder or the library robot's folder, or be files of
        the installed pybullet_data)."""
        model_ref = path + ("robot", "model")
        if model_path.suffix.lower() == ".zip":
            self.zipped_robot(path, robot_id, robot, model_path)
            return
        found = self.read_model(model_ref, model_path, f"robot model '{model_path.name}'")
        if found is None:
            return
        self.parts_exist(path, robot, model_path.name, found.links, found.joints)
        self.links[robot_id] = found.links
        for ref in found.meshes:
            self.mesh(model_ref, model_path, root, ref, collect)

    def zipped_robot(self, path: PathKey, robot_id: str, robot: m.Robot,
                     model_path: Path) -> None:
        """A robot model packed in a zip: the archive is safe, holds a model, and the model's
        meshes are in it."""
        from bibikit.spec.model_zip import read_zipped_robot

        model_ref = path + ("robot", "model")
        try:
            packed, found = read_zipped_robot(read_capped(model_path), model_path.name)
        except ReadFailure as error:
            self.error(model_ref, f"cannot read '{model_path.name}': {error}")
            return
        except UserError as error:
            self.error(model_ref, error.message, error.hint)
            return
        self.parts_exist(path, robot, packed.model, found.links, found.joints)
        self.links[robot_id] = found.links
        for ref in packed.missing(found.meshes):
            self.error(model_ref, f"the model {packed.model} in '{model_path.name}' names "
                       f"'{ref}', which the archive does not hold")

    def parts_exist(self, path: PathKey, robot: m.Robot, model: str, links: frozenset[str],
                    joints: frozenset[str]) -> None:
        """Every link and joint the robot's sensors and actuators name is in its model."""
        s, a = robot.sensors, robot.actuators
        named_links = [(("robot", "base_link"), robot.base_link)]
        for key in ("imu", "camera", "laser"):
            sensor = getattr(s, key)
            if sensor:
                named_links.append((("robot", "sensors", key, "link"), sensor.link))
        named_links += [(("robot", "sensors", "cameras", i, "link"), camera.link)
                        for i, camera in enumerate(s.cameras)]
        named_joints: list[tuple[PathKey, str]] = [
            (("robot", "joint_pairs", i, "joints", k), name)
            for i, pair in enumerate(robot.joint_pairs) for k, name in enumerate(pair.joints)]
        with_virtual = joints | set(robot.virtual_joints())
        may_be_virtual: list[tuple[PathKey, str]] = []  # may name a pair's virtual joint
        if s.joint_states:
            may_be_virtual += [(("robot", "sensors", "joint_states", "joints", i), j)
                               for i, j in enumerate(s.joint_states.joints)]
        if a.diff_drive:
            drive = ("robot", "actuators", "diff_drive")
            named_joints += [(drive + (k,), getattr(a.diff_drive, k))
                             for k in ("left_joint", "right_joint")]
            for k in ("left_followers", "right_followers"):
                named_joints += [(drive + (k, i), j)
                                 for i, j in enumerate(getattr(a.diff_drive, k))]
        for key in ("joint_velocity", "joint_torque", "joint_position"):
            actuator = getattr(a, key)
            if actuator:
                may_be_virtual += [(("robot", "actuators", key, "joints", i), j)
                                   for i, j in enumerate(actuator.joints)]
        if a.joint_position:
            initial = ("robot", "actuators", "joint_position", "initial_positions")
            may_be_virtual += [(initial + (j,), j) for j in a.joint_position.initial_positions]
        for kind, named, valid in (("link", named_links, links), ("joint", named_joints, joints),
                                   ("joint", may_be_virtual, with_virtual)):
            for sub, name in named:
                if name is not None and name not in valid:
                    self.error(path + sub, f"unknown {kind} '{name}' (not in {model})",
                               did_you_mean(name, valid))

    def mesh(self, at: PathKey, model_path: Path, root: Path, ref: str,
             collect: Callable[[str, bytes], None]) -> None:
        """One mesh a robot model names: a file inside ``root`` (collected) or of an
        installed package, pybullet_data or icub-models (used in place, not collected)."""
        from bibikit.spec.library import INSTALLED_SCHEMES, PYBULLET_DATA, installed_file

        if ref.startswith(INSTALLED_SCHEMES):
            if installed_file(ref) is None:
                package = "pybullet_data" if ref.startswith(PYBULLET_DATA) else "icub-models"
                self.error(at, f"mesh '{ref}' named by '{model_path.name}' is not a file of "
                           f"the installed {package}", f"reinstall {package}")
            return
        if "://" in ref:
            self.warn(at, f"mesh '{ref}' uses a URI scheme bibikit cannot resolve")
            return
        try:
            resolved = resolve_ref(root, model_path.parent, ref)
        except EscapesRoot as escape:
            self.error(at, f"mesh reference escapes the spec folder: {escape}")
            return
        if not resolved.path.is_file():
            self.error(at, f"mesh '{ref}' named by '{model_path.name}' does not exist")
            return
        collect(resolved.relpath, read_capped(resolved.path))

    def recording(self, b: m.Bibi) -> None:
        if not b.recording or (b.brain is None and b.brain_model and b.brain_model.file):
            return  # a brain script's names are known once it runs (checked then)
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


def check_all(spec: m.SpecModel, ctx: _Context) -> list[Diagnostic]:
    """Every cross-reference, timing, file and transfer-function check of ``spec``."""
    checks = _Checks(spec, ctx)
    if spec.bibi:
        checks.bibi(spec.bibi)
    if spec.experiment:
        checks.experiment(spec.experiment)
    if spec.nrp_core:
        checks.nrp_core(spec.nrp_core)
    checks.configurations()
    return checks.out
