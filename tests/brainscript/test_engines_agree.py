"""A brain script's network on the numpy engine and on NEST: bit-identical spikes, final
membrane potentials and STDP weights (the numpy engine has every model the scripts use)."""

from __future__ import annotations

import pytest

from tests.brainscript.reference import build_bibikit, run_bibikit, script

pytestmark = pytest.mark.nest

NUMPY_HAS = [
    "cell_IF_curr_alpha.py", "cell_IF_curr_exp.py", "connector_AllToAll.py",
    "connector_FixedNumberPost.py", "connector_FixedNumberPre.py",
    "connector_FixedProbability.py", "connector_FixedProbability_default_rng.py",
    "connector_FromList.py", "connector_OneToOne.py", "synapse_STDP_Additive.py",
    "synapse_STDP_Multiplicative.py", "views_and_assembly.py", "cell_IF_cond_alpha.py",
    "cell_IF_cond_exp.py", "cell_EIF_cond_exp_isfa_ista.py", "synapse_TsodyksMarkram.py",
]


@pytest.mark.parametrize("name", NUMPY_HAS)
def test_numpy_and_nest_agree_bit_for_bit(name: str) -> None:
    source, filename = script(name)
    built = build_bibikit(source, filename, seed=9)
    numpy_run = run_bibikit(built, "numpy", 200.0, seed=9)
    nest_run = run_bibikit(built, "nest", 200.0, seed=9)
    assert numpy_run == nest_run
    assert sum(len(v) for k, v in numpy_run.items() if k.isdigit()) > 20


def test_poisson_sources_agree() -> None:
    source, filename = script("poisson_window.py")
    built = build_bibikit(source, filename, seed=4)
    numpy_run = run_bibikit(built, "numpy", 60.0, seed=4)
    nest_run = run_bibikit(built, "nest", 60.0, seed=4)
    assert numpy_run["0"] == nest_run["0"] and len(nest_run["0"]) > 2000
    other_seed = run_bibikit(build_bibikit(source, filename, seed=5), "nest", 60.0, seed=5)
    assert other_seed["0"] != nest_run["0"]
