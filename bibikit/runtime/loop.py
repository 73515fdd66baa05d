"""The closed loop of one run: brain engine, world, controller and recorder in lock-step, built
from a compiled :class:`RunPlan`; the only place the order of a control period lives (and, for
an NRP-core config, the order of NRP-core's own loop: :class:`FTILoop`, at the end).

``ClosedLoop(plan, ...)`` builds what the plan says (nothing is added to it); ``step()``
advances one control period; ``run()`` steps to the plan's duration and finishes the
recording; ``reset()`` goes back to t = 0 in place (world and engine state reset, transfer
functions and state machines made afresh from the plan, a new recording); ``close(status)``
finishes the recording and releases the world and the engine (safe to call twice; a context
manager closes on exit). The public :class:`bibikit.Experiment` wraps it with loading and
compiling.

One control period, as the NRP's Closed Loop Engine did it, made deterministic:
1. the controller sees the sensors of the end of the last period: the spec's robot-to-neuron
   transfer functions set the brain's inputs (a controller that takes the brain's place, an
   agent or a classical baseline, gives its commands for this period instead);
2. the brain advances one period (in steps of its resolution) and the world advances one
   period (in its physics substeps), applying the commands it holds;
3. neuron-to-robot transfer functions read the brain and publish commands, applied from the
   next period on (the NRP's one-period latency);
4. the recorder writes the period; events fire (falls, resets, pushes); the state machines
   advance (and may change the world, e.g. a screen's material, for the next period).
Wall-clock time never enters the loop or the recording.
"""

from __future__ import annotations

import heapq
import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from types import TracebackType
from typing import Any, Self

from bibikit.brain import EngineOptions, get_engine
from bibikit.errors import UserError
from bibikit.msgs.ros_client import serving
from bibikit.profiling import StageTimer
from bibikit.record import LiveOptions, Recorder, base_manifest, check_writable, encode
from bibikit.runtime.controller import Controller, SpecBrain
from bibikit.runtime.engine_failure import EngineFailure
from bibikit.runtime.interrupts import close_for, step_until
from bibikit.runtime.machine_view import MachineView
from bibikit.runtime.results import RunSummary
from bibikit.runtime.run_plan import RunPlan
from bibikit.runtime.stages import BRAIN, TimedEngine
from bibikit.runtime.topics import TopicRecorder
from bibikit.sandbox import Sandbox
from bibikit.simtime import NS_PER_S, steps_per
from bibikit.statemachine import StateMachines
from bibikit.tf import MONITOR_SCHEMAS, TFHost
from bibikit.vocabulary import RECORDING_FORMAT, RESET_EVENT

Event = tuple[str, dict[str, Any]]
PHYSICS = "physics"


