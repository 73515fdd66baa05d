"""The public experiment object: load → compile → run, one control period at a time or whole.

``Experiment(spec)`` loads the spec if given a path (the same checks as ``bibikit validate``),
compiles it for a seed, and builds the closed loop; ``step()`` advances one control period and
returns an :class:`Observation`; ``run(duration)`` steps to the end and returns the
:class:`RunSummary`; ``reset(seed=...)`` starts a new run (in place for the same seed);
``close()`` finishes the recording.
It is a context manager (Gymnasium's small lifecycle: close is safe to call twice). The command
line is a thin layer over this class.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from types import TracebackType
from typing import Any, Self

from bibikit.record import LiveOptions
from bibikit.runtime.compile import compile_spec
from bibikit.runtime.loop import ClosedLoop
from bibikit.runtime.results import Observation, RunSummary
from bibikit.sandbox import Limits, Sandbox
from bibikit.simtime import NS_PER_S, s_to_ns
from bibikit.spec import Spec, load
from bibikit.spec.loader import Overrides


class Experiment:
    """One experiment, run and recorded.

    Args:
        spec: a loaded :class:`bibikit.spec.Spec`, or the path of an .exc, .bibi or YAML spec.
        seed: the experiment seed [the spec's].
        engine: brain engine, ``numpy`` (built in, numba-compiled) or ``nest``.
        out: the MCAP recording to write [a new file in a temporary folder].
        duration: simulated seconds of the run [the spec's timeout].
        overrides: spec overrides when ``spec`` is a path: ``["experiment.seed=3"]`` or
            ``{"experiment.seed": 3}`` (as :func:`bibikit.load` takes them).
        threads: brain engine threads: NEST's (its results depend on them); the numpy
            engine's kernel beside the physics with 2, in turn with 1 [the engine's choice].
        gui: open pybullet's window.
        profile: time each stage of every period; the summary's ``profile`` says where the
            wall time went (``bibikit run --profile``).
        trust: run the spec's Python with your full rights instead of the restricted policy
            (only for a spec whose author you trust; the limits still apply).
        limits: the per-call budget, load budget and memory ceiling of the spec's Python
            [:class:`bibikit.Limits` defaults: 1 s a call, 1024 MB].
        live: serve the run live to Foxglove on this port of 127.0.0.1 while it runs (0: any
            free port; :attr:`live_url` says where) [not served].
        realtime: with ``live``, run no faster than real time.

    Raises:
        SpecError: when the spec at ``spec`` has errors (``.diagnostics`` lists them).
        UserError: when the spec cannot be run as written, or the live view's port is taken.
    """

    def __init__(
        self,
        spec: Spec | str | Path,
        *,
        seed: int | None = None,
        engine: str = "numpy",
        out: str | Path | None = None,
        duration: float | None = None,
        overrides: Overrides = (),
        threads: int | None = None,
        gui: bool = False,
        profile: bool = False,
        trust: bool = False,
        limits: Limits | None = None,
        live: int | None = None,
        realtime: bool = False,
    ) -> None:
        self.spec = spec if isinstance(spec, Spec) else load(Path(spec), overrides=overrides)
        self._engine_name, self._threads, self._gui = engine, threads, gui
        self._profile = profile
        self._live = None if live is None else LiveOptions(port=live, realtime=realtime)
        self._trust, self._limits = trust, limits
        self._duration = duration
        self._out = Path(out) if out is not None else None
        self._loop = self._start(seed)

    def _start(self, seed: int | None) -> ClosedLoop:
        sandbox = Sandbox(trusted=self._trust, limits=self._limits)
        if self.spec.model.nrp_core is not None:
            return self._start_nrpcore(seed, sandbox)  # type: ignore[return-value]
        plan = compile_spec(self.spec, seed=seed, duration_s=self._duration, sandbox=sandbox)
        name = f"{Path(plan.origin.entry).stem or 'run'}.mcap"
        out = self._out or Path(tempfile.mkdtemp(prefix="bibikit-")) / name
        loop = ClosedLoop(plan, out=out, engine=self._engine_name, threads=self._threads,
                          gui=self._gui, profile=self._profile, sandbox=sandbox,
                          live=self._live)
        if self._live is not None and self._live.port == 0:  # a new seed keeps the port too
            self._live = replace(self._live, port=loop.recorder.live.port)
        return loop

    def _start_nrpcore(self, seed: int | None, sandbox: Sandbox) -> Any:
        """An NRP-core experiment: its engines in the FTI loop (docs/nrp_core.md)."""
        from bibikit.runtime.compile_nrpcore import compile_nrpcore
        from bibikit.runtime.nrpcore_run import NrpCoreRun

        plan = compile_nrpcore(self.spec, seed=seed, duration_s=self._duration)
        name = f"{Path(plan.origin.entry).stem or 'run'}.mcap"
        out = self._out or Path(tempfile.mkdtemp(prefix="bibikit-")) / name
        return NrpCoreRun(plan, out=out, engine=self._engine_name, threads=self._threads,
                          gui=self._gui, sandbox=sandbox)

    @property
    def loop(self) -> ClosedLoop:
        """The running closed loop (engine, world, transfer functions, recorder)."""
        return self._loop

    @property
    def time_s(self) -> float:
        """Simulated time (s)."""
        return self._loop.now_ns / NS_PER_S

    @property
    def live_url(self) -> str | None:
        """Where Foxglove connects to watch the run (``ws://127.0.0.1:<port>``), or None."""
        live = self._loop.recorder.live
        return None if live is None else live.url

    @property
    def recording(self) -> Path:
        """The MCAP file being written."""
        return self._loop.recorder.path

    def step(self) -> Observation:
        """Advance one control period and return what it ended with."""
        loop = self._loop
        events = loop.step()
        return Observation(self.time_s, dict(loop.sensors), dict(loop.engine.spikes()),
                           tuple(events))

    def run(self, duration: float | None = None,
            progress: Callable[[ClosedLoop], Any] | None = None) -> RunSummary:
        """Run until ``duration`` simulated seconds since the start [the experiment's
        duration], then close the recording and return the summary.

        Args:
            duration: where to stop (s of simulated time, counted from 0).
            progress: called with the loop after every period (for progress displays).
        """
        return self._loop.run(None if duration is None else s_to_ns(duration), progress)

    def reset(self, seed: int | None = None) -> Observation:
        """Finish this run's recording and start a new run from t = 0; a given ``out`` is
        overwritten by the new run's recording. With the same seed (the default) the world
        and the engine are reset in place (:meth:`ClosedLoop.reset`); another seed draws
        another network, so the spec is compiled again for it (and an NRP-core experiment's
        engines are started anew)."""
        in_place = isinstance(self._loop, ClosedLoop)  # an NRP-core run starts anew
        if in_place and (seed is None or seed == self._loop.plan.seed):
            self._loop.reset()
        else:
            self.close()
            self._loop = self._start(seed)
        return Observation(0.0, dict(self._loop.sensors), {}, ())

    def close(self) -> str:
        """Finish the recording (status ``completed`` at the end of the duration, ``stopped``
        before it); returns its digest. Safe to call twice."""
        return self._loop.close_for(None)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 traceback: TracebackType | None) -> None:
        self._loop.close_for(error)
