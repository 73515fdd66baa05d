"""A spec's Python runs restricted unless the user trusts it, and always within limits.

- :mod:`~bibikit.sandbox.policy`: what the restricted policy allows, decided at compile time
  (``bibikit validate`` reports it without running anything);
- :mod:`~bibikit.sandbox.guards`, :mod:`~bibikit.sandbox.imports`,
  :mod:`~bibikit.sandbox.modules`, :mod:`~bibikit.sandbox.facades`: what restricted code may
  do while it runs;
- :mod:`~bibikit.sandbox.limits`: the per-call wall-clock budget and the memory ceiling;
- :class:`Sandbox`: the one object every runner of spec Python uses.

Importing this package imports neither numpy nor cv2 (they load when code first uses them),
and its names are imported from their modules on first use: ``bibikit validate`` needs only
the policy's :func:`check`, not the runtime's guards, watchdog and memory limits.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from bibikit.sandbox.execution import Sandbox, failing_line, located_call
    from bibikit.sandbox.imports import Lazy
    from bibikit.sandbox.limits import LimitExceeded, Limits
    from bibikit.sandbox.modules import Facade, Refused
    from bibikit.sandbox.policy import TRUST_HINT, PolicyError, Problem, check

_MODULES = {
    "Sandbox": "execution", "failing_line": "execution", "located_call": "execution",
    "Lazy": "imports",
    "LimitExceeded": "limits", "Limits": "limits", "Facade": "modules", "Refused": "modules",
    "TRUST_HINT": "policy", "PolicyError": "policy", "Problem": "policy", "check": "policy",
}


def __getattr__(name: str) -> Any:
    """The package's names, imported from their modules on first use."""
    if name in _MODULES:
        value = getattr(import_module(f"bibikit.sandbox.{_MODULES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'bibikit.sandbox' has no attribute {name!r}")


__all__ = sorted(_MODULES)
