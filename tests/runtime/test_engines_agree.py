"""The same closed-loop spec on the numpy engine and on NEST gives the same run, bit for bit.

Spikes, membrane potentials and weights agree exactly, so the speed commands, the physics and
the whole recording do too. Where they would not, ``first_divergence`` names the first message
that differs (topic, time and both payloads), which says where to look.
"""

from __future__ import annotations

import pytest

from bibikit.record import read_messages
from tests.runtime.helpers import SPECS, run_spec

pytestmark = pytest.mark.nest

SPEC = SPECS / "self_balancing_gain" / "self_balancing_gain_declarative.yaml"
SPIKE_READOUT = (
    "bibi.transfer_functions.5.readout=spikes",
    "experiment.environment.robot_poses.0.pitch=0.1",
)


def both_engines(tmp_path, duration: float, overrides: tuple[str, ...] = ()):
    runs = []
    for engine in ("numpy", "nest"):
        out = tmp_path / f"{engine}.mcap"
        run_spec(SPEC, out, duration=duration, engine=engine, overrides=overrides)
        runs.append(list(read_messages(out)))
    return runs


def first_divergence(a, b, tolerance: float = 0.0):
    """(topic, time, numpy message, nest message) of the first difference (membrane
    potentials may differ by ``tolerance`` mV), or None."""
    assert len(a) == len(b)
    for (topic, time, x), (topic_b, time_b, y) in zip(a, b, strict=True):
        assert (topic, time) == (topic_b, time_b)
        if topic.endswith("/voltage"):
            if all(abs(u - v) <= tolerance for u, v in zip(x["V_m"], y["V_m"], strict=True)):
                continue
        if x != y:
            return topic, time, x, y
    return None


def test_spike_readout_runs_agree_for_10_s(tmp_path):
    numpy_run, nest_run = both_engines(tmp_path, 10.0, SPIKE_READOUT)
    divergence = first_divergence(numpy_run, nest_run)
    assert divergence is None, f"first divergence: {divergence}"
    spikes = sum(len(m["neurons"]) for t, _, m in numpy_run if t.endswith("motor_main/spikes"))
    assert spikes > 50


def test_the_shipped_experiment_records_the_same_digest_on_both_engines(tmp_path):
    digests = []
    for engine in ("numpy", "nest"):
        summary = run_spec(SPECS / "self_balancing_gain" / "self_balancing_gain.exc",
                           tmp_path / f"{engine}.mcap", duration=10.0, engine=engine)
        digests.append(summary.digest)
    if digests[0] != digests[1]:
        divergence = first_divergence(list(read_messages(tmp_path / "numpy.mcap")),
                                      list(read_messages(tmp_path / "nest.mcap")), tolerance=0.0)
        pytest.fail(f"digests differ; first divergence: {divergence}")
