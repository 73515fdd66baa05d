"""Helpers for transfer-function tests: a small network on the real numpy engine, run in the
closed-loop order the runtime uses."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from bibikit.brain.numpy_engine import NumpyEngine
from bibikit.brain.plan import NetworkPlan, PopulationPlan, ProjectionPlan
from bibikit.tf import TFHost

PERIOD_NS = 20_000_000
RESOLUTION_MS = 0.1
STEPS = 200


def network(*populations: PopulationPlan, projections: Sequence[ProjectionPlan] = ()
            ) -> NetworkPlan:
    """A base plan at 0.1 ms."""
    return NetworkPlan(RESOLUTION_MS, populations=tuple(populations),
                       projections=tuple(projections))


def host_for(plan: NetworkPlan, views: Mapping[str, tuple[str, Sequence[int]]] | None = None,
             *, seed: int = 7, mode: str = "SynchronousNestSimulation") -> TFHost:
    """A host over the plan's populations (each also a view of itself)."""
    sizes = {p.name: p.size for p in plan.populations}
    all_views = {name: (name, range(size)) for name, size in sizes.items()}
    all_views.update(views or {})
    return TFHost(seed, PERIOD_NS, RESOLUTION_MS, sizes, all_views, mode=mode)


class Loop:
    """A bound host and a real engine, stepped through the host's own period
    (:meth:`TFHost.run_period`, what the runtime calls), without a world."""

    def __init__(self, host: TFHost, base: NetworkPlan) -> None:
        self.host = host
        self.plan = host.extend_plan(base)
        self.engine = NumpyEngine(self.plan)
        host.bind(self.engine)
        self.period = 0

    def run(self, periods: int, sensors: Callable[[int], Mapping[str, object]] | None = None,
            each: Callable[[int], None] | None = None) -> None:
        for _ in range(periods):
            t_s = self.period * PERIOD_NS / 1e9
            messages = sensors(self.period) if sensors is not None else {}
            self.host.run_period(t_s, messages, lambda: self.engine.advance_steps(STEPS))
            if each is not None:
                each(self.period)
            self.period += 1


def connect_all(name: str, source: str, target: str, n_pre: int, n_post: int, weight: float
                ) -> ProjectionPlan:
    """All-to-all static projection with 1 ms delays."""
    pre = np.repeat(np.arange(n_pre), n_post)
    post = np.tile(np.arange(n_post), n_pre)
    return ProjectionPlan(name, source, target, pre, post, np.full(pre.size, weight),
                          np.full(pre.size, 1.0))
