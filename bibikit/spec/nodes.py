"""The base of every spec node and the value types the model shares."""

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

MAX_SEED = 2**32 - 1


class Node(BaseModel):
    """Base of every spec node: unknown keys are errors, fields are set by name or alias,
    numbers are finite (``.nan`` or ``.inf`` in a spec is an error, not a silent NaN run)."""

    model_config = ConfigDict(
        extra="forbid", populate_by_name=True, validate_default=False, defer_build=True,
        allow_inf_nan=False,
    )


Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
Vector3 = tuple[float, float, float]
