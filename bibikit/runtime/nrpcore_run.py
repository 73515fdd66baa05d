"""One run of an NRP-core experiment: its engines and functions in bibikit's process, the FTI
loop over them, and the recording, built from a compiled
:class:`~bibikit.nrpcore.plan.NrpCorePlan`.

:class:`NrpCoreRun` has the lifecycle of :class:`bibikit.runtime.loop.ClosedLoop` (``step``,
``run``, ``close``, ``close_for``, the run summary), so :class:`bibikit.Experiment` and the
command line run either alike. The run ends at ``SimulationTimeout`` (simulated time: when the
next iteration would be at or after it) or when the status function says it is done.
"""

from __future__ import annotations

import time
from collections import Counter
from pathlib import Path
from typing import Any

from bibikit.errors import UserError
from bibikit.nrpcore.engine import EngineClient, RunContext
from bibikit.nrpcore.host import FunctionHost
from bibikit.nrpcore.plan import NrpCorePlan
from bibikit.record import Recorder, base_manifest, check_writable
from bibikit.runtime.loop import FTILoop, Iteration
from bibikit.runtime.interrupts import close_for, step_until
from bibikit.runtime.nrpcore_topics import NrpCoreTopics
from bibikit.runtime.results import RunSummary
from bibikit.sandbox import Sandbox
from bibikit.simtime import NS_PER_S
from bibikit.vocabulary import RECORDING_FORMAT

ENGINES: dict[str, tuple[str, str]] = {
    "nest_json": ("nest_engine", "NestJsonEngine"),
    "python_json": ("python_engine", "PythonJsonEngine"),
    "py_sim": ("pysim_engine", "PySimEngine"),
    "gazebo_grpc": ("gazebo_engine", "GazeboEngine"),
    "gazebo_json": ("gazebo_engine", "GazeboEngine"),
    "datatransfer_grpc_engine": ("engine", "DataTransferEngine"),
}
"""The in-process engine of each NRP-core engine type bibikit runs (module of
``bibikit.nrpcore``, class), imported when a config has one (pybullet only for worlds)."""


def engine_class(kind: str) -> type[EngineClient]:
    """The in-process engine class of an engine type."""
    from importlib import import_module

    module, name = ENGINES[kind]
    return getattr(import_module(f"bibikit.nrpcore.{module}"), name)

Event = tuple[str, dict[str, Any]]


