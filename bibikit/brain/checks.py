"""The checks every engine makes on a plan, in one place: names, models, indices, receptor
ports, delays on the resolution grid and the min delay.

:func:`check_plan` turns a :class:`NetworkPlan` into a :class:`CheckedPlan` (parameters resolved
against the catalogue, delays in integer steps) or raises a :class:`UserError` naming the object
and what would be valid. Engines build from the checked plan and look names up through it, so
both engines refuse the same plans with the same messages. Nothing here is engine-specific.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np

from bibikit import catalogue
from bibikit.brain.network_plan import (
    CurrentInputPlan,
    NetworkPlan,
    PoissonSourcePlan,
    PopulationPlan,
    ProjectionPlan,
    SpikeInputPlan,
    VolumeTransmitterPlan,
)
from bibikit.errors import UserError

TICS_PER_MS = 1000
"""NEST's default time grid: a resolution must be a whole number of microseconds."""



@dataclass(frozen=True)
class CheckedPopulation:
    """A population with its parameters resolved (NEST defaults filled in).

    Args:
        plan: the population as planned.
        parameter_sets: the distinct parameter sets of its neurons, each with every
            parameter of the model (NEST units).
        set_of: per neuron, the index of its parameter set.
        offset: index of its first neuron when all populations are numbered in plan order.
    """

    plan: PopulationPlan
    parameter_sets: tuple[Mapping[str, float], ...]
    set_of: np.ndarray
    offset: int
    info: catalogue.ModelInfo

    def per_neuron(self, name: str, missing: float = 0.0) -> np.ndarray:
        """Parameter ``name`` of each neuron (``missing`` where the model has none)."""
        values = [params.get(name, missing) for params in self.parameter_sets]
        return np.array(values, dtype=float)[self.set_of]

    @property
    def has_voltage(self) -> bool:
        """Whether the model has a membrane potential (parrots have none)."""
        return self.info.has_voltage


@dataclass(frozen=True)
class CheckedProjection:
    """A projection with its synapse model, its parameters resolved and delays in steps."""

    plan: ProjectionPlan
    params: Mapping[str, float]
    delay_steps: np.ndarray
    info: catalogue.ModelInfo


PlanT = TypeVar("PlanT")
StepsT = TypeVar("StepsT", int, np.ndarray)


@dataclass(frozen=True)
class Delayed(Generic[PlanT, StepsT]):
    """A spike input, current input or volume transmitter with its delay in steps: one per
    connection (an array) or one for all (an int)."""

    plan: PlanT
    delay_steps: StepsT


CheckedSpikeInput = Delayed[SpikeInputPlan, np.ndarray]
CheckedCurrentInput = Delayed[CurrentInputPlan, int]
CheckedVolumeTransmitter = Delayed[VolumeTransmitterPlan, int]


@dataclass(frozen=True)
class CheckedPlan:
    """A plan every engine can build; look-ups raise UserErrors listing the valid names.

    Args:
        plan: the plan as given.
        tics_per_step: the resolution in NEST tics (microseconds).
        min_delay_steps: the smallest delay of any connection (NEST's min_delay), 1 without any.
        max_delay_steps: the largest delay of any connection, 1 without any.
    """

    plan: NetworkPlan
    tics_per_step: int
    populations: Mapping[str, CheckedPopulation]
    projections: Mapping[str, CheckedProjection]
    spike_inputs: Mapping[str, CheckedSpikeInput]
    current_inputs: Mapping[str, CheckedCurrentInput]
    volume_transmitters: Mapping[str, CheckedVolumeTransmitter]
    min_delay_steps: int
    max_delay_steps: int
    poisson_sources: Mapping[str, PoissonSourcePlan]

    @property
    def resolution_ms(self) -> float:
        return float(self.plan.resolution_ms)

    @property
    def n_neurons(self) -> int:
        return sum(p.plan.size for p in self.populations.values())

    def population(self, name: str, *, voltage: bool = False) -> CheckedPopulation:
        """The population ``name``; with ``voltage``, one whose neurons have a V_m."""
        population = _find(self.populations, name, "population")
        if voltage and not population.has_voltage:
            raise UserError(
                f"population '{name}' ({population.plan.model}) has no membrane potential"
            )
        return population

    def projection(self, name: str) -> CheckedProjection:
        return _find(self.projections, name, "projection")

    def spike_input(self, name: str) -> CheckedSpikeInput:
        return _find(self.spike_inputs, name, "spike input")

    def current_input(self, name: str) -> CheckedCurrentInput:
        return _find(self.current_inputs, name, "current input")


