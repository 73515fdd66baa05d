"""A spec's Python runs restricted unless the user trusts it, and always within limits.

- :mod:`~bibikit.sandbox.policy`: what the restricted policy allows, decided at compile time
  (``bibikit validate`` reports it without running anything);
- :mod:`~bibikit.sandbox.guards`, :mod:`~bibikit.sandbox.imports`,
  :mod:`~bibikit.sandbox.modules`, :mod:`~bibikit.sandbox.facades`: what restricted code may
  do while it runs;
- :mod:`~bibikit.sandbox.limits`: the per-call wall-clock budget and the memory ceiling;
- :class:`Sandbox`: the one object every runner of spec Python uses.

Importing this package imports neither numpy nor cv2 (they load when code first uses them).
"""

from __future__ import annotations

from bibikit.sandbox.execution import Sandbox, failing_line
from bibikit.sandbox.imports import Lazy
from bibikit.sandbox.limits import LimitExceeded, Limits
from bibikit.sandbox.modules import Facade, Refused
from bibikit.sandbox.policy import TRUST_HINT, PolicyError, Problem, check

__all__ = [
    "TRUST_HINT",
    "Facade",
    "Lazy",
    "LimitExceeded",
    "Limits",
    "PolicyError",
    "Problem",
    "Refused",
    "Sandbox",
    "check",
    "failing_line",
]
