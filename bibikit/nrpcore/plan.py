"""The frozen plan of an NRP-core experiment: engines, functions, timing, what to record.

The runtime compiles a spec's ``nrp_core`` part into a :class:`NrpCorePlan` (times in integer
ns, every file's checked bytes, the worlds already planned), and the run builds its engines
and functions from it; nothing is read from disk after that.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from bibikit.record.manifest import SpecOrigin


@dataclass(frozen=True)
class Script:
    """Python code of the spec: the file it came from and its text."""

    filename: str
    code: str


@dataclass(frozen=True)
class EnginePlan:
    """One engine of the config.

    Args:
        name: the engine's name.
        kind: its EngineType (``python_grpc`` already read as ``python_json``).
        timestep_ns: EngineTimestep (ns).
        config: the engine's config as NRP-core's keys spell it, defaults filled in (an
            engine script's ``self._config``).
        script: the engine's Python (PythonFileName or NestInitFileName).
        world: the pybullet world it runs (py_sim, Gazebo): a ``bibikit.world.plan.WorldPlan``.
        gazebo: a Gazebo engine's datapacks (``bibikit.nrpcore.gazebo_world.GazeboMap``).
        where: where the spec defines it (``file:line:col``).
    """

    name: str
    kind: str
    timestep_ns: int
    config: Mapping[str, Any] = field(default_factory=dict)
    script: Script | None = None
    world: Any = None
    gazebo: Any = None
    where: str = ""


@dataclass(frozen=True)
class FunctionPlan:
    """A file of datapack processing functions (or the status function's)."""

    name: str
    script: Script
    active: bool = True
    where: str = ""


@dataclass(frozen=True)
class RecordingChoice:
    """What to record besides spikes, the robot and the events.

    Args:
        level: ``full``, ``summary`` or ``events``.
        datapacks: (engine, name) of the datapacks to record, or None for all.
        images_every: every how many frames of each camera to record (0: none).
    """

    level: str = "full"
    datapacks: tuple[tuple[str, str], ...] | None = None
    images_every: int = 10

    def records(self, engine: str, name: str) -> bool:
        """Whether the datapack ``name`` of ``engine`` is recorded."""
        if self.level == "events":
            return False
        return self.datapacks is None or (engine, name) in self.datapacks


@dataclass(frozen=True)
class NrpCorePlan:
    """An NRP-core experiment, ready to run."""

    name: str
    seed: int
    duration_ns: int | None
    engines: tuple[EnginePlan, ...]
    functions: tuple[FunctionPlan, ...] = ()
    status_function: FunctionPlan | None = None
    recording: RecordingChoice = field(default_factory=RecordingChoice)
    origin: SpecOrigin = field(default_factory=SpecOrigin)
