"""A recording opened for analysis: its manifest, its topics as pandas tables, and its spikes
and voltages as a Neo block, which Elephant's analyses take as they are.

    rec = bibikit.open_recording("run.mcap")
    rec.series("/robot/imu")["pitch"].plot()
    block = rec.to_neo()

pandas and neo are imported when a table or a block is asked for (``pip install
'bibikit[analysis]'``). Times are simulated seconds (``time_s``) unless a column says ms.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from bibikit.errors import MissingDependency
from bibikit.record.reader import RecordingError, read_manifest, read_messages, read_schema_names
from bibikit.simtime import NS_PER_S
from bibikit.vocabulary import EVENTS_TOPIC, spikes_topic, voltage_topic, weights_topic


def open_recording(path: str | Path) -> Recording:
    """Open a finished recording (``RecordingError`` when it is missing or unfinished)."""
    return Recording(path)


def _import(module: str) -> Any:
    from importlib import import_module

    try:
        return import_module(module)
    except ImportError:
        raise MissingDependency(f"{module} is not installed",
                                hint="pip install 'bibikit[analysis]'") from None


def _flatten(value: Any, prefix: str, out: dict[str, Any]) -> None:
    """Nested dicts as dotted columns (``orientation.x``); lists stay one cell."""
    if isinstance(value, dict):
        for key, item in value.items():
            _flatten(item, f"{prefix}{key}.", out)
    else:
        out[prefix[:-1]] = value


class Recording:
    """One recording, read on demand (each call reads the file again: keep what you use).

    Args:
        path: a finished ``.mcap`` written by bibikit.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.manifest: dict[str, Any] = read_manifest(self.path)
        """The ``bibikit.manifest``: versions, seed, engine, spec digest, populations, ..."""
        self.topics: dict[str, str] = read_schema_names(self.path)
        """Topic → schema name of every channel with messages."""

    def __repr__(self) -> str:
        return f"Recording({str(self.path)!r})"

    def messages(self, topics: list[str] | None = None) -> Iterator[tuple[str, int, Any]]:
        """(topic, log time ns, decoded message) in recorded order (only ``topics`` if given)."""
        return read_messages(self.path, topics)

    def _check(self, topic: str) -> None:
        if topic not in self.topics:
            known = ", ".join(sorted(self.topics)) or "none"
            raise RecordingError(f"{self.path}: no messages on {topic}",
                                 hint=f"topics with messages: {known}")

    # -- tables ------------------------------------------------------------------------------
    def series(self, topic: str) -> Any:
        """A ``pandas.DataFrame`` of one topic: a row per message indexed by ``time_s``,
        a column per field (nested fields dotted: ``orientation.x``)."""
        pd = _import("pandas")
        self._check(topic)
        rows, times = [], []
        for _, log_time, message in self.messages([topic]):
            row: dict[str, Any] = {}
            _flatten(message, "", row)
            rows.append(row)
            times.append(log_time / NS_PER_S)
        return pd.DataFrame(rows, index=pd.Index(times, name="time_s"))

    def events(self) -> Any:
        """The experiment's events (falls, resets, pushes, the end): a ``pandas.DataFrame``
        with columns ``time_s``, ``kind`` and ``data`` (a dict)."""
        pd = _import("pandas")
        rows = [{"time_s": t / NS_PER_S, "kind": m["kind"], "data": m["data"]}
                for _, t, m in self.messages([EVENTS_TOPIC])]
        return pd.DataFrame(rows, columns=["time_s", "kind", "data"])

    def spikes(self, population: str) -> Any:
        """A population's spikes: a ``pandas.DataFrame`` with ``time_ms`` and ``neuron``
        (index within the population), in time order (empty if it never spiked)."""
        pd = _import("pandas")
        times, neurons = self._spike_arrays(population)
        order = np.argsort(times, kind="stable")
        return pd.DataFrame({"time_ms": times[order], "neuron": neurons[order]})

    def _spike_arrays(self, population: str) -> tuple[np.ndarray, np.ndarray]:
        self._known_population(population)
        times: list[float] = []
        neurons: list[int] = []
        for _, _, message in self.messages([spikes_topic(population)]):
            times.extend(message["times_ms"])
            neurons.extend(message["neurons"])
        return np.asarray(times, dtype=float), np.asarray(neurons, dtype=np.int64)

    def _known_population(self, population: str) -> None:
        sizes = self.populations
        if sizes and population not in sizes:
            raise RecordingError(f"{self.path}: no population '{population}'",
                                 hint=f"populations: {', '.join(sizes)}")

    def weights(self, projection: str) -> Any:
        """A projection's recorded weights: a ``pandas.DataFrame`` indexed by ``time_s``, a
        column per synapse in the projection's connection order."""
        return self._samples(weights_topic(projection), "weight", "synapse")

    def voltages(self, population: str) -> Any:
        """A population's recorded membrane potentials (mV): a ``pandas.DataFrame`` indexed
        by ``time_s``, a column per neuron."""
        return self._samples(voltage_topic(population), "V_m", "neuron")

    def _samples(self, topic: str, field: str, column: str) -> Any:
        pd = _import("pandas")
        self._check(topic)
        times, rows = self._sample_arrays(topic, field)
        frame = pd.DataFrame(rows, index=pd.Index(times, name="time_s"))
        frame.columns.name = column
        return frame

    def _sample_arrays(self, topic: str, field: str) -> tuple[np.ndarray, np.ndarray]:
        times, rows = [], []
        for _, log_time, message in self.messages([topic]):
            times.append(log_time / NS_PER_S)
            rows.append(message[field])
        return np.asarray(times), np.asarray(rows, dtype=float)

    # -- Neo ---------------------------------------------------------------------------------
    @property
    def populations(self) -> dict[str, int]:
        """Population → size in the spec's order, from the manifest (recordings made before
        bibikit 0.2 don't say: {})."""
        return {entry["name"]: int(entry["size"]) for entry in self.manifest.get("populations", ())}

    @property
    def duration_s(self) -> float:
        """The simulated time the run reached (the log time of its last message, s)."""
        last = 0
        for _, log_time, _ in self.messages([EVENTS_TOPIC]):
            last = max(last, log_time)
        return last / NS_PER_S

    def to_neo(self) -> Any:
        """A ``neo.Block`` with one segment: one ``SpikeTrain`` per neuron of every population
        (ms, from 0 to the end of the run, annotated with ``population`` and ``neuron``) and
        one ``AnalogSignal`` per recorded population voltage (mV, a channel per neuron)."""
        neo = _import("neo")
        pq = _import("quantities")
        t_stop = self.duration_s * 1000.0
        block = neo.Block(name=str(self.manifest.get("experiment", "")),
                          file_origin=str(self.path))
        block.annotate(seed=self.manifest.get("seed"), engine=self.manifest.get("engine"))
        segment = neo.Segment(name="run")
        block.segments.append(segment)
        sizes = self.populations or self._populations_seen()
        for population, size in sizes.items():
            times, neurons = self._spike_arrays(population)
            for neuron in range(size):
                train = np.sort(times[neurons == neuron])
                segment.spiketrains.append(neo.SpikeTrain(
                    train * pq.ms, t_start=0.0 * pq.ms, t_stop=max(t_stop, *train, 0.0) * pq.ms,
                    name=f"{population}[{neuron}]", population=population, neuron=neuron))
        for population in sizes:
            topic = voltage_topic(population)
            if topic not in self.topics:
                continue
            times, rows = self._sample_arrays(topic, "V_m")
            step = float(np.diff(times[:2])[0]) if len(times) > 1 else 0.0
            if step <= 0:
                continue
            segment.analogsignals.append(neo.AnalogSignal(
                rows * pq.mV, t_start=times[0] * pq.s, sampling_period=step * pq.s,
                name=f"{population} V_m", population=population))
        return block

    def _populations_seen(self) -> dict[str, int]:
        """Population → 1 + the largest neuron index spiking (for recordings whose manifest
        does not list the populations)."""
        sizes: dict[str, int] = {}
        for topic, _, message in self.messages([t for t in self.topics
                                                if t.endswith("/spikes")]):
            name = topic.split("/")[2]
            sizes[name] = max(sizes.get(name, 0), max(message["neurons"], default=-1) + 1)
        return sizes
