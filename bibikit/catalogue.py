"""The neuron, synapse and device models bibikit knows, as pure data.

Names, parameters, defaults and units are NEST 3.10's, so a NEST user recognises every word and
a spec runs unchanged on both engines. The spec validator reads this catalogue to check the names
in a spec; every engine reads it for defaults. It sits below the spec and brain packages and
imports nothing heavy.

Connection weights and delays are not listed: they are per-synapse values of a projection, not
model parameters (weight in pA for current-based and nS for conductance-based targets, delay in
ms).
"""

from __future__ import annotations

import difflib
import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from bibikit.errors import UserError

ModelKind = Literal["neuron", "synapse", "device"]
Inputs = Literal["current", "conductance", "parrot"]
"""How a neuron model takes its input spikes: as currents (pA; a negative weight inhibits), as
conductances (nS; a negative weight goes to the inhibitory conductance), or repeated (a parrot:
each spike on receptor 0 is emitted again, receptor 1 is received but not repeated)."""
Voltage = Literal["relative", "absolute", "none"]
"""How NEST keeps a neuron's membrane potential: relative to E_L (the exactly integrated iaf_psc
models, whose V_m is reported as y3 + E_L), as it is, or not at all (a parrot)."""
Integrator = Literal["exact", "gsl", "none"]
"""How NEST integrates a neuron model: exact propagators, GSL's adaptive rkf45 (its step size
starts at one resolution step), or nothing to integrate."""
Plasticity = Literal["static", "stdp", "dopamine", "short_term"]
"""What a synapse model changes: nothing, its weight by pair STDP, its weight by
dopamine-modulated STDP (fed by a volume transmitter), or its efficacy in the short term."""


@dataclass(frozen=True)
class Param:
    """One model parameter.

    Args:
        default: NEST's default value (in ``unit``).
        unit: NEST's unit (``ms``, ``mV``, ``pA``, ``pF``, ``nS``, ``1`` for dimensionless).
        positive: the value must be > 0 (time constants, capacitances, conductances).
        doc: one line saying what it is.
    """

    default: float
    unit: str
    positive: bool = False
    doc: str = ""


@dataclass(frozen=True)
class ModelInfo:
    """A model: its NEST name, kind and parameter table."""

    name: str
    kind: ModelKind
    params: Mapping[str, Param] = field(default_factory=dict)
    doc: str = ""
    inputs: Inputs = "current"
    """neurons: how input spikes act (see :data:`Inputs`)."""
    voltage: Voltage = "absolute"
    """neurons: how NEST keeps V_m (see :data:`Voltage`)."""
    integrator: Integrator = "exact"
    """neurons: how NEST integrates the model (see :data:`Integrator`)."""
    plasticity: Plasticity = "static"
    """synapses: what the synapse changes (see :data:`Plasticity`)."""

    @property
    def conductance_based(self) -> bool:
        """Whether input weights are conductances (nS), not currents (pA)."""
        return self.inputs == "conductance"

    @property
    def has_voltage(self) -> bool:
        """Whether the neuron has a membrane potential (a parrot has none)."""
        return self.voltage != "none"

    @property
    def receptors(self) -> tuple[int, ...]:
        """The receptor ports a connection may target (NEST's ``receptor_type``)."""
        return (0, 1) if self.inputs == "parrot" else (0,)

    @property
    def needs_volume_transmitter(self) -> bool:
        """Whether the synapse reads dopamine from a volume transmitter."""
        return self.plasticity == "dopamine"

    def defaults(self) -> dict[str, float]:
        """Parameter name to NEST default."""
        return {name: p.default for name, p in self.params.items()}

    def resolve(self, given: Mapping[str, float]) -> dict[str, float]:
        """The full parameter set: NEST defaults overridden by ``given``.

        Raises:
            UserError: for an unknown parameter name or a non-positive value of a positive one.
        """
        for key, value in given.items():
            check_param(self, key, value)
        return {**self.defaults(), **{k: float(v) for k, v in given.items()}}


def _p(default: float, unit: str, doc: str, positive: bool = False) -> Param:
    return Param(default=default, unit=unit, positive=positive, doc=doc)


_TAU_MINUS = _p(
    20.0, "ms", "STDP depression time constant (NEST keeps it on the post neuron)", True
)

_IAF_COMMON: dict[str, Param] = {
    "C_m": _p(250.0, "pF", "membrane capacitance", True),
    "E_L": _p(-70.0, "mV", "resting potential"),
    "I_e": _p(0.0, "pA", "constant external input current"),
    "V_th": _p(-55.0, "mV", "spike threshold"),
    "V_reset": _p(-70.0, "mV", "potential after a spike"),
    "t_ref": _p(2.0, "ms", "absolute refractory period"),
    "V_m": _p(-70.0, "mV", "initial membrane potential"),
    "tau_minus": _TAU_MINUS,
}

