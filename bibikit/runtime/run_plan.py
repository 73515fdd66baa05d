"""The frozen run plan: a spec compiled into everything the loop needs, nothing left to draw.

Spec (pydantic, editable, with source locations) → RunPlan (frozen, resolved: integer-ns
periods, explicit connections, every device of the transfer functions in the network) → the
closed loop (live), which only runs it. Every node that can fail at run time keeps the place
it was defined (``where``), so errors point at the spec line. :func:`describe` says in text
what a plan will build (``bibikit validate --plan``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from bibikit.brain.network_plan import NetworkPlan
from bibikit.record.manifest import SpecOrigin
from bibikit.simtime import NS_PER_S
from bibikit.statemachine import MachineSource
from bibikit.tf import DeclarativeTFPlan, DevicePlan, PythonTFPlan
from bibikit.tf.data import DataFile
from bibikit.vocabulary import Mode


@dataclass(frozen=True)
class RecordingPlan:
    """How much to record (``vocabulary.RECORDING_LEVELS``), which voltages and weights,
    every N periods (at level ``full``), and every how many frames of each camera to record
    (0: none)."""

    voltages: tuple[str, ...] = ()
    weights: tuple[str, ...] = ()
    every: int = 1
    level: str = "full"
    images_every: int = 10


@dataclass(frozen=True)
class RunPlan:
    """One experiment, ready to run."""

    name: str
    seed: int
    period_ns: int
    duration_ns: int | None  # None: run as long as the caller says
    network: NetworkPlan
    """The whole network an engine builds: the brain and every device's populations,
    projections and inputs."""
    populations: Mapping[str, int]
    views: Mapping[str, tuple[str, tuple[int, ...]]]
    mode: Mode = Mode.PYNN_NEST
    world: Any = None  # bibikit.world.plan.WorldPlan; kept untyped so the plan imports no pybullet
    python_tfs: tuple[PythonTFPlan, ...] = ()
    data_files: tuple[DataFile, ...] = ()
    """The spec's data files, which transfer functions read with ``nrp.data(name)``."""
    declarative_tfs: tuple[DeclarativeTFPlan, ...] = ()
    devices: tuple[DevicePlan, ...] = ()
    """Every brain device of the transfer functions (already in ``network``)."""
    recording: RecordingPlan = field(default_factory=RecordingPlan)
    origin: SpecOrigin = field(default_factory=SpecOrigin)
    success: tuple[Mapping[str, Any], ...] = ()
    """The experiment's success conditions (recorded in the manifest, judged by reports)."""
    state_machines: tuple[MachineSource, ...] = ()
    """The ExD's state machines (control, then evaluation ones), stepped every period."""


def describe(plan: RunPlan) -> str:
    """What ``plan`` builds, in text: timing, the world, every population, projection, input
    and device of the network, the transfer functions and state machines."""
    network = plan.network
    period_ms = plan.period_ns / 1e6
    duration = "as long as asked" if plan.duration_ns is None else (
        f"{plan.duration_ns / NS_PER_S:g} s")
    lines = [f"{plan.name}: seed {plan.seed}, {duration} in {period_ms:g} ms periods, brain "
             f"at {network.resolution_ms:g} ms ({plan.mode})"]
    world = plan.world
    if world is not None:
        model = getattr(world.robot.model, "name", world.robot.model)
        lines.append(f"world: {model}, physics step {world.physics_step_ms:g} ms")
    device_of = {name: device.name for device in plan.devices for _, name in device.adds}

    def owner(name: str) -> str:
        return f"  [device {device_of[name]}]" if name in device_of else ""

    lines.append(f"populations ({len(network.populations)}):")
    lines += [f"  {p.name}: {p.size} x {p.model}{owner(p.name)}" for p in network.populations]
    lines.append(f"projections ({len(network.projections)}):")
    lines += [f"  {p.name}: {p.source} -> {p.target}, {len(p.pre)} x {p.synapse}"
              + (f" (dopamine from {p.volume_transmitter})" if p.volume_transmitter else "")
              + owner(p.name) for p in network.projections]
    for vt in network.volume_transmitters:
        lines.append(f"volume transmitter {vt.name}: spikes of {vt.source}")
    lines.append(f"inputs ({len(network.spike_inputs) + len(network.current_inputs)}):")
    lines += [f"  {i.name}: {i.n_channels} spike train(s) -> {i.target} ({len(i.post)} "
              f"synapses){owner(i.name)}" for i in network.spike_inputs]
    lines += [f"  {i.name}: currents -> {i.target} ({len(i.post)} neurons){owner(i.name)}"
              for i in network.current_inputs]
    lines += [f"  {t.input}: fixed trains of the brain script" for t in network.spike_trains]
    lines.append(f"Poisson sources, drawn by the engine ({len(network.poisson_sources)}):")
    lines += [f"  {s.name}: {s.n_channels} train(s) from stream {s.stream} -> "
              f"{', '.join(name for name, _ in s.feeds)}{owner(s.name)}"
              for s in network.poisson_sources]
    lines.append(f"devices ({len(plan.devices)}):")
    lines += [f"  {device.describe()}" for device in plan.devices]
    lines.append(f"transfer functions ({len(plan.python_tfs) + len(plan.declarative_tfs)}):")
    lines += [f"  {tf.filename}" + ("" if tf.active else " (inactive)") for tf in plan.python_tfs]
    lines += [f"  {tf.name}: {tf.kind}" for tf in plan.declarative_tfs]
    if plan.state_machines:
        lines.append("state machines: " + ", ".join(m.id for m in plan.state_machines))
    return "\n".join(lines)
