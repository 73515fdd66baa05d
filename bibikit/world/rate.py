"""A sensor's own rate in simulated time, and the sensors that have one: the camera and the
laser, each fixed to a link of a robot.

Reading k (0, 1, ...) is due at round(k·10⁹/rate) ns. A control period that reaches one or
more due readings takes one, of the world at the end of that period; the ones it passed over
are dropped, as a slow subscriber drops them.
"""

from __future__ import annotations

from typing import Generic, TypeVar

from bibikit.simtime import NS_PER_S
from bibikit.world.body import Body
from bibikit.world.plan import LinkSensorPlan

PlanT = TypeVar("PlanT", bound=LinkSensorPlan)


class Rate:
    """When a sensor with ``rate`` readings per simulated second has one due."""

    def __init__(self, rate: float) -> None:
        self.rate = rate
        self._next = 0

    def due_ns(self, reading: int) -> int:
        """When reading ``reading`` (0, 1, ...) is due (ns of simulated time)."""
        return round(reading * NS_PER_S / self.rate)

    def take(self, time_ns: int) -> bool:
        """Whether a reading is due at ``time_ns``; if so, every reading due by then is
        taken (one is made, the rest dropped)."""
        if time_ns < self.due_ns(self._next):
            return False
        while self.due_ns(self._next) <= time_ns:
            self._next += 1
        return True


class LinkSensor(Generic[PlanT]):
    """A sensor fixed to ``plan.link`` of ``body`` that reads at ``plan.rate`` (a ``kind``,
    as its errors name it: ``camera``, ``laser``)."""

    def __init__(self, plan: PlanT, body: Body, kind: str) -> None:
        self.plan = plan
        self.topic = plan.topic
        self._body = body
        self._link = body.link(plan.link, f"{kind} '{plan.name}' link", plan.where)
        self._rate = Rate(plan.rate)
