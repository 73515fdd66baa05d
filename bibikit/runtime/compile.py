"""Compile a validated spec into a frozen :class:`RunPlan`: everything a run builds.

Everything random about the network (connectivity, initial weights, drawn delays) is drawn
here, from one named stream per projection and quantity, so adding a projection never shifts
the draws of another and both engines receive the same explicit network. The transfer
functions' devices are compiled into that network here too (:func:`bibikit.tf.compile_tfs`:
their files run once, under the run's sandbox, to learn what they map), so the loop only runs
the plan.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from bibikit.brain.connect import connect, draw
from bibikit.brain.network_plan import (
    NetworkPlan,
    PopulationPlan,
    ProjectionPlan,
    VolumeTransmitterPlan,
)
from bibikit.errors import UserError
from bibikit.record.manifest import SpecOrigin
from bibikit.runtime.compile_world import compile_world
from bibikit.runtime.run_plan import RecordingPlan, RunPlan
from bibikit.sandbox import Sandbox
from bibikit.seeding import check_seed, stream
from bibikit.simtime import ms_to_ns, s_to_ns
from bibikit.spec import Spec
from bibikit.spec import model as m
from bibikit.statemachine import MachineSource
from bibikit.tf import DeclarativeTFPlan, DevicePlan, PythonTFPlan, compile_tfs
from bibikit.tf.data import DataFile
from bibikit.vocabulary import Mode


class CompileError(UserError):
    """The spec is valid but cannot be run as written (e.g. no duration)."""


def compile_spec(
    spec: Spec, *, seed: int | None = None, duration_s: float | None = None,
    sandbox: Sandbox | None = None, brain: bool = True,
) -> RunPlan:
    """Resolve ``spec`` into a run plan.

    Args:
        spec: a loaded, validated spec.
        seed: overrides the experiment seed.
        duration_s: overrides the experiment timeout (simulated seconds); with neither, the
            plan has no duration (the caller says how long to run).
        sandbox: where a brain script and the transfer functions' files run [restricted,
            default limits].
        brain: compile the brain and its transfer functions; without, the plan has the world
            only (for a controller that takes the brain's place: an agent, a baseline).
    """
    root = spec.model
    experiment = root.experiment or m.Experiment(name="brain only")
    if root.bibi is None and experiment.bibi_conf is not None:
        raise CompileError(f"the experiment's BIBI file {experiment.bibi_conf.src} is not there",
                           hint="put the .bibi file where bibiConf src says, relative to the "
                           ".exc")
    bibi = root.bibi or m.Bibi()
    run_seed = check_seed(experiment.seed if seed is None else seed)
    period_ns = ms_to_ns(bibi.timestep)
    duration_ns = run_duration_ns(spec, duration_s)
    world = compile_world(spec, experiment, bibi)  # before the brain: a missing robot is cheap
    mode = Mode(bibi.mode or Mode.PYNN_NEST)
    python_tfs: list[PythonTFPlan] = []
    declarative_tfs: list[DeclarativeTFPlan] = []
    devices: tuple[DevicePlan, ...] = ()
    data_files = tuple(DataFile(d.name, d.src, spec.read(d.src)) for d in bibi.data_files)
    if not brain:
        network, sizes, views = NetworkPlan((bibi.brain or m.Brain()).resolution), {}, {}
    else:
        network, sizes, views = _brain(spec, bibi, run_seed, sandbox)
        python_tfs = _python_tfs(spec, bibi)
        declarative_tfs = [DeclarativeTFPlan(tf, _where(spec, tf))
                           for tf in bibi.transfer_functions
                           if not isinstance(tf, (m.PythonTF, m.XmlTF))]
        network, devices = compile_tfs(network, python_tfs, declarative_tfs, seed=run_seed,
                                       populations=sizes, views=views, mode=mode,
                                       sandbox=sandbox, data_files=data_files)
    return RunPlan(
        name=experiment.name,
        seed=run_seed,
        period_ns=period_ns,
        duration_ns=duration_ns,
        network=network,
        populations=sizes,
        views=views,
        mode=mode,
        world=world.plan,
        state_machines=tuple(_machines(spec, experiment)),
        python_tfs=tuple(python_tfs),
        data_files=data_files,
        declarative_tfs=tuple(declarative_tfs),
        devices=devices,
        recording=_recording(bibi.recording),
        origin=SpecOrigin.of(spec, tuple(stand_in.manifest() for stand_in in world.stand_ins)),
        success=tuple(
            c.model_dump(exclude_none=True) for c in (experiment.success.conditions
                                                     if experiment.success else ())
        ),
    )


def run_duration_ns(spec: Spec, duration_s: float | None = None) -> int | None:
    """How long a run of ``spec`` lasts (ns): ``duration_s`` [the experiment timeout], rounded
    down to whole control periods; None when neither is given.

    Raises:
        CompileError: when that is shorter than one control period.
    """
    experiment = spec.model.experiment or m.Experiment(name="brain only")
    duration = duration_s if duration_s is not None else experiment.timeout
    if duration is None:
        return None
    period_ns = ms_to_ns((spec.model.bibi or m.Bibi()).timestep)
    duration_ns = s_to_ns(duration)
    duration_ns -= duration_ns % period_ns
    if duration_ns <= 0:
        raise CompileError(f"a run of {duration} s is shorter than one control period")
    return duration_ns


def _where(spec: Spec, node: object) -> str:
    location = spec.location(node)
    return str(location) if location else ""


# --------------------------------------------------------------------------- brain
def _brain(spec: Spec, bibi: m.Bibi, seed: int, sandbox: Sandbox | None
           ) -> tuple[NetworkPlan, dict[str, int], dict[str, tuple[str, tuple[int, ...]]]]:
    """The brain's network (declared, or built by its brain script), sizes and views."""
    if bibi.brain is None and bibi.brain_model is not None and bibi.brain_model.file:
        return _script_brain(spec, bibi, seed, sandbox)
    declared = bibi.brain or m.Brain()
    sizes = {population.name: population.size for population in declared.populations}
    return _network(declared, seed, spec), sizes, _views(bibi.brain_model, declared)


def _script_brain(spec: Spec, bibi: m.Bibi, seed: int,
                  sandbox: Sandbox | None) -> tuple[NetworkPlan, dict, dict]:
    """The network of an NRP brain script (bibikit.brainscript), its sizes and views."""
    from bibikit.brainscript import build_brain

    assert bibi.brain_model is not None and bibi.brain_model.file
    brain_model = bibi.brain_model
    built = build_brain(spec, brain_model.file, brain_model.populations, seed=seed,
                        mode=bibi.mode, period_ms=bibi.timestep, sandbox=sandbox)
    recording = bibi.recording or m.Recording()
    for kind, names, known in (
        ("population", recording.voltages, [p.name for p in built.network.populations]),
        ("projection", recording.weights, [p.name for p in built.network.projections]),
    ):
        for name in names:
            if name not in known:
                raise CompileError(
                    f"{_where(spec, recording)}: the brain script has no {kind} '{name}' to "
                    "record", hint=f"its {kind}s: {', '.join(known) or 'none'}")
    return built.network, built.sizes, built.views


def _network(brain: m.Brain, seed: int, spec: Spec) -> NetworkPlan:
    sizes = {population.name: population.size for population in brain.populations}
    return NetworkPlan(
        resolution_ms=brain.resolution,
        populations=tuple(
            PopulationPlan(p.name, p.model, p.size, dict(p.params)) for p in brain.populations
        ),
        projections=tuple(
            _projection(p, sizes, brain.resolution, seed, spec) for p in brain.projections
        ),
        volume_transmitters=tuple(
            VolumeTransmitterPlan(vt.name, vt.source, deliver_interval=vt.deliver_interval)
            for vt in brain.volume_transmitters
        ),
    )


def _projection(
    projection: m.Projection, sizes: dict[str, int], resolution_ms: float, seed: int, spec: Spec
) -> ProjectionPlan:
    pre_ids = np.asarray(projection.source.select(sizes[projection.source.population]), np.int64)
    post_ids = np.asarray(projection.target.select(sizes[projection.target.population]), np.int64)
    connector = projection.connector.model_dump(exclude={"rule"})
    pairs = connector.pop("pairs", None)
    if pairs is not None:  # the spec's {pre, post} pairs as connect() takes them
        connector["pre"] = [pair["pre"] for pair in pairs]
        connector["post"] = [pair["post"] for pair in pairs]
    rng = stream(seed, f"brain.connectivity.{projection.name}")
    pre, post = connect(projection.connector.rule, len(pre_ids), len(post_ids), rng, **connector)
    count = len(pre)
    if isinstance(projection.weight, m.FromFile):
        weight = _saved_weights(spec, projection, count)
    else:
        rng = stream(seed, f"brain.weight.{projection.name}")
        weight = draw(_value(projection.weight), count, rng)
    delay = draw(_value(projection.delay), count, stream(seed, f"brain.delay.{projection.name}"))
    # NEST rounds delays to the grid and needs at least one step.
    delay = np.maximum(np.round(delay / resolution_ms), 1.0) * resolution_ms
    return ProjectionPlan(
        name=projection.name,
        source=projection.source.population,
        target=projection.target.population,
        pre=pre_ids[pre],
        post=post_ids[post],
        weight=weight,
        delay=delay,
        synapse=projection.synapse.model,
        synapse_params=dict(projection.synapse.params),
        volume_transmitter=projection.synapse.volume_transmitter,
        receptor_type=projection.receptor_type,
    )


def _saved_weights(spec: Spec, projection: m.Projection, count: int) -> np.ndarray:
    """Weights saved by ``bibikit weights``, checked against the number of synapses."""
    assert isinstance(projection.weight, m.FromFile)
    ref = projection.weight.from_file
    saved = json.loads(spec.read(ref.src))
    weight = np.asarray(saved[ref.key or projection.name], dtype=np.float64)
    if len(weight) != count:
        raise CompileError(
            f"{_where(spec, projection)}: {ref.src} holds {len(weight)} weights for projection "
            f"'{projection.name}', which has {count} synapses",
            hint="save the weights from a run of the same network (bibikit weights)",
        )
    return weight


def _value(value: Any) -> Any:
    """A weight or delay as ``connect.draw`` takes it: a float or a distribution dict."""
    return value.model_dump() if hasattr(value, "model_dump") else float(value)


def _views(
    brain_model: m.BrainModel | None, brain: m.Brain
) -> dict[str, tuple[str, tuple[int, ...]]]:
    """BIBI population selectors over the circuit (the declarative populations, concatenated)."""
    circuit: list[tuple[str, int]] = [
        (population.name, index)
        for population in brain.populations
        for index in range(population.size)
    ]
    views: dict[str, tuple[str, tuple[int, ...]]] = {}
    for selector in brain_model.populations if brain_model else ():
        if isinstance(selector, m.CountSelector):
            continue
        members = [circuit[i] for i in selector.indices() if i < len(circuit)]
        names = {name for name, _ in members}
        if len(names) > 1:
            raise CompileError(
                f"BIBI population '{selector.population}' spans populations "
                f"{sorted(names)}; a view must lie within one population"
            )
        if members:
            views[selector.population] = (members[0][0], tuple(i for _, i in members))
    return views


# --------------------------------------------------------------------------- transfer functions
def _python_tfs(spec: Spec, bibi: m.Bibi) -> list[PythonTFPlan]:
    plans = []
    for tf in bibi.transfer_functions:
        if not isinstance(tf, m.PythonTF):
            continue
        if tf.src:
            code, filename, offset = spec.read(tf.src).decode("utf-8"), tf.src, 0
        else:
            location = spec.location(tf)
            code = tf.code or ""
            filename = location.file if location else "<inline>"
            offset = location.line if location else 0
        plans.append(
            PythonTFPlan(
                filename=filename,
                code=code,
                active=tf.active,
                priority=tf.priority,
                on_error=tf.on_error,
                line_offset=offset,
                where=_where(spec, tf),
            )
        )
    return plans


def _machines(spec: Spec, experiment: m.Experiment) -> list[MachineSource]:
    """The ExD's state machines with their code (as validated and digested)."""
    machines = []
    for machine in [*experiment.experiment_control, *experiment.experiment_evaluation]:
        try:
            code = spec.read(machine.src).decode("utf-8")
        except KeyError:
            raise CompileError(f"state machine '{machine.id}': its file {machine.src} is "
                               "not there", hint="put it in the experiment folder") from None
        machines.append(MachineSource(machine.id, machine.src, code))
    return machines


def _recording(recording: m.Recording | None) -> RecordingPlan:
    if recording is None:
        return RecordingPlan()
    return RecordingPlan(tuple(recording.voltages), tuple(recording.weights), recording.every,
                         level=recording.level, images_every=recording.images_every)
