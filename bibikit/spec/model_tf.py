"""The transfer-function part of the model: NRP Python TFs, the 2018-06 XML TFs kept verbatim,
and bibikit's declarative TFs."""

import math
from typing import Annotated, Any, Literal

from pydantic import Field

from bibikit.spec.model_brain import NeuronRefField
from bibikit.spec.nodes import Node, NonNegative, Positive
from bibikit.vocabulary import CMD_VEL_TOPIC


class PythonTF(Node):
    """NRP ``PythonTransferFunction``: decorated Python in a file (``src``) or inline."""

    kind: Literal["python"]
    src: str | None = Field(None, description="Python file; if given, inline code is ignored.")
    code: str | None = Field(None, description="Inline Python code.")
    active: bool = Field(True, description="Run it [true].")
    priority: int = Field(0, ge=0, description="Higher runs first [0].")
    on_error: Literal["stop", "disable"] = Field(
        "stop", description="On an exception: stop the run or disable this TF [stop]."
    )


class Term(Node):
    """One term of a signal: gain × a message field of a topic."""

    topic: str
    field: str = Field(
        pattern=r"^[A-Za-z][A-Za-z0-9_]*(\.[A-Za-z][A-Za-z0-9_]*)*$",
        description="Dotted message field, e.g. pitch, angular_velocity.y (names, no '_' "
        "first: a field is read, never an attribute of Python's).")
    gain: float = Field(1.0, description="Factor [1.0].")


class SignalTF(Node):
    """A linear combination of sensor and command fields, computed every period."""

    kind: Literal["signal"]
    name: str
    terms: list[Term] = Field(min_length=1)


class Device(Node):
    """Connection of an input device (one Poisson source per neuron) to its neurons."""

    weight: float = Field(1.0, description="Weight (pA or nS) [1.0].")
    delay: Positive = Field(1.0, description="Delay (ms) [1.0].")


class GaussianEncoder(Node):
    """Gaussian receptive fields: a signal sets the Poisson rates of a population."""

    kind: Literal["gaussian_encoder"]
    name: str
    signal: str = Field(description="Signal encoded.")
    population: NeuronRefField
    range: tuple[float, float] = Field(
        (-math.pi / 2, math.pi / 2), description="Signal range mapped onto the neurons."
    )
    width: Positive = Field(1.0, description="Receptive-field width c (neurons) [1.0].")
    peak_rate: Positive = Field(description="Peak rate α (Hz).")
    peak_full_at: Positive | None = Field(
        None, description="α is scaled by min(1, |signal|/peak_full_at) [no scaling]."
    )
    device: Device = Field(default_factory=Device)

    def rates(self, size: int, values: Any) -> Any:
        """rate_i(s) = α·exp(−(i − b(s))²/2c²) (Hz), b = (clip(s, lo, hi) − lo)/(hi − lo)·(N − 1),
        α = peak_rate, times min(1, |s|/peak_full_at) when that is given: the rates of the
        ``size`` neurons for each signal value (``values`` a number: shape (size,); an
        array: (size, *values.shape)). The one formula the run and the report use."""
        import numpy as np  # here, so validating a spec imports no numpy

        values = np.asarray(values, dtype=np.float64)
        low, high = self.range
        centre = (np.clip(values, low, high) - low) / (high - low) * (size - 1)
        peak = np.full_like(values, self.peak_rate)
        if self.peak_full_at is not None:
            peak *= np.minimum(1.0, np.abs(values) / self.peak_full_at)
        index = np.arange(size, dtype=np.float64).reshape((size,) + (1,) * values.ndim)
        return peak * np.exp(-((index - centre) ** 2) / (2.0 * self.width**2))


class DopamineRule(Node):
    """Dopamine rate from a signal: clip(baseline + gain·(|s_k| − decay·|s_k−1| − offset))."""

    kind: Literal["dopamine_rule"]
    name: str
    signal: str
    population: NeuronRefField
    baseline: NonNegative = Field(description="Baseline rate (Hz).")
    gain: float = Field(description="Hz per unit of the signal.")
    decay: float = Field(0.0, description="Weight of the previous |signal| [0].")
    offset: float = Field(0.0, description="Subtracted from the signal term [0].")
    min: NonNegative = Field(0.0, description="Lower rate limit (Hz) [0].")
    max: Positive = Field(description="Upper rate limit (Hz).")
    device: Device = Field(default_factory=Device)


class Multiplier(Node):
    """A second population whose activity scales the command: × (1 + gain·A)."""

    population: NeuronRefField
    gain: float


class TwistDecoder(Node):
    """Motor activity to a geometry_msgs/Twist forward command."""

    kind: Literal["twist_decoder"]
    name: str
    population: NeuronRefField
    readout: Literal["voltage", "spikes", "voltage_and_spikes"] = "voltage_and_spikes"
    multiplier: Multiplier | None = None
    sign_signal: str | None = Field(None, description="The command takes this signal's sign.")
    gain: float = Field(description="m/s² (acceleration) or m/s (velocity) per unit activity.")
    mode: Literal["acceleration", "velocity"] = "acceleration"
    limit: Positive = Field(description="Command limit (m/s).")
    topic: str = Field(CMD_VEL_TOPIC, description=f"Topic [{CMD_VEL_TOPIC}].")


class XmlTF(Node):
    """An NRP 2018-06 XML transfer function (Robot2Neuron, Neuron2Robot, Neuron2Monitor).

    Kept verbatim so conversion is lossless; bibikit does not run it (a warning says so).
    """

    kind: Literal["nrp_xml"]
    xml: str = Field(description="The transferFunction element, canonical XML.")


class DataFile(Node):
    """A data file the transfer functions read, ``nrp.data(name)``: CSV or NumPy ``.npy``."""

    name: str = Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$",
                      description="The name transfer functions read it by (unique).")
    src: str = Field(description="A .csv or .npy file in the spec folder.")


TransferFunction = Annotated[
    PythonTF | SignalTF | GaussianEncoder | DopamineRule | TwistDecoder | XmlTF,
    Field(discriminator="kind"),
]
