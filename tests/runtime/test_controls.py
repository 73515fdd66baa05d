"""Each learning spec's controls are that experiment with one change, the one their name says;
the headline network starts with no preferred direction; the dopamine rule records the train
its controls are made from."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest

from bibikit.record import read_attachments, read_messages
from bibikit.report.dopamine_trains import MARKER, recorded_rates, train_literal, write_into
from bibikit.spec import load
from tests.runtime.helpers import SPECS, run_spec

LEARNING = [("self_balancing", "self_balancing", "dopamine.py"),
            ("self_balancing_gain", "self_balancing_gain", "dopamine.py")]


def _bibi(folder: str, name: str):
    return load(SPECS / folder / f"{name}.yaml").model.bibi


def _without_plasticity(bibi):
    projections = []
    for projection in bibi.brain.projections:
        if projection.synapse is not None and "A_plus" in projection.synapse.params:
            params = {**projection.synapse.params, "A_plus": 0.0, "A_minus": 0.0}
            synapse = projection.synapse.model_copy(update={"params": params})
            projection = projection.model_copy(update={"synapse": synapse})
        projections.append(projection)
    brain = bibi.brain.model_copy(update={"projections": projections})
    return bibi.model_copy(update={"brain": brain})


def _with_dopamine_tf(bibi, rule: str, replacement: str):
    tfs = [tf.model_copy(update={"src": replacement}) if getattr(tf, "src", None) == rule else tf
           for tf in bibi.transfer_functions]
    assert tfs != list(bibi.transfer_functions)
    return bibi.model_copy(update={"transfer_functions": tfs})


@pytest.mark.parametrize("folder, stem, rule", LEARNING)
def test_each_control_changes_one_thing(folder, stem, rule):
    experiment = _bibi(folder, stem)
    assert _bibi(folder, f"{stem}_frozen") == _without_plasticity(experiment)
    for control in ("constant_dopamine", "shuffled_dopamine"):
        assert _bibi(folder, f"{stem}_{control}") == _with_dopamine_tf(
            experiment, rule, f"{control}.py")
    base = load(SPECS / folder / f"{stem}.yaml").model.experiment
    for control in ("frozen", "constant_dopamine", "shuffled_dopamine"):
        spec = load(SPECS / folder / f"{stem}_{control}.yaml").model.experiment
        assert spec.events == base.events and spec.environment == base.environment
        assert [c.model_dump() for c in spec.success.conditions] == [
            {"metric": "falls", "first": None, "last": 60.0, "min": None, "max": 0.0},
            {"metric": "pitch_rms", "first": None, "last": 60.0, "min": None, "max": 0.0524}]


@pytest.mark.parametrize("seed", [0, 7])
def test_the_untrained_network_has_no_preferred_direction(seed):
    """Every sensory neuron starts with the same weight onto the forward and the backward
    motor neuron."""
    from bibikit.runtime import compile_spec

    plan = compile_spec(load(SPECS / "self_balancing" / "self_balancing.yaml"), seed=seed)
    plastic = [p for p in plan.network.projections if p.target == "motor" and p.source != "motor"]
    assert {p.name for p in plastic} == {"pitch_motor", "rate_motor", "speed_motor"}
    for projection in plastic:
        forward = projection.weight[projection.post == 0]
        backward = projection.weight[projection.post == 1]
        assert np.array_equal(projection.pre[projection.post == 0],
                              projection.pre[projection.post == 1])
        assert np.array_equal(forward, backward) and forward.size > 0


def test_the_dopamine_rule_records_the_rates_it_sets(tmp_path):
    out = tmp_path / "rates.mcap"
    run_spec(SPECS / "self_balancing" / "self_balancing.yaml", out, duration=2.0)
    rows = list(csv.DictReader(io.StringIO(
        read_attachments(out)["csv/dopamine_rates.csv"].decode())))
    assert len(rows) == 100
    rates = recorded_rates(out, "dopamine_rates.csv")["rate"]
    assert rates.min() >= 0.0 and rates.max() <= 1000.0 and rates.std() > 0.0
    counts = sum(len(m["neurons"]) for topic, _, m in read_messages(out)
                 if topic == "/brain/dopamine/spikes")
    expected = 2 * rates.sum() * 0.02  # two neurons, 20 ms a period
    assert abs(counts - expected) < 5 * np.sqrt(expected)


def test_a_written_train_reads_back_as_the_rounded_rates(tmp_path):
    tf = tmp_path / "shuffled.py"
    tf.write_text(f"CODE = 1\n{MARKER}\nold = 2\n")
    rates = {"rate": np.array([0.4, 499.5, 1000.2, 12.0]), "other": np.array([1.6, 0.0])}
    write_into(tf, rates, "test")
    namespace: dict = {}
    exec(tf.read_text(), namespace)  # noqa: S102 - the file we just wrote
    assert namespace["CODE"] == 1 and "old" not in namespace
    assert namespace["TRAIN_RATE"] == (0, 500, 1000, 12)
    assert namespace["TRAIN_OTHER"] == (2, 0)
    assert train_literal({"x": np.array([3.0])}) == "TRAIN_X = (\n    3,\n)\n"