def _find(table: Mapping[str, object], name: str, what: str):  # type: ignore[no-untyped-def]
    if name not in table:
        raise UserError(f"unknown {what} '{name}'", hint=f"{what}s: {', '.join(table) or 'none'}")
    return table[name]


def delay_steps(ms: np.ndarray | float, resolution: float, what: str) -> np.ndarray:
    """Delays (ms) as integer steps; UserError unless each is a positive multiple of the
    resolution (ms)."""
    value = np.asarray(ms, dtype=float)
    steps = np.rint(value / resolution).astype(np.int64)
    bad = (steps < 1) | (np.abs(steps * resolution - value) > 1e-9 * resolution)
    if np.any(bad):
        first = value.reshape(-1)[np.argmax(bad.reshape(-1))]
        raise UserError(
            f"{what}: delay {first} ms is not a positive multiple of the resolution "
            f"{resolution} ms"
        )
    return steps


def _indices(values: np.ndarray, size: int, what: str, role: str) -> np.ndarray:
    """``values`` as int64 indices into ``size`` elements; UserError when one is outside."""
    index = np.asarray(values, dtype=np.int64).reshape(-1)
    if index.size and (index.min() < 0 or index.max() >= size):
        bad = index[(index < 0) | (index >= size)][0]
        raise UserError(f"{what}: {role} index {bad} is outside [0, {size - 1}]")
    return index


def _same_length(what: str, **arrays: object) -> None:
    sizes = {name: int(np.size(array)) for name, array in arrays.items()}
    if len(set(sizes.values())) > 1:
        listing = ", ".join(f"{name} {size}" for name, size in sizes.items())
        raise UserError(f"{what}: {', '.join(sizes)} must have the same length ({listing})")


def _receptor(what: str, receptor: int, target: CheckedPopulation) -> None:
    if receptor not in target.info.receptors:
        raise UserError(
            f"{what}: receptor_type {receptor} is not available on {target.plan.model}",
            hint="0, or 1 on a parrot_neuron (received but not repeated)",
        )


def _unique(names: Sequence[str], what: str) -> None:
    seen: set[str] = set()
    for name in names:
        if name in seen:
            raise UserError(f"{what} '{name}' is defined twice")
        seen.add(name)


