"""What a run gives back: the summary of a finished run and the observation of one period.

Both are frozen values, so a notebook can keep them around and compare them; the summary's
:meth:`RunSummary.to_dict` is ``bibikit run --json`` (the run-summary contract).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from bibikit.brain.engine import SpikeBatch


@dataclass(frozen=True)
class RunSummary:
    """How a run ended.

    Args:
        digest: the recording's digest (``sha256:…``), a function of the recorded content.
        recording: the MCAP file written.
        seed: the experiment seed used.
        engine: the brain engine (``numpy`` or ``nest``).
        status: ``completed``, ``stopped`` (closed early), ``failed`` or ``interrupted``.
        sim_time_s: simulated seconds.
        wall_s: wall-clock seconds the run took (never part of the recording).
        events: counts of the experiment's events by kind (``fall``, ``reset``, ...).
        profile: where the wall time went, by stage (``bibikit run --profile``; see
            :meth:`bibikit.profiling.StageTimer.breakdown`), or None when not profiled.
    """

    digest: str
    recording: str
    seed: int
    engine: str
    status: str
    sim_time_s: float
    wall_s: float
    events: Mapping[str, int] = field(default_factory=dict)
    profile: Mapping[str, Any] | None = None

    @property
    def rtf(self) -> float | None:
        """The real-time factor: simulated seconds per wall-clock second."""
        return self.sim_time_s / self.wall_s if self.wall_s > 0 else None

    def to_dict(self) -> dict[str, Any]:
        """The JSON object ``bibikit run --json`` prints."""
        return {
            "digest": self.digest,
            "recording": self.recording,
            "seed": self.seed,
            "engine": self.engine,
            "status": self.status,
            "sim_time_s": self.sim_time_s,
            "wall_s": self.wall_s,
            "rtf": self.rtf,
            "events": dict(self.events),
            **({"profile": dict(self.profile)} if self.profile is not None else {}),
        }


@dataclass(frozen=True)
class Observation:
    """The state of the experiment at the end of one control period.

    Args:
        time_s: simulated time at the end of the period (s).
        sensors: the robot's latest sensor messages, by topic.
        spikes: the spikes of every population during the period.
        events: (kind, data) of the experiment events of the period, in order.
    """

    time_s: float
    sensors: Mapping[str, Any]
    spikes: Mapping[str, SpikeBatch]
    events: tuple[tuple[str, Mapping[str, Any]], ...] = ()
