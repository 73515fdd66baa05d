"""Plasticity in the closed loop, on short runs: dopamine above its baseline strengthens the
synapses that drove the motor neuron, dopamine below weakens them, and the frozen control's
weights never move."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from bibikit.record import read_messages
from tests.runtime.helpers import SPECS, run_spec

FOLDER = SPECS / "self_balancing_gain"


def weight_history(path, projection: str) -> np.ndarray:
    return np.array([
        m["weight"] for topic, _, m in read_messages(path)
        if topic == f"/brain/{projection}/weights"
    ])


def spike_counts(path, population: str, size: int) -> np.ndarray:
    counts = np.zeros(size)
    for topic, _, m in read_messages(path):
        if topic == f"/brain/{population}/spikes":
            np.add.at(counts, m["neurons"], 1)
    return counts


def test_dopamine_above_baseline_strengthens_the_active_synapses(tmp_path):
    out = tmp_path / "learn.mcap"
    run_spec(FOLDER / "self_balancing_gain.yaml", out, duration=4.0)
    history = weight_history(out, "main_plastic")
    change = history[-1] - history[0]
    assert change.sum() > 1.0
    active = spike_counts(out, "sensory_main", 18) > 0
    assert change[active].sum() > 0
    assert np.all(np.abs(change[~active]) < 1e-12)


def test_dopamine_below_baseline_weakens_them(tmp_path):
    out = tmp_path / "punish.mcap"
    # a dopamine baseline b of 0.7 (700 Hz) is above every rate TF2 can set (600 Hz at most)
    run_spec(FOLDER / "self_balancing_gain.yaml", out, duration=4.0, overrides=(
        "bibi.brain.projections.0.synapse.params.b=0.7",
        "bibi.brain.projections.1.synapse.params.b=0.7",
    ))
    change = weight_history(out, "main_plastic")[-1] - weight_history(out, "main_plastic")[0]
    assert change.sum() < -1.0
    # a synapse whose eligibility trace is negative (post before pre) grows under (n - b) < 0
    assert (change < 0).sum() > 2 * (change > 0).sum()


def test_the_frozen_control_keeps_its_weights(tmp_path):
    out = tmp_path / "frozen.mcap"
    summary = run_spec(FOLDER / "self_balancing_gain_frozen.yaml", out, duration=4.0)
    for projection in ("main_plastic", "mult_plastic"):
        history = weight_history(out, projection)
        assert len(history) == 40
        assert np.array_equal(history, np.repeat(history[:1], len(history), axis=0))
    assert summary.events.get("fall", 0) >= 1


def test_saved_weights_balance_a_fresh_pushed_run_from_the_first_second(tmp_path):
    out = tmp_path / "trained.mcap"
    summary = run_spec(FOLDER / "self_balancing_gain_trained.yaml", out, duration=20.0, seed=11)
    assert summary.events.get("push_start") == 2
    assert summary.events.get("fall", 0) == 0
    saved = json.loads((FOLDER / "trained_weights.json").read_text())
    assert np.array_equal(weight_history(out, "main_plastic")[0], saved["main_plastic"])


def test_the_saved_weights_are_what_the_command_exports(tmp_path):
    """bibikit weights writes the last recorded weights of every projection."""
    out = tmp_path / "short.mcap"
    run_spec(FOLDER / "self_balancing_gain.yaml", out, duration=1.0)
    exported = tmp_path / "weights.json"
    done = subprocess.run(
        [sys.executable, "-m", "bibikit", "weights", str(out), "--out", str(exported)],
        capture_output=True, text=True, check=False,
    )
    assert done.returncode == 0, done.stderr
    saved = json.loads(exported.read_text())
    assert saved["main_plastic"] == weight_history(out, "main_plastic")[-1].tolist()
    assert len(saved["mult_plastic"]) == 6
