"""The model catalogue holds NEST's names, defaults and units."""

from __future__ import annotations

import pytest

from bibikit import catalogue
from bibikit.errors import UserError


@pytest.mark.nest
@pytest.mark.parametrize(
    "info",
    [
        *catalogue.NEURON_MODELS.values(),
        *catalogue.SYNAPSE_MODELS.values(),
        *catalogue.DEVICE_MODELS.values(),
    ],
    ids=lambda info: info.name,
)
def test_defaults_are_nest_defaults(info):
    import nest
    defaults = nest.GetDefaults(info.name)
    for name, param in info.params.items():
        assert defaults[name] == pytest.approx(param.default, rel=1e-5), name


def test_lookup_suggests_the_closest_name():
    with pytest.raises(UserError) as error:
        catalogue.model("stdp_dopamin_synapse", "synapse")
    assert "did you mean 'stdp_dopamine_synapse'" in error.value.hint


def test_resolve_fills_defaults_and_checks_positivity():
    info = catalogue.NEURON_MODELS["iaf_psc_alpha"]
    params = info.resolve({"tau_m": 20})
    assert params["tau_m"] == 20.0 and params["C_m"] == 250.0
    with pytest.raises(UserError, match="tau_m must be > 0"):
        info.resolve({"tau_m": 0.0})
    with pytest.raises(UserError, match="must be a number"):
        info.resolve({"C_m": "big"})


def test_every_parameter_has_a_unit_and_a_doc():
    for table in (catalogue.NEURON_MODELS, catalogue.SYNAPSE_MODELS, catalogue.DEVICE_MODELS):
        for info in table.values():
            assert info.doc
            for param in info.params.values():
                assert param.unit and param.doc
