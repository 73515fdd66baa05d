"""The interface between the closed loop and a brain simulator.

The runtime only ever talks to an :class:`Engine`: build from a :class:`NetworkPlan`, set the
inputs for the next period, advance, read what happened. Engines register by name in
``bibikit.brain.ENGINES``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from bibikit.brain.plan import NetworkPlan


@dataclass(frozen=True)
class SpikeBatch:
    """Spikes of one population during one advance, ordered by step then neuron index.

    Args:
        neuron: neuron indices within the population (int64).
        step: spike times as integer steps of the resolution since t = 0 (int64); a spike
            at step ``k`` happened at ``k * resolution`` ms, as NEST reports it.
    """

    neuron: np.ndarray
    step: np.ndarray


class Engine(ABC):
    """A running network. Not thread-safe; one engine per experiment."""

    name: ClassVar[str]

    def __init__(self, plan: NetworkPlan, *, threads: int = 1) -> None:
        self.plan = plan

    @property
    @abstractmethod
    def step(self) -> int:
        """Steps of the resolution simulated so far."""

    @abstractmethod
    def set_spike_trains(self, name: str, trains: Sequence[np.ndarray]) -> None:
        """Spike trains of input ``name`` for the next advance.

        One int64 array of absolute step times per channel, sorted, each time ``k`` in
        ``(step, step + steps of the next advance]``: like NEST's spike_generator, a spike at
        ``k * resolution`` ms is emitted at that time (the end of step ``k``) and reaches its
        targets ``delay`` ms later. Repeated times are spikes of multiplicity > 1."""

    @abstractmethod
    def set_currents(self, name: str, amplitudes: np.ndarray) -> None:
        """Currents (pA) of current input ``name``, one per target neuron, from now on."""

    @abstractmethod
    def advance(self, steps: int) -> None:
        """Simulate ``steps`` steps of the resolution.

        ``steps`` must be a multiple of the network's smallest delay in steps
        (:attr:`min_delay_steps`): spikes are exchanged at those boundaries, as in NEST."""

    @property
    @abstractmethod
    def min_delay_steps(self) -> int:
        """The communication interval: the smallest delay of the network, in steps."""

    @abstractmethod
    def spikes(self) -> Mapping[str, SpikeBatch]:
        """The spikes of every population during the last advance."""

    @abstractmethod
    def voltages(self, population: str) -> np.ndarray:
        """Membrane potentials V_m (mV) of a population now."""

    @abstractmethod
    def weights(self, projection: str) -> np.ndarray:
        """Current weights of a projection, in the order of its plan."""

    @abstractmethod
    def set_weights(self, projection: str, weights: np.ndarray) -> None:
        """Replace the weights of a projection (e.g. load trained weights)."""

    @abstractmethod
    def settings(self) -> dict[str, Any]:
        """What the manifest records about this engine (version, threads, resolution, ...)."""

    def close(self) -> None:  # noqa: B027  (optional hook: most engines hold nothing)
        """Release the simulator. Safe to call twice."""
