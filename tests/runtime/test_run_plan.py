"""One plan: a compiled run plan holds every device its transfer functions declare, the engine
builds exactly that plan's network, ``bibikit validate --plan`` prints it, and a reset in
place starts the run a new loop of the plan would make."""

from __future__ import annotations

import subprocess
import sys

from bibikit.runtime import Experiment, compile_spec, describe
from bibikit.spec import SpecError, load
from tests.runtime.helpers import SPECS

HEADLINE = SPECS / "self_balancing" / "self_balancing.exc"


def test_every_device_of_the_transfer_functions_is_in_the_plan() -> None:
    plan = compile_spec(load(HEADLINE))
    network = plan.network
    inputs = {i.name for i in (*network.spike_inputs, *network.current_inputs)}
    added = {name for device in plan.devices for _, name in device.adds}
    assert added and added <= inputs | {p.name for p in network.populations}
    kinds = {(device.owner, device.type) for device in plan.devices}
    # Python TFs' devices (named tf.<function>.<parameter>) and the declarative encoders'
    assert ("dopamine", "poisson") in kinds and ("encode_pitch", "poisson") in kinds
    assert ("drive", "spike_recorder") in kinds and ("explore", "dc_source") in kinds
    assert {d.name for d in plan.devices if d.owner == "dopamine"} == {"tf.dopamine.dopamine"}
    # nothing is added when the run starts: the engine builds the plan's network itself
    with Experiment(HEADLINE, duration=0.1) as experiment:
        assert experiment.loop.engine.plan is experiment.loop.plan.network
        assert {d.name for d in experiment.loop.plan.devices} == {d.name for d in plan.devices}


def test_validate_plan_prints_what_a_run_builds() -> None:
    done = subprocess.run([sys.executable, "-m", "bibikit", "validate", str(HEADLINE), "--plan"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    printed = done.stdout
    assert "valid (0 error(s)" in printed
    plan = compile_spec(load(HEADLINE))
    assert describe(plan) in printed
    for device in plan.devices:
        assert device.describe() in printed
    assert "pitch_motor: pitch -> motor, 32 x stdp_dopamine_synapse" in printed
    plain = subprocess.run([sys.executable, "-m", "bibikit", "validate", str(HEADLINE)],
                           capture_output=True, text=True, check=False)
    assert "devices (" not in plain.stdout  # validate alone compiles nothing


def test_a_reset_in_place_is_a_new_run_of_the_same_plan(tmp_path) -> None:
    out = tmp_path / "run.mcap"
    with Experiment(HEADLINE, out=out, duration=3.0) as experiment:
        loop = experiment.loop
        world, engine = loop.world, loop.engine
        first = experiment.run()
        assert first.events.get("fall", 0) >= 1  # it fell and was put back
        experiment.reset()
        assert experiment.loop is loop and loop.world is world and loop.engine is engine
        again = experiment.run()
    assert again.digest == first.digest and again.events == first.events


def test_the_spec_sets_the_volume_transmitters_deliver_interval() -> None:
    """``deliver_interval`` reaches the plan, and changes what the synapses learn (how often
    dopamine is handed to them changes NEST's event-driven integration)."""
    yaml_spec = SPECS / "self_balancing" / "self_balancing.yaml"
    key = "bibi.brain.volume_transmitters.0.deliver_interval"
    default = compile_spec(load(yaml_spec)).network.volume_transmitters[0]
    assert default.deliver_interval == 1
    plan = compile_spec(load(yaml_spec, [f"{key}=20"]))
    assert plan.network.volume_transmitters[0].deliver_interval == 20
    try:
        load(yaml_spec, [f"{key}=0"])
    except SpecError as error:
        assert [d.path for d in error.diagnostics] == [
            "bibi.brain.volume_transmitters[0].deliver_interval"]
        assert "greater than or equal to 1" in error.diagnostics[0].message
    else:
        raise AssertionError("deliver_interval 0 was accepted")
    weights = []
    for every in (1, 20):
        with Experiment(yaml_spec, duration=2.0, overrides=[f"{key}={every}"]) as experiment:
            experiment.run()
            weights.append(experiment.loop.engine.weights("pitch_motor"))
    assert len(weights[0]) == 32 and any(a != b for a, b in zip(*weights, strict=True))
