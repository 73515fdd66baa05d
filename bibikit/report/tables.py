"""The metrics table's columns, shared by the sweep's terminal table and the HTML pages, so
both show the same numbers in the same form."""

from __future__ import annotations

import math

from bibikit.report.metrics import MAX_PITCH_RMS_RAD, MIN_EARLY_FALLS, Metrics

COLUMNS = (
    "falls early",
    "falls late",
    "last fall (s)",
    "pitch RMS (rad)",
    "gyro RMS (rad/s)",
    "learned",
)


def _number(value: float | None, digits: int) -> str:
    if value is None or math.isnan(value):
        return "-"
    return f"{value:.{digits}f}"


def metric_cells(metrics: Metrics) -> tuple[str, ...]:
    """One row of :data:`COLUMNS` for ``metrics``."""
    return (
        str(metrics.falls_early),
        str(metrics.falls_late),
        _number(metrics.last_fall_s, 2),
        _number(metrics.pitch_rms_late, 4),
        _number(metrics.gyro_rms_late, 4),
        "yes" if metrics.learned else "no",
    )


def criterion_text(early_s: float, late_s: float) -> str:
    """The learning criterion in words, for summary lines and page headers."""
    degrees = math.degrees(MAX_PITCH_RMS_RAD)
    return (
        f">={MIN_EARLY_FALLS} falls in the first {early_s:g} s, 0 falls in the last "
        f"{late_s:g} s, pitch RMS < {degrees:.0f} deg ({MAX_PITCH_RMS_RAD} rad) in the last "
        f"{late_s:g} s"
    )


def text_table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> str:
    """Left-aligned plain-text columns separated by two spaces."""
    widths = [max(len(row[i]) for row in (header, *rows)) for i in range(len(header))]
    lines = ["  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True))
             for row in (header, *rows)]
    return "\n".join(line.rstrip() for line in lines)
