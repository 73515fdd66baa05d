"""Learning metrics, checked against values recomputed here from the raw messages."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from bibikit.record import read_messages
from bibikit.report import compute_metrics, metrics_from_records


def _raw(path: Path) -> tuple[list[float], list[tuple[float, float, float]], float]:
    """Fall times (s), IMU (t s, pitch, gyro y) and end time (s), straight from the file."""
    falls, imu, end = [], [], 0.0
    for topic, log_ns, payload in read_messages(path):
        end = max(end, log_ns / 1e9)
        if topic == "/experiment/events" and payload["kind"] == "fall":
            falls.append(log_ns / 1e9)
        elif topic == "/robot/imu":
            imu.append((log_ns / 1e9, payload["pitch"], payload["angular_velocity"]["y"]))
    return falls, imu, end


def _rms(values: list[float]) -> float:
    return math.sqrt(sum(v * v for v in values) / len(values))


@pytest.mark.parametrize("early_s, late_s", [(2.0, 1.5), (20.0, 30.0)])
def test_metrics_match_the_raw_messages(pushed_pid: Path, early_s: float, late_s: float) -> None:
    falls, imu, end = _raw(pushed_pid)
    assert len(falls) >= 2, "the pushes must topple the robot for this test to mean anything"
    metrics = compute_metrics(pushed_pid, early_s=early_s, late_s=late_s)
    late_from = end - late_s
    late_imu = [row for row in imu if row[0] >= late_from]
    assert metrics.duration_s == pytest.approx(end)
    assert metrics.total_falls == len(falls)
    assert metrics.falls_early == sum(t < early_s for t in falls)
    assert metrics.falls_late == sum(t >= late_from for t in falls)
    assert metrics.last_fall_s == pytest.approx(max(falls))
    assert metrics.pitch_rms_late == pytest.approx(_rms([row[1] for row in late_imu]))
    assert metrics.gyro_rms_late == pytest.approx(_rms([row[2] for row in late_imu]))


def test_windows_split_the_falls(pushed_pid: Path) -> None:
    falls, _, end = _raw(pushed_pid)
    metrics = compute_metrics(pushed_pid, early_s=2.0, late_s=1.5)
    assert 0 < metrics.falls_early < metrics.total_falls
    assert 0 < metrics.falls_late < metrics.total_falls
    assert not metrics.learned  # it still falls at the end


def test_balancing_run_metrics(balancing: Path) -> None:
    falls, imu, end = _raw(balancing)
    metrics = compute_metrics(balancing)
    assert metrics.total_falls == len(falls)
    assert metrics.pitch_rms_late == pytest.approx(_rms([row[1] for row in imu]))


def test_to_dict_is_json_ready(pushed_pid: Path) -> None:
    values = compute_metrics(pushed_pid).to_dict()
    assert json.loads(json.dumps(values)) == values
    assert set(values) >= {"falls_early", "falls_late", "last_fall_s", "pitch_rms_late",
                           "gyro_rms_late", "total_falls", "duration_s", "learned"}


def _events(times_s: list[float], end_s: float, pitch: float) -> list:
    records = [("/robot/imu", int(k * 20e6), {"roll": 0.0, "pitch": pitch, "yaw": 0.0,
                                              "angular_velocity": {"x": 0.0, "y": 0.0, "z": 0.0}})
               for k in range(1, int(end_s / 0.02) + 1)]
    records += [("/experiment/events", int(t * 1e9), {"kind": "fall", "data": {}})
                for t in times_s]
    return sorted(records, key=lambda record: record[1])


def test_learning_criterion() -> None:
    learned = metrics_from_records(_events([1.0, 5.0, 19.0], 60.0, pitch=0.01))
    assert (learned.falls_early, learned.falls_late, learned.learned) == (3, 0, True)
    one_early = metrics_from_records(_events([5.0], 60.0, pitch=0.01))
    assert not one_early.learned
    late_fall = metrics_from_records(_events([1.0, 5.0, 30.0], 60.0, pitch=0.01))
    assert late_fall.falls_late == 1 and not late_fall.learned
    wobbly = metrics_from_records(_events([1.0, 5.0], 60.0, pitch=0.06))
    assert wobbly.falls_late == 0 and not wobbly.learned


def test_no_falls_and_no_imu() -> None:
    metrics = metrics_from_records([("/experiment/events", 10**9, {"kind": "end", "data": {}})])
    assert metrics.total_falls == 0 and metrics.last_fall_s is None
    assert metrics.to_dict()["pitch_rms_late"] is None