def check_plan(plan: NetworkPlan) -> CheckedPlan:
    """Check ``plan``; raise UserError for unknown models, names or parameters, indices out of
    range, unavailable receptor ports and delays off the resolution grid."""
    h = float(plan.resolution_ms)
    tics = round(h * TICS_PER_MS)
    if h <= 0 or abs(tics - h * TICS_PER_MS) > 1e-9:
        raise UserError(f"resolution {h} ms must be a positive multiple of 0.001 ms")
    for items, what in (
        (plan.populations, "population"),
        (plan.projections, "projection"),
        (plan.spike_inputs, "spike input"),
        (plan.current_inputs, "current input"),
        (plan.volume_transmitters, "volume transmitter"),
        (plan.poisson_sources, "Poisson source"),
    ):
        _unique([item.name for item in items], what)
    populations: dict[str, CheckedPopulation] = {}
    offset = 0
    for pop in plan.populations:
        info = catalogue.model(pop.model, "neuron")
        if pop.v_init is not None and (not info.has_voltage or np.size(pop.v_init) != pop.size):
            raise UserError(
                f"population '{pop.name}': v_init needs {pop.size} values and a neuron with a "
                "membrane potential"
            )
        try:
            sets, set_of = pop.parameter_sets()
        except ValueError as error:
            raise UserError(str(error)) from None
        resolved = tuple(info.resolve(given) for given in sets)
        populations[pop.name] = CheckedPopulation(pop, resolved, set_of, offset, info)
        offset += pop.size

    def population(name: str) -> CheckedPopulation:
        return _find(populations, name, "population")  # type: ignore[no-any-return]

    volume_transmitters = {}
    for vt in plan.volume_transmitters:
        what = f"volume transmitter '{vt.name}'"
        source = population(vt.source)
        if vt.source_indices is not None and (
            not vt.source_indices or min(vt.source_indices) < 0
            or max(vt.source_indices) >= source.plan.size
        ):
            raise UserError(f"{what}: source_indices must be neurons 0..{source.plan.size - 1} "
                            f"of '{vt.source}', got {list(vt.source_indices)}")
        if vt.deliver_interval < 1:
            raise UserError(f"{what}: deliver_interval must be >= 1, got {vt.deliver_interval}")
        steps = int(delay_steps(vt.delay, h, what).item())
        volume_transmitters[vt.name] = Delayed(vt, steps)
    projections = {}
    for proj in plan.projections:
        what = f"projection '{proj.name}'"
        source, target = population(proj.source), population(proj.target)
        synapse = catalogue.model(proj.synapse, "synapse")
        params = synapse.resolve(dict(proj.synapse_params))
        if synapse.needs_volume_transmitter and (
            proj.volume_transmitter not in volume_transmitters
        ):
            raise UserError(
                f"{what}: stdp_dopamine_synapse needs a volume_transmitter",
                hint=f"defined: {', '.join(volume_transmitters) or 'none'}",
            )
        _same_length(what, pre=proj.pre, post=proj.post, weight=proj.weight, delay=proj.delay)
        _indices(proj.pre, source.plan.size, what, "pre")
        _indices(proj.post, target.plan.size, what, "post")
        _receptor(what, proj.receptor_type, target)
        projections[proj.name] = CheckedProjection(proj, params, delay_steps(proj.delay, h, what),
                                                   synapse)
    spike_inputs = {}
    for inp in plan.spike_inputs:
        what = f"spike input '{inp.name}'"
        target = population(inp.target)
        _same_length(what, channel=inp.channel, post=inp.post, weight=inp.weight, delay=inp.delay)
        _indices(inp.channel, inp.n_channels, what, "channel")
        _indices(inp.post, target.plan.size, what, "post")
        _receptor(what, inp.receptor_type, target)
        spike_inputs[inp.name] = Delayed(inp, delay_steps(inp.delay, h, what))
    current_inputs = {}
    for cur in plan.current_inputs:
        what = f"current input '{cur.name}'"
        target = population(cur.target)
        if not target.has_voltage:
            raise UserError(f"{what}: a parrot_neuron takes no current")
        _indices(cur.post, target.plan.size, what, "post")
        current_inputs[cur.name] = Delayed(cur, int(delay_steps(cur.delay, h, what).item()))
    _check_poisson_sources(plan.poisson_sources, spike_inputs)
    delays = [p.delay_steps for p in projections.values()]
    delays += [s.delay_steps for s in spike_inputs.values()]
    delays += [np.array([c.delay_steps]) for c in current_inputs.values()]
    delays += [np.array([v.delay_steps]) for v in volume_transmitters.values()]
    every = np.concatenate(delays) if delays else np.zeros(0, np.int64)
    every = every if every.size else np.ones(1, np.int64)  # no connections: 1 step, as NEST
    return CheckedPlan(
        plan,
        tics,
        populations,
        projections,
        spike_inputs,
        current_inputs,
        volume_transmitters,
        int(every.min()),
        int(every.max()),
        {source.name: source for source in plan.poisson_sources},
    )


def _check_poisson_sources(sources: Sequence[PoissonSourcePlan],
                           inputs: Mapping[str, CheckedSpikeInput]) -> None:
    """Each source feeds existing spike inputs, every input at most one source, with one
    source channel per input channel; its rates and windows have one value per channel."""
    fed: dict[str, str] = {}
    for source in sources:
        what = f"Poisson source '{source.name}'"
        if not source.stream:
            raise UserError(f"{what}: it needs a seed stream name")
        for field in ("rate_hz", "after_step", "until_step"):
            values = getattr(source, field)
            if values is not None and np.size(values) != source.n_channels:
                raise UserError(f"{what}: {field} has {np.size(values)} values for "
                                f"{source.n_channels} channels")
        for name, channels in source.feeds:
            spike_input = _find(inputs, name, "spike input")
            if name in fed:
                raise UserError(f"{what}: spike input '{name}' is already fed by "
                                f"'{fed[name]}'")
            fed[name] = source.name
            _same_length(what, channels=channels,
                         input_channels=np.zeros(spike_input.plan.n_channels))
            _indices(channels, source.n_channels, what, "channel")


def check_size(what: str, expected: int, values: np.ndarray) -> np.ndarray:
    """``values`` as a flat float array; ValueError unless it has ``expected`` elements."""
    flat = np.asarray(values, dtype=float).reshape(-1)
    if flat.size != expected:
        raise ValueError(f"{what} has {expected} elements, got {flat.size}")
    return flat
