"""The same closed-loop spec on the numpy engine and on NEST gives the same run.

With a spike-count readout the command depends on spikes alone, so the whole loop (spikes,
commands, IMU, pose) must agree exactly for 10 s; membrane potentials may differ in the last
bits of a double (the engines sum the same terms in another order), weights not at all. With a
membrane-potential readout those last bits reach the speed command, and the chaotic physics
then amplifies them: the test checks that everything is identical up to the first command that
differs, and that this command differs in rounding only.
"""

from __future__ import annotations

import pytest

from bibikit.record import read_messages
from tests.runtime.helpers import SPECS, run_spec

pytest.importorskip("nest", reason="NEST is not installed (pip install 'bibikit[nest]')")
pytestmark = pytest.mark.nest

SPEC = SPECS / "self_balancing" / "self_balancing_declarative.yaml"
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


def first_divergence(a, b, tolerance: float = 1e-9):
    """(topic, time, numpy message, nest message) of the first difference beyond rounding of
    membrane potentials, or None."""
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


def test_voltage_readout_runs_agree_until_a_rounding_difference(tmp_path):
    numpy_run, nest_run = both_engines(tmp_path, 3.0)
    divergence = first_divergence(numpy_run, nest_run)
    if divergence is None:
        return
    topic, time, x, y = divergence
    assert topic == "/robot/cmd_vel", f"diverged first at {topic} t={time} ns: {x} vs {y}"
    assert x["linear"]["x"] == pytest.approx(y["linear"]["x"], rel=1e-12, abs=1e-15)