_PSC_SYN: dict[str, Param] = {
    "tau_m": _p(10.0, "ms", "membrane time constant", True),
    "tau_syn_ex": _p(2.0, "ms", "excitatory synaptic current time constant", True),
    "tau_syn_in": _p(2.0, "ms", "inhibitory synaptic current time constant", True),
}

_COND_EXP: dict[str, Param] = {
    "V_reset": _p(-60.0, "mV", "potential after a spike"),
    "g_L": _p(16.6667, "nS", "leak conductance", True),
    "E_ex": _p(0.0, "mV", "excitatory reversal potential"),
    "E_in": _p(-85.0, "mV", "inhibitory reversal potential"),
    "tau_syn_ex": _p(0.2, "ms", "excitatory conductance decay time", True),
    "tau_syn_in": _p(2.0, "ms", "inhibitory conductance decay time", True),
}

_AEIF: dict[str, Param] = {
    "C_m": _p(281.0, "pF", "membrane capacitance", True),
    "E_L": _p(-70.6, "mV", "leak reversal potential"),
    "V_th": _p(-50.4, "mV", "spike initiation threshold (exponential term)"),
    "V_m": _p(-70.6, "mV", "initial membrane potential"),
    "t_ref": _p(0.0, "ms", "absolute refractory period"),
    "g_L": _p(30.0, "nS", "leak conductance", True),
    "V_peak": _p(0.0, "mV", "spike detection threshold"),
    "Delta_T": _p(2.0, "mV", "slope factor of the exponential term"),
    "a": _p(4.0, "nS", "subthreshold adaptation"),
    "b": _p(80.5, "pA", "spike-triggered adaptation"),
    "tau_w": _p(144.0, "ms", "adaptation time constant", True),
    "w": _p(0.0, "pA", "initial adaptation current"),
    "gsl_error_tol": _p(1e-6, "1", "error bound of the GSL integrator", True),
}
"""The adaptive exponential models' own parameters (NEST's aeif_cond_* defaults)."""

_COND_ALPHA: dict[str, Param] = {
    "tau_syn_ex": _p(0.2, "ms", "excitatory conductance rise time (alpha)", True),
    "tau_syn_in": _p(2.0, "ms", "inhibitory conductance rise time (alpha)", True),
}
"""The alpha-shaped conductances' time constants, in place of :data:`_COND_EXP`'s decay times."""


def _by_name(*models: ModelInfo) -> dict[str, ModelInfo]:
    """A table of models keyed by their NEST names, so each name is written once."""
    return {info.name: info for info in models}


NEURON_MODELS: dict[str, ModelInfo] = _by_name(
    ModelInfo(
        "iaf_psc_alpha",
        "neuron",
        {**_IAF_COMMON, **_PSC_SYN, "V_min": _p(-math.inf, "mV", "lower bound of V_m")},
        "leaky integrate-and-fire, alpha-shaped current synapses, exact integration",
        voltage="relative",
    ),
    ModelInfo(
        "iaf_psc_exp",
        "neuron",
        {**_IAF_COMMON, **_PSC_SYN},
        "leaky integrate-and-fire, exponential current synapses, exact integration",
        voltage="relative",
    ),
    ModelInfo(
        "iaf_cond_alpha",
        "neuron",
        {**_IAF_COMMON, **_COND_EXP, **_COND_ALPHA},
        "leaky integrate-and-fire, alpha-shaped conductances (PyNN IF_cond_alpha)",
        inputs="conductance",
        integrator="gsl",
    ),
    ModelInfo(
        "parrot_neuron",
        "neuron",
        {"tau_minus": _TAU_MINUS},
        "repeats every spike it receives on receptor 0 in the same step; receptor 1 is silent",
        inputs="parrot",
        voltage="none",
        integrator="none",
    ),
    ModelInfo(
        "iaf_cond_exp",
        "neuron",
        {**_IAF_COMMON, **_COND_EXP},
        "leaky integrate-and-fire, exponentially decaying conductances (PyNN IF_cond_exp)",
        inputs="conductance",
        integrator="gsl",
    ),
    ModelInfo(
        "aeif_cond_exp",
        "neuron",
        {**_IAF_COMMON, **_COND_EXP, **_AEIF},
        "adaptive exponential integrate-and-fire, exponential conductances "
        "(PyNN EIF_cond_exp_isfa_ista)",
        inputs="conductance",
        integrator="gsl",
    ),
    ModelInfo(
        "aeif_cond_alpha",
        "neuron",
        {**_IAF_COMMON, **_COND_EXP, **_COND_ALPHA, **_AEIF},
        "adaptive exponential integrate-and-fire, alpha-shaped conductances "
        "(PyNN EIF_cond_alpha_isfa_ista)",
        inputs="conductance",
        integrator="gsl",
    ),
)

