"""stdp_synapse and stdp_dopamine_synapse follow NEST's weight trajectories; the golden case."""

from __future__ import annotations

import numpy as np
import pytest
from brain_scenarios import golden_weight, plastic_plan, run

GOLDEN = 10.916360745076
"""The weight NEST 3.10 records at t = 301 ms in the golden case of ``golden_plan``
(parrot pre spikes at 11 and 301 ms, a post spike at 15 ms, dopamine at 61 and 81 ms, w0 = 10,
NEST's defaults otherwise): ``test_golden_da_stdp_case_on_nest`` recomputes it with NEST every
run, so the number is pinned to its source, and an independent implementation of Potjans et
al. (2010) reproduced it to 1.8e-15 when it was first measured."""


def test_golden_da_stdp_case_on_numpy():
    assert golden_weight("numpy") == pytest.approx(GOLDEN, rel=1e-12)


@pytest.mark.nest
def test_golden_da_stdp_case_on_nest():
    assert golden_weight("nest") == pytest.approx(GOLDEN, rel=1e-12)


@pytest.mark.nest
def test_weight_trajectories_match_nest_over_ten_seconds_with_dopamine():
    plan = plastic_plan()
    # input 0 is nearly silent, so post spikes pile up between its spikes and the bounded
    # post-spike history of the built-in engine has to hand them over early
    rates = {"pre": [0.3] + [20.0 + 8.0 * i for i in range(1, 10)], "dopamine": [40.0]}
    ours = run("numpy", plan, 500, 200, rates)
    ref = run("nest", plan, 500, 200, rates)
    for name in ("stdp", "da"):
        a, b = np.array(ours.weights[name]), np.array(ref.weights[name])
        assert not np.allclose(b[-1], b[0])  # the weights moved
        np.testing.assert_allclose(a, b, rtol=1e-9, atol=0)
    da = np.array(ref.weights["da"])
    assert (da == 25.0).any() or (da == 70.0).any()  # clipping was exercised
    for pop in ("post_stdp", "post_da"):
        np.testing.assert_array_equal(ours.spike_array(pop), ref.spike_array(pop))
