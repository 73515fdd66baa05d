"""Short real recordings shared by the report tests (made once per session)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.runtime.helpers import run_spec

SPECS = Path(__file__).resolve().parents[2] / "specs"
PID_SPEC = SPECS / "pid_balancer" / "pid_balancer.yaml"
BALANCING_SPEC = SPECS / "self_balancing_gain" / "self_balancing_gain_declarative.yaml"
# A push strong enough to topple the PD baseline, every second from 0.5 s.
TOPPLING_PUSHES = (
    "experiment.events.pushes.0.at=0.5",
    "experiment.events.pushes.0.repeat=1.0",
    "experiment.events.pushes.0.force=[20,0,0]",
)


@pytest.fixture(scope="session")
def pushed_pid(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """4 s of the PD baseline pushed over every second (several falls)."""
    out = tmp_path_factory.mktemp("pid") / "pushed_pid.mcap"
    run_spec(PID_SPEC, out, duration=4.0, overrides=tuple(TOPPLING_PUSHES))
    return out


@pytest.fixture(scope="session")
def balancing(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """3 s of the self-balancing experiment: spikes of every population, weights, falls."""
    out = tmp_path_factory.mktemp("balancing") / "balancing.mcap"
    run_spec(BALANCING_SPEC, out, duration=3.0)
    return out
