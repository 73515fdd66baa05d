"""The frozen network plan that every brain engine builds from.

bibikit, not the engine, draws connectivity, initial weights and stochastic input from the
spec's seed (see ``bibikit.seeding``), so a plan fully defines one network: the numpy engine
and NEST receive the same explicit connections and the same spike trains.

Units are NEST's: ms, mV, pA, pF, nS, Hz. Times inside an engine are integer steps of the
plan's resolution.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class PopulationPlan:
    """A population of identical neurons.

    Args:
        name: unique population name.
        model: NEST model name (``iaf_psc_alpha``, ``iaf_psc_exp``, ``iaf_cond_alpha``,
            ``parrot_neuron``).
        size: number of neurons.
        params: NEST parameter names to values (NEST units); missing ones take NEST's defaults.
        v_init: initial membrane potential per neuron (mV), e.g. drawn by bibikit; overrides
            ``params["V_m"]`` (not for parrot_neuron).
    """

    name: str
    model: str
    size: int
    params: Mapping[str, float] = field(default_factory=dict)
    v_init: np.ndarray | None = None


@dataclass(frozen=True)
class ProjectionPlan:
    """Explicit synapses from one population to another, one array element per synapse.

    Args:
        name: unique projection name.
        source: presynaptic population name.
        target: postsynaptic population name.
        pre: presynaptic neuron indices (int64).
        post: postsynaptic neuron indices (int64), same length as ``pre``.
        weight: initial weights (pA for current-based, nS for conductance-based targets;
            negative = inhibitory).
        delay: delays (ms), each a positive multiple of the resolution.
        synapse: NEST synapse model (``static_synapse``, ``stdp_synapse``,
            ``stdp_dopamine_synapse``).
        synapse_params: the synapse model's parameters (NEST names and units).
        volume_transmitter: name of the volume transmitter feeding dopamine
            (``stdp_dopamine_synapse`` only).
        receptor_type: NEST receptor port on the target (0 default; parrot_neuron 1 = do
            not repeat).
    """

    name: str
    source: str
    target: str
    pre: np.ndarray
    post: np.ndarray
    weight: np.ndarray
    delay: np.ndarray
    synapse: str = "static_synapse"
    synapse_params: Mapping[str, float] = field(default_factory=dict)
    volume_transmitter: str | None = None
    receptor_type: int = 0


@dataclass(frozen=True)
class VolumeTransmitterPlan:
    """Collects the spikes of ``source`` (all its neurons) as the dopamine signal.

    Args:
        name: unique name, referenced by ``ProjectionPlan.volume_transmitter``.
        source: population whose spikes are the dopamine signal.
        delay: delay (ms) from a source spike to its arrival at the transmitter.
        deliver_interval: dopamine is handed to the synapses every ``deliver_interval``
            min-delay intervals (NEST's ``deliver_interval``).
    """

    name: str
    source: str
    delay: float = 1.0
    deliver_interval: int = 1


@dataclass(frozen=True)
class SpikeInputPlan:
    """Spike trains supplied every period by bibikit (Poisson draws, fixed trains).

    Channel ``c`` of the input is one spike train; it reaches neuron ``post[k]`` of ``target``
    for every ``k`` with ``channel[k] == c``, with ``weight[k]`` and ``delay[k]`` (ms).
    """

    name: str
    target: str
    n_channels: int
    channel: np.ndarray
    post: np.ndarray
    weight: np.ndarray
    delay: np.ndarray
    receptor_type: int = 0


@dataclass(frozen=True)
class CurrentInputPlan:
    """A step current (pA) into each of the neurons ``post`` of ``target``, set every period.

    As in NEST (one ``dc_generator`` per neuron, connected with ``delay`` ms), an amplitude set
    at time t acts on the membrane from t + delay + one resolution step on.
    """

    name: str
    target: str
    post: np.ndarray
    delay: float = 1.0


@dataclass(frozen=True)
class NetworkPlan:
    """Everything an engine needs to build one network."""

    resolution_ms: float = 0.1
    populations: tuple[PopulationPlan, ...] = ()
    projections: tuple[ProjectionPlan, ...] = ()
    volume_transmitters: tuple[VolumeTransmitterPlan, ...] = ()
    spike_inputs: tuple[SpikeInputPlan, ...] = ()
    current_inputs: tuple[CurrentInputPlan, ...] = ()
