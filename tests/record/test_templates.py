"""The fast encoders give exactly the generic encoder's bytes, and refuse what it refuses."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from bibikit.msgs import to_dict
from bibikit.msgs.geometry import Quaternion, Twist, Vector3
from bibikit.msgs.sensor import Imu
from bibikit.msgs.std import Header
from bibikit.record.encoding import encode
from bibikit.record.schemas import spikes_payload
from bibikit.record.templates import MessageTemplate, encode_spikes

SPECIAL = [0.0, -0.0, 1e-05, -1e-05, 1e16, 1e-320, 5e-324, 1.7976931348623157e308, 0.1, 1.0,
           -2.5e-7, 123456789.123, 3.0]
FLOATS = st.one_of(st.sampled_from(SPECIAL), st.floats(allow_nan=False, allow_infinity=False))
# what a transfer function might leave in a field: floats, ints, bools, numpy scalars
LOOSE = st.one_of(
    FLOATS, st.integers(-10**20, 10**20), st.booleans(), FLOATS.map(np.float64),
    st.integers(-1000, 1000).map(np.int64),
)
TEXT = st.text(max_size=12)


def vector(values) -> st.SearchStrategy[Vector3]:
    return st.builds(Vector3, values, values, values)


def imus(values) -> st.SearchStrategy[Imu]:
    return st.builds(
        Imu, st.builds(Header, values, TEXT), st.builds(Quaternion, values, values, values, values),
        vector(values), vector(values), values, values, values,
    )


@settings(max_examples=400, deadline=None)
@given(imus(FLOATS))
def test_imu_template_matches_generic_encoder(imu: Imu) -> None:
    assert MessageTemplate(Imu).encode(imu) == encode(to_dict(imu))


@settings(max_examples=300, deadline=None)
@given(imus(LOOSE), st.builds(Twist, vector(LOOSE), vector(LOOSE)))
def test_loose_values_take_the_generic_path_and_give_its_bytes(imu: Imu, twist: Twist) -> None:
    assert MessageTemplate(Imu).encode(imu) == encode(to_dict(imu))
    assert MessageTemplate(Twist).encode(twist) == encode(to_dict(twist))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_values_are_refused_as_before(bad: float) -> None:
    twist = Twist(linear=Vector3(x=bad))
    with pytest.raises(ValueError):
        encode(to_dict(twist))
    with pytest.raises(ValueError):
        MessageTemplate(Twist).encode(twist)


def test_replaced_sub_message_takes_the_generic_path() -> None:
    twist = Twist()
    twist.linear = {"x": 1.0}  # a TF may assign anything
    assert MessageTemplate(Twist).encode(twist) == encode(to_dict(twist))


@settings(max_examples=300, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 500), st.integers(1, 10**10)), max_size=40),
    st.one_of(st.sampled_from([0.1, 0.01, 1.0, 0.25, 0.3, 1e-05, 0.05, 0.125]),
              st.floats(1e-4, 10.0)),
)
def test_spikes_match_generic_encoder(spikes, resolution_ms) -> None:
    neurons = np.array([n for n, _ in spikes], np.int64)
    steps = np.array([s for _, s in spikes], np.int64)
    fast = encode_spikes(neurons, steps, resolution_ms)
    assert fast == encode(spikes_payload(neurons, steps, resolution_ms))