class ClosedLoop:
    """One run of a compiled experiment, recorded to ``out``.

    Args:
        plan: the compiled experiment.
        out: the MCAP file to write (None: record nothing).
        engine: brain engine name (``numpy`` or ``nest``).
        threads: brain engine threads (recorded): NEST's local_num_threads (its results
            depend on them); the numpy engine's kernel beside the physics with 2, in turn
            with 1 (the same results) [the engine's choice: 1].
        gui: open pybullet's window.
        profile: time each stage of the loop (:attr:`profile`, the run summary's
            ``profile``); off, nothing is timed.
        sandbox: where the spec's Python runs [restricted, default limits].
        controller: what takes the brain's place (no engine and no transfer function is
            built); None: the spec's brain and transfer functions.
        live: serve the run live to Foxglove while it runs (:mod:`bibikit.record.live`).
    """

    def __init__(
        self,
        plan: RunPlan,
        *,
        out: Path | None,
        engine: str = "numpy",
        threads: int | None = None,
        gui: bool = False,
        profile: bool = False,
        sandbox: Sandbox | None = None,
        controller: Controller | None = None,
        live: LiveOptions | None = None,
    ) -> None:
        if out is not None:
            check_writable(out)  # before minutes of building, where it can be known
        self.plan = plan
        self.sandbox = sandbox if sandbox is not None else Sandbox()
        self.profile: StageTimer | None = StageTimer() if profile else None
        self._out = out
        self._given = controller
        self._live = live
        self._closed = False
        self._finished = False
        self._world: Any = None
        self._engine: Any = None
        self.recorder: Any = None
        self._services: Any = None  # the Gazebo services TFs and state machines call
        self._brain_steps = steps_per(plan.period_ns, round(plan.network.resolution_ms * 1e6))
        self._start_tfs(plan.seed)
        try:
            if controller is None:
                engine_class = get_engine(engine)
                if threads is None:
                    threads = engine_class.default_threads(plan.world is not None)
                options = EngineOptions(threads=threads, seed=plan.seed)
                self._engine = engine_class(plan.network, options)
            if plan.world is not None:
                from bibikit.world import World

                self._world = World(plan.world, seed=plan.seed, gui=gui)
            self._time_parts()
            self._open_recording()
        except BaseException:
            self._release()
            raise
        self._start()

    # -- building --------------------------------------------------------------------------
    def _start_tfs(self, machine_seed: int) -> None:
        """The spec's transfer functions (none with a controller) and the state machines
        (from ``machine_seed``) made afresh from the plan."""
        plan = self.plan
        self.tfs: TFHost | None = None
        if self._given is None:
            self.tfs = TFHost(plan.seed, plan.period_ns, plan.network, plan.populations,
                              plan.views, python_tfs=plan.python_tfs,
                              declarative_tfs=plan.declarative_tfs, devices=plan.devices,
                              mode=plan.mode, sandbox=self.sandbox, data_files=plan.data_files)
        self.controller: Controller = self._given or SpecBrain(self.tfs)  # type: ignore[arg-type]
        self.machines = StateMachines(plan.state_machines, machine_seed, self.sandbox)

    def _time_parts(self) -> None:
        """The callables a period goes through: the parts themselves, or (profiling) the
        parts timed as their stages."""
        timer, world = self.profile, self._world
        wrap = timer.wrap if timer is not None else (lambda _stage, f: f)
        self._io_engine = self._engine
        if self._engine is not None:
            self._start_brain = wrap(BRAIN, self._engine.start_advance)
            self._finish_brain = wrap(BRAIN, self._engine.finish_advance)
            if timer is not None:
                self._io_engine = TimedEngine(self._engine, timer)
        if world is not None:
            self._advance_world = wrap(PHYSICS, world.advance)
            self._read_world = wrap(PHYSICS, world.sensor_messages)
            self._world_events = wrap(PHYSICS, world.check_events)
            self._apply = wrap(PHYSICS, world.apply)
            self._reset_pose = wrap(PHYSICS, world.reset_robot)
            if timer is not None:
                world.time_cameras(timer.wrap)
        self._step_machines = wrap("state machines", self.machines.step)

    def _open_recording(self) -> None:
        """Start the recording (and the topic encoder writing into it)."""
        self.topics: TopicRecorder | None = None
        self._record_period: Any = None
        if self._out is None:
            return
        self.recorder = Recorder(self._out, manifest=self._manifest(),
                                 attachments=self.plan.origin.attachments, live=self._live)
        if self._live is not None and self._live.port == 0:  # a reset keeps the port
            self._live = replace(self._live, port=self.recorder.live.port)
        self.topics = TopicRecorder(self.recorder, self.plan, self.plan.network.resolution_ms,
                                    self._world)
        if self.profile is not None:
            self.topics.instrument(self.profile)
        self._record_period = self.topics.period

    def _start(self) -> None:
        """t = 0: bind the controller, take the first readings a recording needs."""
        self._finished = False
        self.now_ns = 0
        self.counts: Counter[str] = Counter()
        self.status = "running"
        self._sensors: dict[str, Any] | None = None  # read when first needed
        self._commands: dict[str, Any] = {}  # the latest on each topic, as recorded
        self._services = None
        if self._world is not None:
            from bibikit.world.services import GazeboServices

            self._services = GazeboServices(self._world, self.plan.world.files_root)
            self._actuated = frozenset(self._world.actuator_topics)
        if self.tfs is not None:
            self.tfs.bind(self._io_engine)
            if self.profile is not None:
                self.tfs.timed(self.profile)
        if self.topics is not None:
            self.topics.first_frames(self.sensors)
        self.sandbox.begin()

    def _manifest(self) -> dict[str, Any]:
        plan = self.plan
        return base_manifest(
            experiment=plan.name,
            seed=plan.seed,
            engine=self._engine.settings() if self._engine is not None else {"name": "none"},
            control_period_ns=plan.period_ns,
            duration_ns=plan.duration_ns,
            success=list(plan.success),
            populations=[{"name": name, "size": size} for name, size in plan.populations.items()],
            recording_level=plan.recording.level,
            recording_format=RECORDING_FORMAT,
            transfer_functions=[
                {"file": name, "sha256": digest}
                for name, digest in (self.tfs.sources if self.tfs is not None else ())
            ],
            **plan.origin.manifest(),
            **self.sandbox.describe(),
        )

    def _release(self) -> None:
        """Close the world and the engine (each safe to close twice)."""
        if self._world is not None:
            self._world.close()
        if self._engine is not None:
            self._engine.close()

    # -- stepping --------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        """Whether the plan's duration (if it has one) has been simulated."""
        return self.plan.duration_ns is not None and self.now_ns >= self.plan.duration_ns

    def step(self) -> list[Event]:
        """Advance one control period (see the module docstring for the order); return the
        period's events."""
        t_s = self.now_ns / NS_PER_S
        with serving(self._services):
            now = self.controller.before_advance(t_s, self.sensors)
            self._command(now)
            self._advance()
            later = self.controller.after_advance(t_s)
        self._command(later)
        self._commands.update(now)
        self._commands.update(later)
        self.now_ns += self.plan.period_ns
        self._sensors = None
        if self._record_period is not None:
            self._record_period(self.now_ns, self._io_engine, self.sensors, self._commands,
                                self._world)
        return self._events()

    def _command(self, commands: Mapping[str, Any]) -> None:
        """Hand the world the commands on its actuators' topics, in the order they were
        published (two actuators of one joint take turns); they act from its next advance."""
        if self._world is not None and commands:
            actuated = self._actuated
            for topic, message in commands.items():
                if topic in actuated:
                    self._apply(topic, message)

    def _advance(self) -> None:
        """The brain and the world advance one period: they need nothing from each other
        within it (the brain's inputs were set from the last period's sensors, the world's
        commands from its last outputs), so an engine that can runs beside the physics."""
        if self._engine is None:
            self._advance_world(self.plan.period_ns)
            return
        self._brain(self._start_brain, self._brain_steps)
        try:
            if self._world is not None:
                self._advance_world(self.plan.period_ns)
        finally:
            self._brain(self._finish_brain)

    def _brain(self, call: Any, *args: Any) -> None:
        try:
            call(*args)
        except UserError:
            raise
        except Exception as error:  # the engine's own check (NEST's), not a bibikit bug's
            raise EngineFailure.during(error, self._engine.name, self.plan.network,
                                        self.now_ns) from error

    @property
    def sensors(self) -> dict[str, Any]:
        """The robot's sensor messages at the end of the last period, by topic (read from the
        world when first asked for after it changed)."""
        if self._sensors is None:
            self._sensors = self._read_world() if self._world is not None else {}
        return self._sensors

    @property
    def engine(self) -> Any:
        """The brain engine (None when a controller takes the brain's place)."""
        return self._engine

    @property
    def world(self) -> Any:
        """The pybullet world (None for a brain-only run)."""
        return self._world

    def reset_robot(self, tilt: float = 0.0, axis: str = "pitch") -> None:
        """Put the robot back at its spawn pose, tilted by ``tilt`` rad about ``axis`` (the
        NRP's RESET_ROBOT_POSE); the controller is told."""
        self._reset_pose(tilt=tilt, axis=axis)
        self.controller.after_reset()
        self._sensors = None

    def _events(self) -> list[Event]:
        events: list[Event] = []
        if self._world is not None:
            world_events = self._world_events(self.now_ns)
            events += [(event.kind, event.data) for event in world_events]
            reset = any(event.kind == RESET_EVENT for event in world_events)
            if self.controller.reset_requested():
                self._reset_pose()
                events.append((RESET_EVENT, {"cause": "transfer function"}))
                reset = True
            if reset:
                self.controller.after_reset()
                self._sensors = None
        events += self.controller.events()
        if len(self.machines):
            with serving(self._services):
                events += self._step_machines(MachineView(self._world, self.now_ns))
        if self._services is not None:
            events += self._services.events()
        if self.tfs is not None:
            for topic, payload in self.tfs.monitor_messages():
                if self.topics is not None and self.topics.full:
                    self.recorder.register(topic, *MONITOR_SCHEMAS[topic])
                    self.recorder.write(topic, self.now_ns, encode(payload))
        for kind, data in events:
            self.counts[kind] += 1
            if self.recorder is not None:
                self.recorder.event(self.now_ns, kind, data)
        return events

    def run(self, until_ns: int | None = None, progress: Any = None) -> RunSummary:
        """Step to ``until_ns`` (default: the plan's duration), finish the recording as
        ``completed`` and return the run summary (the world and the engine stay, for a
        :meth:`reset`, until :meth:`close`; a failed or interrupted run is closed).

        Args:
            until_ns: simulated time to stop at (ns).
            progress: optional callable ``progress(loop)`` called after every period.
        """
        until = self.plan.duration_ns if until_ns is None else until_ns
        if until is None:
            raise UserError("the spec sets no duration",
                            hint="set experiment.timeout (s), or give a duration to run")
        started = time.perf_counter()
        periods = step_until(self, until, progress)
        digest = self.finish("completed")
        return self.summary(digest, time.perf_counter() - started, periods)

    def summary(self, digest: str, wall_s: float, periods: int = 0) -> RunSummary:
        """The run summary (``bibikit run --json``, docs/python.md), with the stage breakdown
        of ``periods`` periods when profiling."""
        profile = self.profile.breakdown(wall_s, periods) if self.profile else None
        return RunSummary(
            digest=digest,
            recording=str(self.recorder.path) if self.recorder is not None else "",
            seed=self.plan.seed,
            engine=self._engine.name if self._engine else "",
            status=self.status,
            sim_time_s=self.now_ns / NS_PER_S,
            wall_s=wall_s,
            events=dict(sorted(self.counts.items())),
            profile=profile,
        )

    # -- resetting and closing -------------------------------------------------------------
    def reset(self, seed: int | None = None) -> None:
        """Back to t = 0 in place: the recording so far is finished (``stopped``, or
        ``completed`` at the end of the duration) and a new one started at the same path; the
        world and the engine are reset, the transfer functions and state machines made afresh
        from the plan. What follows is the run a new loop of the plan would make.

        Args:
            seed: the world's and the state machines' seed [the plan's] (the network and the
                transfer functions keep the plan's).
        """
        if self._closed:
            raise UserError("the run is closed", hint="start a new one")
        self.finish("completed" if self.done else "stopped")
        if self._world is not None:
            self._world.reset(self.plan.seed if seed is None else seed)
        if self._engine is not None:
            self._engine.reset()
        self._start_tfs(self.plan.seed if seed is None else seed)
        self._time_parts()
        self._open_recording()
        self._start()

    def finish(self, status: str = "completed", reason: str | None = None) -> str:
        """Finish the run: attach the CSV recorders' files and close the recording with a
        final event saying how it ended (once). Its digest ("" when nothing is recorded)."""
        if not self._finished:
            self._finished = True
            self.status = status
            if self.recorder is not None:
                for name, text in (self.tfs.csv_files() if self.tfs else {}).items():
                    self.recorder.attach(f"csv/{name}", text.encode("utf-8"), self.now_ns)
                self.recorder.close(f"{status}: {reason}" if reason else status)
        return self.recorder.digest if self.recorder is not None else ""

    def close(self, status: str = "completed", reason: str | None = None) -> str:
        """:meth:`finish` the run, then release the engine and the world (safe to call
        twice). Returns the recording's digest."""
        digest = self.finish(status, reason)
        if not self._closed:
            self._closed = True
            self._release()
        return digest

    def close_for(self, error: BaseException | None) -> str:
        """Close with the status an exception (or its absence) means; returns the digest."""
        return close_for(self, error)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self.close_for(error)