class NrpCoreRun:
    """One run of a compiled NRP-core experiment, recorded to ``out``.

    Args:
        plan: the compiled experiment.
        out: the MCAP file to write.
        engine: the brain engine of its nest_json engines (``numpy`` or ``nest``).
        threads: the brain engine's threads.
        gui: open pybullet's window.
        sandbox: where the spec's Python runs [restricted, default limits].
    """

    def __init__(self, plan: NrpCorePlan, *, out: Path, engine: str = "numpy",
                 threads: int = 1, gui: bool = False, sandbox: Sandbox | None = None) -> None:
        check_writable(out)
        self.plan = plan
        self.sandbox = sandbox if sandbox is not None else Sandbox()
        self.counts: Counter[str] = Counter()
        self.status = "running"
        self.brain = engine
        self.profile = None
        self._closed = False
        self._done = False
        self._latest: dict[str, Any] = {}
        self.engines: list[EngineClient] = []
        context = RunContext(plan.seed, self.sandbox, engine, threads, gui)
        try:
            for engine_plan in plan.engines:
                self.engines.append(engine_class(engine_plan.kind)(engine_plan, context))
            self.functions = FunctionHost(plan.functions, plan.status_function,
                                          self.sandbox, plan.seed)
            self._check_names()
            self.recorder = Recorder(out, manifest=self._manifest(),
                                     attachments=plan.origin.attachments)
        except BaseException:
            self._release()
            raise
        self.topics = NrpCoreTopics(self.recorder, plan, self.engines)
        self.loop = FTILoop(self.engines, self.functions, also=self._recorded(),
                            on_sync=self._synced)
        try:
            self.loop.initialize()
        except BaseException as error:
            self.close("failed", str(error))
            raise
        self.sandbox.begin()

    def _check_names(self) -> None:
        known = {engine.name for engine in self.engines}
        for name in sorted(self.functions.engines_named() - known):
            from bibikit.spec.diagnostics import did_you_mean

            raise UserError(f"a function is linked to (or takes a datapack of) engine "
                            f"'{name}', which the config does not have",
                            hint=did_you_mean(name, known) or f"engines: {', '.join(known)}")

    def _recorded(self) -> dict[str, list[str]]:
        """Datapacks the recording names, read from their engines at each sync."""
        named = self.plan.recording.datapacks or ()
        out: dict[str, list[str]] = {}
        for engine, name in named:
            out.setdefault(engine, []).append(name)
        return out

    def _manifest(self) -> dict[str, Any]:
        plan = self.plan
        brains = [e.settings()["brain"] for e in self.engines if e.plan.kind == "nest_json"]
        populations = [{"name": name, "size": size} for e in self.engines
                       if e.plan.kind == "nest_json"
                       for name, size in e.settings()["populations"].items()]
        return base_manifest(
            experiment=plan.name, seed=plan.seed,
            engine=brains[0] if brains else {"name": self.brain},
            control_period_ns=min(e.timestep_ns for e in self.engines),
            duration_ns=plan.duration_ns, populations=populations,
            recording_level=plan.recording.level, recording_format=RECORDING_FORMAT,
            nrp_core={"engines": [e.settings() for e in self.engines],
                      "functions": [{"name": f.name, "file": f.script.filename,
                                     "active": f.active} for f in plan.functions]},
            transfer_functions=[{"file": f.script.filename, "sha256": _sha(f.script.code)}
                                for f in (*plan.functions, *filter(None, [
                                    plan.status_function]))],
            success=[], **plan.origin.manifest(), **self.sandbox.describe())

    def _release(self) -> None:
        for engine in self.engines:
            engine.close()

    # -- stepping --------------------------------------------------------------------------
    @property
    def now_ns(self) -> int:
        """The simulation time the run has reached: that of its next iteration."""
        return self.loop.next_ns if hasattr(self, "loop") else 0

    @property
    def done(self) -> bool:
        """Whether the run reached its timeout or the status function said it is done."""
        duration = self.plan.duration_ns
        return self._done or (duration is not None and self.now_ns >= duration)

    def _synced(self, time_ns: int, engines: list[EngineClient]) -> None:
        self.topics.synced(time_ns, engines)

    def step(self) -> list[Event]:
        """Run one iteration of the FTI loop; return its events."""
        done: Iteration = self.loop.step()
        self.topics.iteration(done)
        for engine, name, datapack in done.pulled:
            self._latest[f"/nrp_core/{engine}/{name}"] = datapack
        events: list[Event] = []
        if done.done:
            self._done = True
            events.append(("status_done", {"iteration": done.index,
                                           "time_s": done.time_ns / NS_PER_S}))
        for kind, data in events:
            self.counts[kind] += 1
            self.recorder.event(done.time_ns, kind, data)
        return events

    @property
    def sensors(self) -> dict[str, Any]:
        """An NRP-core run's sensors: the latest datapack read of each engine, by its topic
        (``/nrp_core/<engine>/<datapack>``)."""
        return dict(self._latest)

    @property
    def engine(self) -> NrpCoreRun:
        """What :class:`bibikit.Experiment` asks of a run's brain engine (spikes)."""
        return self

    @property
    def name(self) -> str:
        """The brain engine's name."""
        return self.brain

    def spikes(self) -> dict[str, Any]:
        """No per-period spikes here (they are recorded per engine step)."""
        return {}

    def run(self, until_ns: int | None = None, progress: Any = None) -> RunSummary:
        """Run to ``until_ns`` [the timeout] or until the status function is done, close
        the recording as ``completed`` and return the summary."""
        until = self.plan.duration_ns if until_ns is None else until_ns
        if until is None:
            raise UserError("the NRP-core config sets no SimulationTimeout",
                            hint="set SimulationTimeout (s), or give a duration to run")
        started = time.perf_counter()
        iterations = step_until(self, until, progress, going=lambda: not self._done)
        digest = self.close("completed")
        return self.summary(digest, time.perf_counter() - started, iterations)

    def summary(self, digest: str, wall_s: float, periods: int = 0) -> RunSummary:
        """The run summary of design.md's contract."""
        return RunSummary(digest=digest, recording=str(self.recorder.path), seed=self.plan.seed,
                          engine=self.brain, status=self.status,
                          sim_time_s=min(self.now_ns, self.plan.duration_ns or self.now_ns)
                          / NS_PER_S,
                          wall_s=wall_s, events=dict(sorted(self.counts.items())))

    # -- closing ---------------------------------------------------------------------------
    def close(self, status: str = "completed", reason: str | None = None) -> str:
        """Shut the engines down, finish the recording, release the simulators; the digest."""
        if self._closed:
            return self.recorder.digest
        self._closed = True
        failure: UserError | None = None
        if status != "failed":
            try:
                for engine in self.engines:
                    engine.shutdown()
            except UserError as error:  # a script's shutdown() failed: so did the run
                status, reason, failure = "failed", error.message, error
        self.status = status
        try:
            # the end at the time the engines reached, which a replay runs to
            digest = self.recorder.close(f"{status}: {reason}" if reason else status,
                                         at_ns=self.now_ns)
        finally:
            self._release()
        if failure is not None:
            raise failure
        return digest

    def close_for(self, error: BaseException | None) -> str:
        """Close with the status an exception (or its absence) means; returns the digest."""
        return close_for(self, error)


def _sha(code: str) -> str:
    import hashlib

    return hashlib.sha256(code.encode("utf-8")).hexdigest()
