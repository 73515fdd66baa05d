"""bibikit.open_recording: pandas tables and a Neo block that agree with what the engine and
the world gave the loop, period by period (real runs, real pandas, neo and, if installed,
Elephant)."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

import bibikit
from bibikit.errors import UserError
from tests.runtime.helpers import SPECS

SELF_BALANCING = SPECS / "self_balancing_gain" / "self_balancing_gain.exc"


@pytest.fixture(scope="module")
def stepped(tmp_path_factory):
    """A 3 s run stepped by hand: what the loop saw each period, and the recording."""
    out = tmp_path_factory.mktemp("api") / "run.mcap"
    spikes: dict[str, Counter] = {}
    pitch, reset, events = [], [], Counter()
    with bibikit.Experiment(SELF_BALANCING, out=out, duration=3.0) as experiment:
        while not experiment.loop.done:
            observation = experiment.step()
            pitch.append(observation.sensors["/robot/imu"].pitch)
            kinds = [kind for kind, _ in observation.events]
            reset.append("reset" in kinds)  # then the observation is of the robot put back
            events.update(kinds)
            for population, batch in observation.spikes.items():
                spikes.setdefault(population, Counter()).update(batch.neuron.tolist())
    pitch = np.where(reset, np.nan, pitch)
    return bibikit.open_recording(out), spikes, pitch, events


def test_neo_block_has_one_train_per_neuron_with_the_engines_spike_counts(stepped) -> None:
    recording, spikes, _, _ = stepped
    segment = recording.to_neo().segments[0]
    sizes = recording.populations
    assert sizes["sensory_main"] == 18 and len(segment.spiketrains) == sum(sizes.values())
    for train in segment.spiketrains:
        population, neuron = train.annotations["population"], train.annotations["neuron"]
        assert len(train) == spikes.get(population, Counter())[neuron], train.name
        assert str(train.units.dimensionality) == "ms"
        assert float(train.t_start) == 0.0 and float(train.t_stop) == pytest.approx(3000.0)
    assert sum(len(t) for t in segment.spiketrains) > 0
    voltages = {signal.annotations["population"]: signal for signal in segment.analogsignals}
    assert set(voltages) == {"motor_main", "motor_mult"}
    assert voltages["motor_main"].shape == (30, 1)  # every 5th of 150 periods
    assert str(voltages["motor_main"].units.dimensionality) == "mV"


def test_elephant_runs_on_the_block(stepped) -> None:
    statistics = pytest.importorskip("elephant.statistics", reason="elephant is optional")
    train = max(stepped[0].to_neo().segments[0].spiketrains, key=len)
    rate = statistics.mean_firing_rate(train)
    assert float(rate.rescale("Hz")) == pytest.approx(len(train) / 3.0)


def test_tables_hold_what_the_loop_saw(stepped) -> None:
    recording, spikes, pitch, events = stepped
    imu = recording.series("/robot/imu")
    assert imu.index.name == "time_s" and len(imu) == 150
    kept = ~np.isnan(pitch)
    assert kept.sum() > 140
    np.testing.assert_array_equal(imu["pitch"].to_numpy()[kept], pitch[kept])
    assert imu.index[0] == pytest.approx(0.02)
    table = recording.events()
    counted = Counter(table["kind"])
    assert counted.pop("end") == 1 and counted == events
    frame = recording.spikes("sensory_main")
    assert Counter(frame["neuron"].tolist()) == spikes["sensory_main"]
    assert frame["time_ms"].is_monotonic_increasing
    weights = recording.weights("main_plastic")
    assert weights.shape == (30, 18) and weights.columns.name == "synapse"


def test_unknown_topics_and_populations_say_what_exists(stepped) -> None:
    recording = stepped[0]
    with pytest.raises(UserError) as raised:
        recording.series("/robot/imuu")
    assert "/robot/imu" in raised.value.hint
    with pytest.raises(UserError) as raised:
        recording.spikes("sensory")
    assert raised.value.hint.startswith("populations: sensory_main, motor_main")