# -- NRP-core's loop --------------------------------------------------------------------------
"""NRP-core's Fixed Time Increment loop: the one place an NRP-core experiment's engines are
stepped, and the order of one iteration.

As NRP-core's ``FTILoop::runLoop`` (its simulation loop and synchronisation pages) does it, in
one process and deterministically. Engines wait in a queue ordered by the time their current
step ends (ties in the order they were queued: the config's order at t = 0). One iteration:

1. the engines whose steps end first are taken from the queue (the synced engines ``L``);
   the simulation time is that end time (every engine is synced at t = 0);
2. (their steps are done: ``on_sync`` is told, for the recording);
3. the datapacks the functions request of the engines in ``L`` (and those the recording
   names) are read from them into the cache;
4. the preprocessing functions of each engine in ``L`` run, their datapacks cached;
5. the transceiver functions of each engine in ``L`` run;
6. the status function runs (every iteration);
7. the transceiver functions' datapacks are sent to their engines if those are in ``L``
   (others' are dropped, as NRP-core does);
8. each engine in ``L`` steps again by its timestep (from where it is), and is queued at
   the time that step ends; the iteration count goes up.

The loop needs only what it calls: engines with ``name``, ``timestep_ns``, ``time_ns``,
``initialize``, ``run_step``, ``get_datapacks``, ``set_datapacks``; functions with
``new_iteration``, ``requested``, ``receive``, ``preprocess``, ``transceive``, ``status``.
"""


