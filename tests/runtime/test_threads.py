"""``--threads N`` with NEST: what the thread count does to a run, and that the manifest,
replay and a sweep's resume all carry it.

NEST gives each virtual process its own random stream, so what NEST draws depends on the
number of threads. bibikit's networks draw nothing inside NEST (connections, weights, delays
and input spikes come from bibikit's seeded streams as explicit lists), and spikes are read
back in (step, neuron) order, so the recording does not change with the thread count: the
test pins that, and would catch a change that let NEST draw or read back per thread.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from bibikit.record import read_manifest
from bibikit.runtime.replay import replay
from bibikit.runtime.sweep import run_sweep
from tests.runtime.helpers import SPECS, run_spec

pytestmark = pytest.mark.nest

SPEC = SPECS / "self_balancing_gain" / "self_balancing_gain_declarative.yaml"


def _run(out: Path, threads: int) -> str:
    from bibikit.runtime import Experiment

    with Experiment(SPEC, engine="nest", threads=threads, out=out, duration=1.0) as experiment:
        return experiment.run().digest


def test_threads_are_recorded_replayed_and_leave_the_run_unchanged(tmp_path: Path) -> None:
    one = _run(tmp_path / "one.mcap", 1)
    two = _run(tmp_path / "two.mcap", 2)
    assert read_manifest(tmp_path / "one.mcap")["engine"]["threads"] == 1
    assert read_manifest(tmp_path / "two.mcap")["engine"]["threads"] == 2
    assert two == one
    assert run_spec(SPEC, tmp_path / "numpy.mcap", duration=1.0).digest == one
    replayed = replay(tmp_path / "two.mcap")
    assert replayed["match"] and replayed["engine"] == {"name": "nest", "threads": 2}


def test_sweep_records_threads_and_resumes_only_the_same_threads(tmp_path: Path) -> None:
    first = run_sweep(SPEC, (1,), out_dir=tmp_path, duration=0.5, engine="nest", threads=2)
    assert read_manifest(first.points[0].recording)["engine"]["threads"] == 2
    same = run_sweep(SPEC, (1,), out_dir=tmp_path, duration=0.5, engine="nest", threads=2)
    other = run_sweep(SPEC, (1,), out_dir=tmp_path, duration=0.5, engine="nest", threads=1)
    assert [same.points[0].attempts, other.points[0].attempts] == [0, 1]
    assert other.points[0].digest == first.points[0].digest
    assert read_manifest(other.points[0].recording)["engine"]["threads"] == 1
