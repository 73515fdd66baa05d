"""Every shipped experiment runs twice to the same recording (after Gymnasium's env checker):
once under the restricted policy (the default) and once trusted, so the policy is also shown
to change nothing in what a shipped spec records."""

from __future__ import annotations

import pytest

from bibikit.record import read_manifest
from tests.runtime.helpers import SPECS, run_spec

ENTRIES = sorted(
    path
    for pattern in ("*/*.exc", "*/*.yaml")
    for path in SPECS.glob(pattern)
)


def test_specs_are_shipped():
    assert {path.parent.name for path in ENTRIES} >= {"self_balancing", "pid_balancer"}


@pytest.mark.parametrize("entry", ENTRIES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_two_runs_restricted_and_trusted_give_the_same_digest(entry, tmp_path):
    first = run_spec(entry, tmp_path / "first.mcap", duration=1.0)
    second = run_spec(entry, tmp_path / "second.mcap", duration=1.0, trust=True)
    assert first.digest == second.digest
    assert first.sim_time_s == pytest.approx(1.0)
    assert read_manifest(tmp_path / "first.mcap")["restricted"] is True
    assert read_manifest(tmp_path / "second.mcap")["restricted"] is False


@pytest.mark.parametrize("folder, stem", [("self_balancing", "self_balancing"),
                                          ("self_balancing_gain", "self_balancing_gain")])
def test_the_xml_and_yaml_spellings_are_one_experiment(folder, stem):
    from bibikit.spec import load

    xml = load(SPECS / folder / f"{stem}.exc").model
    yaml = load(SPECS / folder / f"{stem}.yaml").model
    assert xml.bibi == yaml.bibi
    assert xml.experiment.model_copy(update={"bibi_conf": None}) == yaml.experiment
