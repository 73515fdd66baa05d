"""The brain part of the model: the NRP brain script's selectors and the declarative brain
(populations, volume transmitters, projections with their connectors, weights and delays)."""

import re
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    Discriminator,
    Field,
    Tag,
    WithJsonSchema,
    model_serializer,
    model_validator,
)

from bibikit.spec.nodes import Node, NonNegative, Positive


class RangeSelector(Node):
    """NRP ``Range`` population: neurons ``from`` to ``to`` (exclusive) of the circuit."""

    type: Literal["range"]
    population: str = Field(description="Name of the view.")
    from_: int = Field(alias="from", ge=0, description="First index.")
    to: int = Field(ge=0, description="End index (exclusive).")
    step: int | None = Field(None, gt=0, description="Stride [1].")

    def indices(self) -> list[int]:
        """The circuit indices selected."""
        return list(range(self.from_, self.to, self.step or 1))


class ListSelector(Node):
    """NRP ``List`` population: explicit circuit indices."""

    type: Literal["list"]
    population: str
    elements: list[Annotated[int, Field(ge=0)]] = Field(min_length=1)

    def indices(self) -> list[int]:
        """The circuit indices selected."""
        return list(self.elements)


class CountSelector(Node):
    """NRP ``Population`` selector: a named population of ``count`` neurons."""

    type: Literal["population"]
    population: str
    count: int = Field(gt=0)


PopulationSelector = Annotated[
    RangeSelector | ListSelector | CountSelector, Field(discriminator="type")
]


class BrainModel(Node):
    """NRP ``brainModel``: a brain script and named views (selectors) of its circuit."""

    model: str | None = Field(None, description="NRP custom brain name.")
    file: str | None = Field(None, description="NRP brain script (PyNN .py; not run: warning).")
    populations: list[PopulationSelector] = Field([])


class Population(Node):
    """A population of identical neurons."""

    name: str
    model: str = Field(description="NEST neuron model, e.g. iaf_psc_alpha, parrot_neuron.")
    size: int = Field(gt=0, description="Number of neurons.")
    params: dict[str, float] = Field({}, description="NEST parameters.")


class VolumeTransmitter(Node):
    """Collects the spikes of a population as a dopamine signal."""

    name: str
    source: str = Field(description="Population whose spikes are the dopamine signal.")
    deliver_interval: int = Field(
        1, ge=1, description="Hand the dopamine to the synapses every this many min-delay "
        "intervals (NEST's deliver_interval) [1].")


SELECTION_PATTERN = r"^\s*[A-Za-z_][\w.-]*\s*(\[[^\]]*\])?\s*$"
"""A population (or view) name with an optional ``[...]`` selector: the one pattern the
parser and the JSON Schema use."""
_SELECTION = re.compile(SELECTION_PATTERN)


class NeuronRef(Node):
    """A population name, optionally with a selector: ``motor``, ``sensors[0:6]``, ``s[1,3]``.

    Written as one string in both spellings; ``start:stop[:step]`` is a Python slice,
    ``i,j,...`` a list of indices.
    """

    population: str
    start: int | None = None
    stop: int | None = None
    step: int | None = None
    indices: list[int] | None = None

    @model_validator(mode="before")
    @classmethod
    def _parse(cls, value: Any) -> Any:
        if not isinstance(value, str):
            return value
        match = _SELECTION.match(value)
        if not match:
            raise ValueError(f"'{value}' is not a population name with an optional [selector]")
        name, _, bracketed = value.strip().partition("[")
        out: dict[str, Any] = {"population": name.strip()}
        selector = bracketed[:-1] if bracketed else None  # the pattern ends it with "]"
        if selector is None:
            return out
        try:
            if ":" in selector:
                parts = [p.strip() for p in selector.split(":")]
                if len(parts) > 3:
                    raise ValueError
                numbers = [int(p) if p else None for p in parts] + [None] * (3 - len(parts))
                out.update(start=numbers[0], stop=numbers[1], step=numbers[2])
            else:
                out["indices"] = [int(p) for p in selector.split(",")]
        except ValueError:
            raise ValueError(
                f"'{value}': the selector must be [start:stop], [start:stop:step] or [i,j,...]"
            ) from None
        return out

    @model_serializer
    def _text(self) -> str:
        return self.text()

    def text(self) -> str:
        """The string spelling."""
        if self.indices is not None:
            return f"{self.population}[{','.join(str(i) for i in self.indices)}]"
        if self.start is None and self.stop is None and self.step is None:
            return self.population
        parts = ["" if v is None else str(v) for v in (self.start, self.stop)]
        if self.step is not None:
            parts.append(str(self.step))
        return f"{self.population}[{':'.join(parts)}]"

    def select(self, size: int) -> list[int]:
        """The neuron indices selected from a population of ``size`` neurons."""
        if self.indices is not None:
            return list(self.indices)
        return list(range(size))[slice(self.start, self.stop, self.step)]