SYNAPSE_MODELS: dict[str, ModelInfo] = _by_name(
    ModelInfo("static_synapse", "synapse", {}, "fixed weight and delay"),
    ModelInfo(
        "stdp_synapse",
        "synapse",
        {
            "tau_plus": _p(20.0, "ms", "potentiation time constant", True),
            "lambda": _p(0.01, "1", "learning rate"),
            "alpha": _p(1.0, "1", "asymmetry: depression / potentiation step"),
            "mu_plus": _p(1.0, "1", "weight dependence exponent of potentiation"),
            "mu_minus": _p(1.0, "1", "weight dependence exponent of depression"),
            "Wmax": _p(100.0, "pA", "maximum weight (same unit and sign as the weight)"),
        },
        "all-to-all pair STDP, multiplicative/additive by mu (Guetig et al. 2003)",
        plasticity="stdp",
    ),
    ModelInfo(
        "stdp_dopamine_synapse",
        "synapse",
        {
            "A_plus": _p(1.0, "1", "eligibility increase at a post spike per unit pre trace"),
            "A_minus": _p(1.5, "1", "eligibility decrease at a pre spike per unit post trace"),
            "tau_plus": _p(20.0, "ms", "presynaptic trace time constant", True),
            "tau_c": _p(1000.0, "ms", "eligibility trace time constant", True),
            "tau_n": _p(200.0, "ms", "dopamine trace time constant", True),
            "b": _p(0.0, "1/ms", "dopamine baseline concentration"),
            "Wmin": _p(0.0, "pA", "minimum weight"),
            "Wmax": _p(200.0, "pA", "maximum weight"),
        },
        "dopamine-modulated STDP (Potjans, Morrison & Diesmann 2010), needs a volume_transmitter",
        plasticity="dopamine",
    ),
    ModelInfo(
        "tsodyks_synapse",
        "synapse",
        {
            "U": _p(0.5, "1", "utilisation: fraction of resources used per spike"),
            "tau_psc": _p(3.0, "ms", "postsynaptic current time constant (PyNN: the target's "
                          "tau_syn)", True),
            "tau_rec": _p(800.0, "ms", "recovery time constant (depression)", True),
            "tau_fac": _p(0.0, "ms", "facilitation time constant (0: none)"),
            "x": _p(1.0, "1", "initial fraction of available resources"),
            "y": _p(0.0, "1", "initial fraction of active resources"),
            "u": _p(0.0, "1", "initial release probability"),
        },
        "short-term depression and facilitation (Tsodyks, Uziel & Markram 2000; PyNN "
        "TsodyksMarkramSynapse)",
        plasticity="short_term",
    ),
)

DEVICE_MODELS: dict[str, ModelInfo] = _by_name(
    ModelInfo(
        "volume_transmitter",
        "device",
        {"deliver_interval": _p(1.0, "min-delay steps", "dopamine delivery interval", True)},
        "collects dopamine spikes and delivers them to stdp_dopamine_synapse connections",
    ),
)

_TABLES: dict[ModelKind, dict[str, ModelInfo]] = {
    "neuron": NEURON_MODELS,
    "synapse": SYNAPSE_MODELS,
    "device": DEVICE_MODELS,
}


def model(name: str, kind: ModelKind) -> ModelInfo:
    """The model ``name`` of ``kind``.

    Raises:
        UserError: naming the valid models and the closest match.
    """
    table = _TABLES[kind]
    if name not in table:
        raise UserError(f"unknown {kind} model '{name}'", hint=_did_you_mean(name, list(table)))
    return table[name]


def check_param(info: ModelInfo, key: str, value: float) -> None:
    """Raise a UserError unless ``key`` is a parameter of ``info`` and ``value`` is valid."""
    if key not in info.params:
        raise UserError(
            f"'{key}' is not a parameter of {info.name}", hint=_did_you_mean(key, list(info.params))
        )
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise UserError(f"{info.name}.{key} must be a number, got {value!r}")
    param = info.params[key]
    if param.positive and not value > 0:
        raise UserError(f"{info.name}.{key} must be > 0 ({param.unit}), got {value}")


def _did_you_mean(name: str, valid: list[str]) -> str:
    close = difflib.get_close_matches(name, valid, n=1)
    listing = ", ".join(sorted(valid)) or "none"
    prefix = f"did you mean '{close[0]}'? " if close else ""
    return f"{prefix}valid: {listing}"
