"""Simulated time as integer nanoseconds, and exact checks of period ratios.

Floating-point time drifts and makes "is 20 ms a multiple of 0.1 ms" a rounding question;
integer nanoseconds (the MCAP unit) make it exact.
"""

from __future__ import annotations

from fractions import Fraction

NS_PER_MS = 1_000_000
NS_PER_S = 1_000_000_000


def ms_to_ns(ms: float) -> int:
    """Convert milliseconds to integer nanoseconds, refusing values finer than 1 ns."""
    exact = Fraction(str(ms)) * NS_PER_MS
    if exact.denominator != 1:
        raise ValueError(f"{ms} ms is not a whole number of nanoseconds")
    return int(exact)


def s_to_ns(seconds: float) -> int:
    """Convert seconds to integer nanoseconds, refusing values finer than 1 ns."""
    exact = Fraction(str(seconds)) * NS_PER_S
    if exact.denominator != 1:
        raise ValueError(f"{seconds} s is not a whole number of nanoseconds")
    return int(exact)


def steps_per(period_ns: int, step_ns: int) -> int:
    """How many ``step_ns`` fit in ``period_ns``; ValueError unless it is a whole number."""
    if step_ns <= 0 or period_ns <= 0:
        raise ValueError("periods must be positive")
    count, rest = divmod(period_ns, step_ns)
    if rest:
        raise ValueError(f"{period_ns} ns is not an integer multiple of {step_ns} ns")
    return count