NeuronRefField = Annotated[
    NeuronRef,
    WithJsonSchema(
        {
            "type": "string",
            "pattern": SELECTION_PATTERN,
            "description": "Population name with an optional [start:stop:step] or [i,j] selector.",
        }
    ),
]


class Bounds(Node):
    """Uniform distribution bounds."""

    low: float
    high: float


class Gauss(Node):
    """Normal distribution parameters."""

    mean: float
    std: NonNegative


class ClippedGauss(Node):
    """Normal distribution redrawn until inside [low, high]."""

    mean: float
    std: NonNegative
    low: float
    high: float


class Uniform(Node):
    """``{uniform: {low, high}}``."""

    uniform: Bounds


class Normal(Node):
    """``{normal: {mean, std}}``."""

    normal: Gauss


class NormalClipped(Node):
    """``{normal_clipped: {mean, std, low, high}}``."""

    normal_clipped: ClippedGauss


class WeightsRef(Node):
    """Weights saved by ``bibikit weights`` (a JSON file of ``{projection: [w, ...]}``)."""

    src: str = Field(description="JSON file inside the spec folder.")
    key: str | None = Field(None, description="Entry of the file [the projection's name].")


class FromFile(Node):
    """``{from_file: {src, key}}``: one value per synapse, in connection order."""

    from_file: WeightsRef


def _value_kind(value: Any) -> str:
    if isinstance(value, dict):
        for key in ("uniform", "normal", "normal_clipped", "from_file"):
            if key in value:
                return key
        return "uniform"
    if isinstance(value, BaseModel):
        return next(iter(type(value).model_fields))
    return "number"


Value = Annotated[
    Annotated[float, Tag("number")]
    | Annotated[Uniform, Tag("uniform")]
    | Annotated[Normal, Tag("normal")]
    | Annotated[NormalClipped, Tag("normal_clipped")],
    Discriminator(_value_kind),
]
WeightValue = Annotated[
    Annotated[float, Tag("number")]
    | Annotated[Uniform, Tag("uniform")]
    | Annotated[Normal, Tag("normal")]
    | Annotated[NormalClipped, Tag("normal_clipped")]
    | Annotated[FromFile, Tag("from_file")],
    Discriminator(_value_kind),
]


class ConnectorBase(Node):
    """Options every connection rule takes (NEST names)."""

    allow_autapses: bool = Field(True, description="Allow self-connections [true].")
    allow_multapses: bool = Field(True, description="Allow repeated pairs [true].")


class AllToAll(ConnectorBase):
    """Every source neuron to every target neuron."""

    rule: Literal["all_to_all"]


class OneToOne(ConnectorBase):
    """Source i to target i (equal sizes)."""

    rule: Literal["one_to_one"]


class FixedIndegree(ConnectorBase):
    """Each target draws ``indegree`` sources."""

    rule: Literal["fixed_indegree"]
    indegree: int = Field(gt=0)


class FixedOutdegree(ConnectorBase):
    """Each source draws ``outdegree`` targets."""

    rule: Literal["fixed_outdegree"]
    outdegree: int = Field(gt=0)


class PairwiseBernoulli(ConnectorBase):
    """Each pair is connected with probability ``p``."""

    rule: Literal["pairwise_bernoulli"]
    p: float = Field(ge=0, le=1)


class Pair(Node):
    """One explicit synapse: indices within the source and target selections."""

    pre: int = Field(ge=0)
    post: int = Field(ge=0)


class Explicit(ConnectorBase):
    """The listed pairs."""

    rule: Literal["explicit"]
    pairs: list[Pair] = Field(min_length=1)


Connector = Annotated[
    AllToAll | OneToOne | FixedIndegree | FixedOutdegree | PairwiseBernoulli | Explicit,
    Field(discriminator="rule"),
]


class Synapse(Node):
    """The synapse model of a projection."""

    model: str = Field("static_synapse", description="NEST synapse model [static_synapse].")
    params: dict[str, float] = Field({}, description="NEST parameters.")
    volume_transmitter: str | None = Field(
        None, description="Volume transmitter (required for stdp_dopamine_synapse)."
    )


class Projection(Node):
    """Synapses from a source selection to a target selection."""

    name: str
    source: NeuronRefField
    target: NeuronRefField
    connector: Connector = Field(default_factory=lambda: AllToAll(rule="all_to_all"))
    synapse: Synapse = Field(default_factory=Synapse)
    weight: WeightValue = Field(
        1.0, description="Initial weight (pA or nS): a number, a distribution or saved weights."
    )
    delay: Value = Field(1.0, description="Delay (ms), number or distribution [1.0].")
    receptor_type: int = Field(0, ge=0, description="NEST receptor port [0].")


class Brain(Node):
    """The declarative brain (bibikit extension): populations, dopamine, projections."""

    resolution: Positive = Field(0.1, description="Integration step (ms) [0.1].")
    populations: list[Population] = Field([])
    volume_transmitters: list[VolumeTransmitter] = Field([])
    projections: list[Projection] = Field([])
