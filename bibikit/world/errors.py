"""The world's error type (bad robot models, unknown topics, diverged physics) and the number
checks that raise it."""

from __future__ import annotations

import math

from bibikit.errors import UserError


class WorldError(UserError):
    """The world cannot be built or stepped as the plan asks; the message names the cause."""


def check_positive(value: float, what: str, where: str, *, allow_zero: bool = False) -> None:
    """A WorldError unless ``value`` is finite and > 0 (or >= 0 with ``allow_zero``)."""
    bad = not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero)
    if bad:
        bound = ">= 0" if allow_zero else "> 0"
        raise WorldError(
            f"{what} must be {bound}, got {value}" + (f" (defined at {where})" if where else "")
        )
