"""Patterns of the closed loop that the other plasticity tests do not produce, against NEST.

1. Spikes of multiplicity > 1: the loop's Poisson encoders put several spikes into one step at
   high rates, and a parrot repeats them as one spike of multiplicity m. NEST unrolls a spike's
   multiplicity into m single spikes before delivery, so a plastic synapse sees m presynaptic
   spikes (K+ grows by m, depression is applied m times), not one.
2. Bit-identity: NEST 3.10's PyPI build computes expm1 by its own Taylor-series fallback, which
   differs from the C library's in the last bit for some arguments; DA-STDP weight updates and
   the iaf_psc_alpha propagators use it, so with the C library's expm1 the weights and membrane
   potentials drift apart by ulps, and the closed loop turns ulps into different runs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from brain_scenarios import plastic_plan

from bibikit.brain import get_engine
from bibikit.testing.networks import bernoulli_trains
from bibikit.brain.kernel_base import nest_expm1
from bibikit.seeding import stream


def bursty_trains(rng: np.random.Generator, rates: list[float], after: int, steps: int):
    """Poisson trains in which about a third of the spikes come two or three times."""
    trains = []
    for train in bernoulli_trains(rng, rates, after, steps, 0.1):
        copies = rng.integers(0, 3, train.size) * (rng.random(train.size) < 0.35)
        trains.append(np.sort(np.concatenate([train, np.repeat(train, copies)])))
    return trains


def bursty_run(engine: str, periods: int = 150, steps: int = 200) -> dict[str, np.ndarray]:
    """Weights, post spikes and voltages per period, and the number of repeated pre spikes."""
    plan = plastic_plan()
    brain = get_engine(engine)(plan)
    rng = stream(11, "test.multiplicity")
    weights, spikes, voltages, repeated = [], [], [], 0
    try:
        for _ in range(periods):
            rates = [15.0 + 12.0 * i for i in range(10)]
            brain.set_spike_trains("pre", bursty_trains(rng, rates, brain.step, steps))
            brain.set_spike_trains("dopamine", bursty_trains(rng, [60.0], brain.step, steps))
            brain.advance_steps(steps)
            weights.append(np.concatenate([brain.weights("stdp"), brain.weights("da")]))
            batch = brain.spikes()
            spikes.append(np.concatenate([batch[p].step for p in ("post_stdp", "post_da")]))
            voltages.append(np.concatenate([brain.voltages(p) for p in ("post_stdp", "post_da")]))
            pre = batch["pre"].step * 10 + batch["pre"].neuron
            repeated += pre.size - np.unique(pre).size
    finally:
        brain.close()
    return {
        "weights": np.array(weights),
        "spikes": np.concatenate(spikes),
        "voltages": np.array(voltages),
        "repeated": np.array(repeated),
    }


@pytest.fixture(scope="module")
def runs() -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    return bursty_run("numpy"), bursty_run("nest")


@pytest.mark.nest
def test_plastic_weights_match_nest_with_repeated_spikes(runs):
    ours, ref = runs
    assert ref["repeated"] > 100  # the parrots really emitted spikes of multiplicity > 1
    assert not np.allclose(ref["weights"][-1], ref["weights"][0])
    np.testing.assert_allclose(ours["weights"], ref["weights"], rtol=1e-9, atol=0)
    np.testing.assert_array_equal(ours["spikes"], ref["spikes"])


@pytest.mark.nest
def test_weights_and_voltages_are_bit_identical_to_nest(runs):
    ours, ref = runs
    np.testing.assert_array_equal(ours["weights"], ref["weights"])
    np.testing.assert_array_equal(ours["voltages"], ref["voltages"])


def test_nest_expm1_is_expm1_to_a_few_ulps():
    # a sanity check of the series; bit-identity with NEST is what the test above checks
    xs = np.concatenate([np.linspace(-3.0, 3.0, 601), [-1e-12, 1e-300, -0.01, 0.0045]])
    for x in xs:
        assert nest_expm1(float(x)) == pytest.approx(math.expm1(x), rel=1e-15, abs=0)
    assert nest_expm1(0.0) == 0.0
