"""Learning metrics of one run: how often the robot fell early and late, and how still it
stood at the end.

The seed paper's claim (Fig. 6) is that the robot falls repeatedly at first and not at all
once trained; these numbers make that claim checkable per seed. All functions are pure: they
read the recording and compute, nothing else.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from bibikit.record.reader import Record
from bibikit.report.series import RunSeries, load_series, series_from_records

EARLY_S = 20.0
LATE_S = 30.0
MIN_EARLY_FALLS = 2
MAX_PITCH_RMS_RAD = 0.0524  # 3 degrees


@dataclass(frozen=True)
class Metrics:
    """Learning metrics of one run.

    Args:
        duration_s: simulated time of the run (s).
        early_s: length of the early window, from the start (s).
        late_s: length of the late window, up to the end (s).
        falls_early: falls detected before ``early_s``.
        falls_late: falls detected at or after ``duration_s - late_s``.
        total_falls: falls in the whole run.
        last_fall_s: time of the last fall (s), None when the robot never fell.
        pitch_rms_late: RMS of the body pitch over the late window (rad); NaN without IMU data.
        gyro_rms_late: RMS of the pitch rate (angular_velocity.y) over the late window
            (rad/s); NaN without IMU data.
    """

    duration_s: float
    early_s: float
    late_s: float
    falls_early: int
    falls_late: int
    total_falls: int
    last_fall_s: float | None
    pitch_rms_late: float
    gyro_rms_late: float

    @property
    def learned(self) -> bool:
        """The learning criterion: at least 2 falls early, none late, and a late pitch RMS
        below 3 degrees."""
        return (
            self.falls_early >= MIN_EARLY_FALLS
            and self.falls_late == 0
            and self.pitch_rms_late < MAX_PITCH_RMS_RAD
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready values (NaN becomes None), with the criterion as ``learned``."""
        values: dict[str, Any] = asdict(self)
        for key, value in values.items():
            if isinstance(value, float) and math.isnan(value):
                values[key] = None
        values["learned"] = self.learned
        return values


def _rms(values: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(values)))) if values.size else math.nan


def metrics_of(series: RunSeries, *, early_s: float = EARLY_S, late_s: float = LATE_S) -> Metrics:
    """Learning metrics of a run already read into a :class:`RunSeries`.

    Args:
        series: the run.
        early_s: the early window (s from the start).
        late_s: the late window (s before the end).
    """
    late_from = series.duration_s - late_s
    falls = series.fall_times_s
    late = series.imu_times_s >= late_from
    return Metrics(
        duration_s=series.duration_s,
        early_s=early_s,
        late_s=late_s,
        falls_early=int(np.count_nonzero(falls < early_s)),
        falls_late=int(np.count_nonzero(falls >= late_from)),
        total_falls=int(falls.size),
        last_fall_s=float(falls.max()) if falls.size else None,
        pitch_rms_late=_rms(series.pitch[late]),
        gyro_rms_late=_rms(series.gyro_y[late]),
    )


def metrics_from_records(
    records: Iterable[Record], *, early_s: float = EARLY_S, late_s: float = LATE_S
) -> Metrics:
    """Learning metrics from (topic, log_time_ns, payload) messages in recorded order."""
    return metrics_of(series_from_records(records), early_s=early_s, late_s=late_s)


def compute_metrics(
    path: str | Path, *, early_s: float = EARLY_S, late_s: float = LATE_S
) -> Metrics:
    """Learning metrics of the recording at ``path``.

    Args:
        path: an MCAP recording made by ``bibikit run``.
        early_s: the early window (s from the start).
        late_s: the late window (s before the end).
    """
    return metrics_of(load_series(path), early_s=early_s, late_s=late_s)
