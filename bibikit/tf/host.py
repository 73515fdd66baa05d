"""TFHost: the transfer functions of one experiment, between the world and the brain.

The runtime drives it every control period (NRP's CLE order, NOTES.md §4.1):
``publish_sensors`` → ``before_advance(t)`` (Robot2Neuron TFs run, sources hand the engine
their input for [t, t + period)) → the runtime advances brain and world → ``after_advance(t)``
(sinks read the brain, Neuron2Robot TFs and monitors run) → ``commands()``.
Within a phase, declarative TFs run first, then Python TFs by descending priority (ties in
load order). Robot2Neuron TFs therefore see the sensors of the end of the previous period and
what they set acts during this one: the NRP's one-period latency.
"""

from __future__ import annotations

import dataclasses
import hashlib
import re
import textwrap
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any

from bibikit.brain.plan import NetworkPlan
from bibikit.errors import UserError
from bibikit.seeding import check_seed
from bibikit.simtime import ms_to_ns, steps_per
from bibikit.tf import adapters
from bibikit.tf.api import ClientLogger, NrpApi
from bibikit.tf.declarative import (
    DopamineRule,
    GaussianEncoder,
    Signal,
    TwistDecoder,
    check_signal_refs,
)
from bibikit.tf.device_base import DeviceContext, PlanAdditions
from bibikit.tf.errors import TransferFunctionError, failing_line
from bibikit.tf.function import (
    NEURON_MONITOR,
    NEURON_TO_ROBOT,
    ROBOT_TO_NEURON,
    MappingSpec,
    TransferFunction,
)
from bibikit.tf.monitor import monitor_payload
from bibikit.tf.namespace import build_globals, tf_name_of
from bibikit.tf.selection import BrainPath, DeviceGroupSpec
from bibikit.tf.sinks import SINK_TYPES, Sink
from bibikit.tf.sources import SOURCE_TYPES, Source
from bibikit.tf.topics import Topic, TopicBus

def _def_line(lines: Sequence[str], first: int, name: str) -> int:
    """The line of ``def name`` at or after ``first`` (a decorated function's code starts at
    its first decorator)."""
    pattern = re.compile(rf"^\s*(async\s+)?def\s+{re.escape(name)}\b")
    for number in range(first, len(lines) + 1):
        if pattern.match(lines[number - 1]):
            return number
    return first


@contextmanager
def _located(where: str) -> Iterator[None]:
    """Prefix a UserError raised inside with the spec location ``where`` (if any)."""
    try:
        yield
    except UserError as error:
        if not where:
            raise
        raise UserError(f"{where}: {error.message}", hint=error.hint) from None


MODES = ("SynchronousNestSimulation", "SynchronousDirectNestSimulation")
DECLARATIVE_KINDS = ("signal", "gaussian_encoder", "dopamine_rule", "twist_decoder")


