"""cle_ros_msgs/msg: the NRP's monitor messages (spike events and rates)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass
class SpikeData:
    """One spike: neuron id and time (s)."""

    neuron: int = 0
    time: float = 0.0


@dataclass
class SpikeEvent:
    """Spikes of a monitored selection during one period."""

    simulationTime: float = 0.0
    neuronCount: int = 0
    monitorName: str = ""
    spikes: list[SpikeData] = field(default_factory=list)


@dataclass
class SpikeRate:
    """Rate (Hz) of a monitored selection."""

    simulationTime: float = 0.0
    rate: float = 0.0
    monitorName: str = ""