@dataclass(frozen=True)
class Iteration:
    """What one iteration did.

    Args:
        time_ns: the simulation time of the iteration.
        index: the iteration number (from 0).
        synced: the engines synced, in the order the loop took them.
        pulled: (engine, name, datapack) read from the engines.
        preprocessed: what preprocessing functions made (``Produced``).
        produced: what transceiver functions made (``Produced``).
        sent: the datapacks of ``produced`` that reached their engines.
        status: the status function's result, or None.
    """

    time_ns: int
    index: int
    synced: tuple[str, ...]
    pulled: tuple[tuple[str, str, Any], ...] = ()
    preprocessed: tuple[Any, ...] = ()
    produced: tuple[Any, ...] = ()
    sent: tuple[Any, ...] = ()
    status: Any = None
    done: bool = field(default=False)


class FTILoop:
    """The FTI loop over in-process engines.

    Args:
        engines: the engines, in the config's order.
        functions: the datapack processing functions and their caches
            (:class:`bibikit.nrpcore.host.FunctionHost`).
        also: engine → datapacks to read besides those the functions request (the ones the
            recording names).
        on_sync: called with the time and the engines just synced, before their datapacks
            are read (their steps up to that time are done).
    """

    def __init__(self, engines: Sequence[Any], functions: Any,
                 also: Mapping[str, Sequence[str]] | None = None,
                 on_sync: Callable[[int, list[Any]], None] | None = None) -> None:
        self.engines = list(engines)
        self.functions = functions
        self.also = dict(also or {})
        self.on_sync = on_sync
        self.iteration = 0
        self.time_ns = 0
        self._queue: list[tuple[int, int, int]] = []
        self._queued = 0
        for index in range(len(self.engines)):
            self._push(0, index)

    def _push(self, time_ns: int, index: int) -> None:
        heapq.heappush(self._queue, (time_ns, self._queued, index))
        self._queued += 1

    def initialize(self) -> None:
        """Initialize every engine, in order (NRP-core's ``initLoop``)."""
        for engine in self.engines:
            engine.initialize()

    @property
    def next_ns(self) -> int:
        """When the next iteration happens: the end of the first step to end."""
        return self._queue[0][0] if self._queue else self.time_ns

    def _requests(self, engine: Any, requested: Mapping[str, Sequence[str]]) -> list[str]:
        names = list(requested.get(engine.name, ()))
        names += [n for n in self.also.get(engine.name, ()) if n not in names]
        return names

    def step(self) -> Iteration:
        """Run one iteration (the module docstring gives its order)."""
        time_ns = self.next_ns
        synced: list[int] = []
        while self._queue and self._queue[0][0] <= time_ns:
            synced.append(heapq.heappop(self._queue)[2])
        engines = [self.engines[i] for i in synced]
        self.time_ns = time_ns
        if self.on_sync is not None:
            self.on_sync(time_ns, engines)
        functions = self.functions
        functions.new_iteration(time_ns, self.iteration)
        requested = functions.requested()
        pulled = []
        for engine in engines:
            got = engine.get_datapacks(self._requests(engine, requested))
            functions.receive(engine.name, got)
            pulled += [(engine.name, name, datapack) for name, datapack in got.items()]
        preprocessed = [item for engine in engines for item in functions.preprocess(engine.name)]
        produced = [item for engine in engines for item in functions.transceive(engine.name)]
        status = functions.status()
        names = {engine.name for engine in engines}
        sent = [item for item in produced if item.datapack.engine_name in names]
        for engine in engines:
            engine.set_datapacks([item.datapack for item in sent
                                  if item.datapack.engine_name == engine.name])
        for index, engine in zip(synced, engines, strict=True):
            run = time_ns - engine.time_ns + engine.timestep_ns
            if run > 0:
                engine.run_step(run)
                self._push(time_ns + engine.timestep_ns, index)
            else:  # ahead of the loop: wait for the others to catch up
                self._push(engine.time_ns, index)
        done = Iteration(time_ns, self.iteration, tuple(e.name for e in engines), tuple(pulled),
                         tuple(preprocessed), tuple(produced), tuple(sent), status,
                         bool(status is not None and status.done))
        self.iteration += 1
        return done