class TFHost:
    """All transfer functions of one experiment.

    Args:
        seed: the experiment seed; TF streams are ``tf.<name>``, device input streams
            ``brain.input.<device>``.
        period_ns: control period (ns).
        resolution_ms: the brain's time step (ms); the period must be a multiple of it.
        populations: population name → size, as declared.
        views: BIBI selector name → (population, indices).
        mode: NRP simulation mode: ``SynchronousNestSimulation`` (PyNN units nA, µS in TFs)
            or ``SynchronousDirectNestSimulation`` (NEST units pA, nS).
    """

    def __init__(
        self, seed: int, period_ns: int, resolution_ms: float, populations: Mapping[str, int],
        views: Mapping[str, tuple[str, Sequence[int]]], mode: str = MODES[0],
    ) -> None:
        if mode not in MODES:
            raise UserError(f"simulation mode '{mode}' is not supported by bibikit",
                            hint=f"use one of: {', '.join(MODES)}")
        self.seed = check_seed(seed)
        self.period_ns = int(period_ns)
        self.resolution_ms = float(resolution_ms)
        try:
            self.steps = steps_per(self.period_ns, ms_to_ns(self.resolution_ms))
        except ValueError as error:
            raise UserError(f"control period: {error}",
                            hint="the period must be a multiple of the brain resolution"
                            ) from None
        self.populations = dict(populations)
        self.views = {name: (pop, tuple(int(i) for i in idx)) for name, (pop, idx) in
                      views.items()}
        self.mode = mode
        self.bus = TopicBus()
        self.nrp = NrpApi()
        self._events: list[tuple[str, dict[str, Any]]] = []
        self._logger = ClientLogger(self._events)
        self.tfs: list[TransferFunction] = []
        self._sources: list[tuple[str, str]] = []
        self._global_data: dict[str, Any] = {}
        self._resettable: list[Any] = []
        self._subscribers: list[adapters.RobotSubscriber] = []
        self._csv: list[adapters.CSVRecorder] = []
        self._device_sources: list[Source] = []
        self._device_sinks: list[Sink] = []
        self._monitors: dict[int, Sink] = {}
        self._monitor_records: list[tuple[str, dict[str, Any]]] = []
        self._signals: list[Signal] = []
        self._drivers: list[GaussianEncoder | DopamineRule] = []
        self._decoders: list[TwistDecoder] = []
        self._signal_values: dict[str, float] = {}
        self._where: dict[str, str] = {}
        self._extended = False
        self.engine: Any = None

    # ------------------------------------------------------------------ loading
    def load_python(
        self, code: str, filename: str, *, active: bool = True, priority: int = 0,
        on_error: str = "stop", line_offset: int = 0,
    ) -> list[str]:
        """Execute an NRP TF file and register the TFs it defines; returns their names.

        Args:
            code: the Python source.
            filename: where it came from (shown in errors, recorded in the manifest).
            active: run it (inactive TFs' sources output 0).
            priority: higher runs first within its phase.
            on_error: ``stop`` (raise TransferFunctionError) or ``disable`` (NRP "flawed":
                the TF stops running, the run goes on, an event is recorded).
            line_offset: lines before the code in ``filename`` (inline BIBI code), so
                errors point at the right line.
        """
        if self._extended:
            raise RuntimeError("load transfer functions before extend_plan()")
        if on_error not in ("stop", "disable"):
            raise UserError(f"{filename}: on_error must be 'stop' or 'disable', not '{on_error}'")
        source = "\n" * line_offset + textwrap.dedent(code)
        try:
            compiled = compile(source, filename, "exec")
        except SyntaxError as error:
            raise TransferFunctionError(
                f"{filename}:{error.lineno}: syntax error in transfer function: {error.msg}",
                filename=filename, line=error.lineno or 0) from None
        name = tf_name_of(code, filename)
        namespace = build_globals(self.nrp, self.seed, name, filename, self._logger)
        first = len(self.nrp.defined)
        try:
            exec(compiled, namespace)  # noqa: S102 (running the user's TF file is the point)
        except TransferFunctionError:
            raise
        except Exception as error:  # noqa: BLE001 (any error in the user's file is reported)
            line = failing_line(error, filename, 0)
            raise TransferFunctionError(
                f"{filename}:{line}: loading the transfer function failed: "
                f"{type(error).__name__}: {error}", filename=filename, line=line) from None
        defined = self.nrp.defined[first:]
        if not defined:
            raise TransferFunctionError(
                f"{filename}: defines no transfer function", filename=filename,
                hint="decorate a function with @nrp.Robot2Neuron() or @nrp.Neuron2Robot(...)")
        known = {tf.name for tf in self.tfs}
        lines = source.splitlines()
        for tf in defined:
            tf.line = _def_line(lines, tf.line, tf.name)
            tf.check_parameters()
            if tf.name in known:
                raise TransferFunctionError(
                    f"transfer function '{tf.name}' ({tf.where()}) is defined twice",
                    tf_name=tf.name, filename=tf.filename, line=tf.line)
            known.add(tf.name)
            tf.active, tf.priority, tf.on_error = bool(active), int(priority), on_error
            self._make_adapters(tf)
            self.tfs.append(tf)
        self._sources.append((filename, hashlib.sha256(code.encode("utf-8")).hexdigest()))
        return [tf.name for tf in defined]

    def _make_adapters(self, tf: TransferFunction) -> None:
        for key, spec in tf.mappings.items():
            adapter: Any = None
            if spec.kind == "subscriber":
                adapter = adapters.RobotSubscriber(
                    self.bus, spec.args[0], spec.kwargs.get("initial_value"))
                self._subscribers.append(adapter)
            elif spec.kind == "publisher":
                adapter = adapters.RobotPublisher(self.bus, spec.args[0])
            elif spec.kind == "variable":
                options = spec.kwargs
                if options["scope"] == adapters.GLOBAL:
                    store, slot = self._global_data, options["global_key"] or key
                else:
                    store, slot = {}, key
                adapter = adapters.Variable(store, slot, options["initial_value"])
            elif spec.kind == "csv":
                adapter = adapters.CSVRecorder(spec.args[0], spec.args[1], **spec.kwargs)
                self._csv.append(adapter)
            if adapter is not None:
                tf.adapters[key] = adapter
                self._resettable.append(adapter)

    def add_declarative(self, kind: str, config: Mapping[str, Any], *, where: str = "") -> None:
        """Add a declarative TF: ``signal``, ``gaussian_encoder``, ``dopamine_rule`` or
        ``twist_decoder`` (fields as in the spec; see docs/transfer_functions.md).

        Args:
            kind: which one.
            config: its fields (the spec model's ``model_dump(mode="json")``).
            where: where the spec defines it (``file:line:col``), prefixed to its errors.
        """
        if self._extended:
            raise RuntimeError("add transfer functions before extend_plan()")
        with _located(where):
            self._add_declarative(kind, config)
            self._where[str(config.get("name", ""))] = where

    def _add_declarative(self, kind: str, config: Mapping[str, Any]) -> None:
        try:
            if kind == "signal":
                self._signals.append(Signal(config))
            elif kind == "gaussian_encoder":
                self._drivers.append(GaussianEncoder(config))
            elif kind == "dopamine_rule":
                self._drivers.append(DopamineRule(config))
            elif kind == "twist_decoder":
                self._decoders.append(TwistDecoder(config))
            else:
                raise UserError(f"unknown declarative transfer function kind '{kind}'",
                                hint=f"use one of: {', '.join(DECLARATIVE_KINDS)}")
        except KeyError as missing:
            raise UserError(f"{kind} transfer function '{config.get('name', '?')}' needs "
                            f"the field {missing}") from None

    # ------------------------------------------------------------------ building
    def extend_plan(self, base_plan: NetworkPlan) -> NetworkPlan:
        """The base network plus every device's populations, projections and inputs."""
        if self._extended:
            raise RuntimeError("extend_plan() was already called")
        if abs(base_plan.resolution_ms - self.resolution_ms) > 1e-12:
            raise ValueError(f"plan resolution {base_plan.resolution_ms} ms != host "
                             f"{self.resolution_ms} ms")
        context = DeviceContext(self.seed, self.resolution_ms, self.mode,
                                {p.name: p for p in base_plan.populations})
        additions = PlanAdditions()
        for tf in self.tfs:
            for key, spec in tf.mappings.items():
                if spec.kind in ("source", "sink"):
                    tf.adapters[key] = self._make_device(tf, key, spec, context, additions)
            if tf.kind == NEURON_MONITOR:
                self._monitors[id(tf)] = self._make_device(
                    tf, "monitor", tf.monitor, context, additions)
        names = [s.name for s in self._signals]
        for driver in self._drivers:
            with _located(self._where.get(driver.name, "")):
                check_signal_refs(names, [(driver.name, driver.signal)])
                driver.create(context, self.populations, self.views, additions)
            self._device_sources.append(driver.source)
        for decoder in self._decoders:
            with _located(self._where.get(decoder.name, "")):
                if decoder.sign_signal is not None:
                    check_signal_refs(names, [(decoder.name, str(decoder.sign_signal))])
                decoder.create(context, self.populations, self.views)
        self._extended = True
        taken = {p.name for p in base_plan.populations}
        for population in additions.populations:
            if population.name in taken:
                raise UserError(f"device population '{population.name}' clashes with a "
                                "population of the brain")
        return dataclasses.replace(
            base_plan,
            populations=(*base_plan.populations, *additions.populations),
            projections=(*base_plan.projections, *additions.projections),
            spike_inputs=(*base_plan.spike_inputs, *additions.spike_inputs),
            current_inputs=(*base_plan.current_inputs, *additions.current_inputs),
        )

    def _make_device(self, tf: TransferFunction, key: str, spec: MappingSpec,
                     context: DeviceContext, additions: PlanAdditions) -> Source | Sink:
        neurons, device_type = spec.args
        table = SOURCE_TYPES if spec.kind == "source" else SINK_TYPES
        where = f"transfer function '{tf.name}' ({tf.where()}), parameter '{key}'"
        try:
            cls = table.get(device_type)
            if cls is None:
                raise UserError(f"'{device_type}' is not a {spec.kind} device type",
                                hint=f"use one of: {', '.join(table)}")
            if isinstance(neurons, DeviceGroupSpec):
                elements, group = neurons.resolve(self.populations, self.views), True
            elif isinstance(neurons, BrainPath):
                elements, group = [neurons.resolve(self.populations, self.views)], False
            else:
                raise UserError(f"{neurons!r} is not a neuron selection",
                                hint="write nrp.brain.<population>[...] or nrp.map_neurons(...)")
            device = cls(f"tf.{tf.name}.{key}", elements, group, spec.kwargs, context)
            device.add_to_plan(additions)
        except UserError as error:
            raise TransferFunctionError(f"{where}: {error.message}", tf_name=tf.name,
                                        filename=tf.filename, line=tf.line,
                                        hint=error.hint) from None
        device.active = tf.active
        if isinstance(device, Source):
            self._device_sources.append(device)
        else:
            self._device_sinks.append(device)
        return device

    def bind(self, engine: Any) -> None:
        """Attach the engine built from :meth:`extend_plan`'s plan."""
        if not self._extended:
            raise RuntimeError("call extend_plan() before bind()")
        self.engine = engine

    # ------------------------------------------------------------------ every period
    def publish_sensors(self, messages: Mapping[str, Any]) -> None:
        """The world's sensor messages of this period, by topic."""
        for topic, message in messages.items():
            self.bus.put(topic, message)

    def before_advance(self, t_s: float) -> None:
        """Run Robot2Neuron TFs and hand the sources' input for [t, t + period) to the
        engine. ``t_s``: start of the period (s)."""
        engine = self._engine()
        for subscriber in self._subscribers:
            subscriber.refresh()
        values = {}
        for signal in self._signals:
            with _located(self._where.get(signal.name, "")):
                values[signal.name] = signal.evaluate(self.bus)
        self._signal_values = values
        for driver in self._drivers:
            driver.set_rates(self._signal_values)
        self._run_phase((ROBOT_TO_NEURON,), t_s)
        start = engine.step
        for source in self._device_sources:
            source.push(engine, start, self.steps, t_s)

    def after_advance(self, t_s: float) -> None:
        """Refresh sinks from the engine, then run decoders, Neuron2Robot TFs and monitors.
        ``t_s``: start of the period just simulated (s)."""
        engine = self._engine()
        spikes = engine.spikes()
        for sink in self._device_sinks:
            sink.refresh(engine, spikes)
        period_s = self.period_ns / 1e9
        for decoder in self._decoders:
            self.bus.publish(decoder.topic, decoder.command(engine, spikes,
                                                            self._signal_values, period_s))
        self._run_phase((NEURON_TO_ROBOT, NEURON_MONITOR), t_s)

    def _engine(self) -> Any:
        if self.engine is None:
            raise RuntimeError("call bind(engine) first")
        return self.engine

    def _run_phase(self, kinds: tuple[str, ...], t_s: float) -> None:
        ordered = sorted((tf for tf in self.tfs if tf.kind in kinds), key=lambda tf: -tf.priority)
        for tf in ordered:
            if not tf.should_run(t_s) or not self._triggered(tf):
                continue
            tf.last_t = t_s
            self._run(tf, t_s)

    @staticmethod
    def _triggered(tf: TransferFunction) -> bool:
        if "t" in tf.triggers:
            return True
        return any(getattr(tf.adapters.get(k), "changed", False) for k in tf.triggers)

    def _run(self, tf: TransferFunction, t_s: float) -> None:
        try:
            result = tf.func(t_s, **{key: tf.adapters[key] for key in tf.mappings})
            if tf.kind == NEURON_TO_ROBOT and result is not None and tf.topic is not None:
                topic = tf.topic
                if isinstance(topic, Topic) and topic.type is not None and not isinstance(
                        result, topic.type):
                    raise TypeError(f"returned {type(result).__name__}, but {topic.name} "
                                    f"carries {topic.type.__name__}")
                self.bus.publish(adapters.topic_name(topic), result)
            elif tf.kind == NEURON_MONITOR and result:
                device = self._monitors[id(tf)]
                self._monitor_records.append(monitor_payload(tf.name, device))
        except Exception as error:
            line = failing_line(error, tf.filename, tf.line)
            message = (f"transfer function '{tf.name}' ({tf.filename}:{line}) raised "
                       f"{type(error).__name__}: {error} at t = {t_s:.3f} s")
            if tf.on_error != "disable":
                raise TransferFunctionError(message, tf_name=tf.name, filename=tf.filename,
                                            line=line, time_s=t_s) from error
            tf.flawed = True
            self._events.append(("tf_disabled", {
                "tf": tf.name, "file": tf.filename, "line": line, "t_s": t_s,
                "error": f"{type(error).__name__}: {error}"}))

    # ------------------------------------------------------------------ outputs
    def commands(self) -> dict[str, Any]:
        """The latest message of every topic TFs published on (actuator commands)."""
        return self.bus.published()

    def signals(self) -> dict[str, float]:
        """The declarative signals' values of the current period."""
        return dict(self._signal_values)

    def reset_requested(self) -> bool:
        """Whether ``nrp.TF_API.reset_robot()`` was called since the last call."""
        requested = self.nrp.TF_API.reset_requested
        self.nrp.TF_API.reset_requested = False
        return requested

    def reset(self) -> None:
        """The NRP's TF reset after RESET_ROBOT_POSE: subscribers, variables and CSV
        recorders reset, declarative state cleared; the brain and its devices untouched."""
        for adapter in self._resettable:
            adapter.reset()
        for item in (*self._drivers, *self._decoders):
            item.reset()

    def set_active(self, name: str, active: bool) -> None:
        """Activate or deactivate a Python TF (an inactive TF's sources output 0)."""
        for tf in self.tfs:
            if tf.name == name:
                tf.active = bool(active)
                for key in tf.mappings:
                    device = tf.adapters.get(key)
                    if isinstance(device, Source):
                        device.active = tf.active
                return
        raise UserError(f"no transfer function '{name}'")

    def events(self) -> list[tuple[str, dict[str, Any]]]:
        """Events since the last call: ``tf_disabled``, ``client_log``."""
        events, self._events[:] = list(self._events), []
        return events

    def monitor_messages(self) -> list[tuple[str, dict[str, Any]]]:
        """NeuronMonitor readings since the last call: (``/monitor/<type>``, payload)."""
        records, self._monitor_records = self._monitor_records, []
        return records

    def csv_files(self) -> dict[str, str]:
        """CSV recorder file name → content so far."""
        return {recorder.filename: recorder.text() for recorder in self._csv}

    @property
    def sources(self) -> list[tuple[str, str]]:
        """(filename, sha256 hex) of every TF file loaded, in load order."""
        return list(self._sources)
