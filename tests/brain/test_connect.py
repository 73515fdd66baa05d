"""Connection rules and distributions: shapes, constraints, determinism, errors."""

from __future__ import annotations

import numpy as np
import pytest

from bibikit.brain.connect import connect, draw
from bibikit.errors import UserError
from bibikit.seeding import stream


def rng():
    return stream(5, "brain.connectivity")


def test_all_to_all_and_one_to_one():
    pre, post = connect("all_to_all", 3, 2, rng())
    assert sorted(zip(pre.tolist(), post.tolist(), strict=True)) == [
        (a, b) for a in range(3) for b in range(2)
    ]
    pre, post = connect("all_to_all", 3, 3, rng(), allow_autapses=False)
    assert pre.size == 6 and not np.any(pre == post)
    pre, post = connect("one_to_one", 4, 4, rng())
    np.testing.assert_array_equal(pre, post)
    with pytest.raises(UserError, match="equal sizes"):
        connect("one_to_one", 3, 4, rng())


@pytest.mark.parametrize("multapses", [True, False])
def test_fixed_indegree_and_outdegree(multapses):
    pre, post = connect(
        "fixed_indegree", 50, 40, rng(), indegree=7, allow_autapses=False, allow_multapses=multapses
    )
    np.testing.assert_array_equal(np.bincount(post, minlength=40), 7)
    assert not np.any(pre == post)
    if not multapses:
        assert len(set(zip(pre.tolist(), post.tolist(), strict=True))) == pre.size
    pre, post = connect("fixed_outdegree", 30, 60, rng(), outdegree=5, allow_multapses=multapses)
    np.testing.assert_array_equal(np.bincount(pre, minlength=30), 5)
    assert np.all(np.diff(post) >= 0)


def test_pairwise_bernoulli_hits_about_p():
    pre, post = connect("pairwise_bernoulli", 200, 200, rng(), p=0.1)
    assert 0.09 < pre.size / 40_000 < 0.11


def test_same_generator_state_gives_the_same_network():
    a = connect("fixed_indegree", 100, 100, rng(), indegree=10)
    b = connect("fixed_indegree", 100, 100, rng(), indegree=10)
    c = connect("fixed_indegree", 100, 100, stream(6, "brain.connectivity"), indegree=10)
    np.testing.assert_array_equal(a[0], b[0])
    assert not np.array_equal(a[0], c[0])


def test_explicit_lists_are_checked():
    pre, post = connect("explicit", 3, 3, rng(), pre=[0, 2], post=[1, 1])
    np.testing.assert_array_equal(pre, [0, 2])
    with pytest.raises(UserError, match="pre indices must be in"):
        connect("explicit", 3, 3, rng(), pre=[5], post=[1])


def test_bad_rules_and_parameters():
    with pytest.raises(UserError, match="unknown connection rule") as error:
        connect("fixed_in_degree", 3, 3, rng())
    assert "fixed_indegree" in error.value.hint
    with pytest.raises(UserError, match="needs 'indegree'"):
        connect("fixed_indegree", 3, 3, rng())
    with pytest.raises(UserError, match="unexpected parameter"):
        connect("all_to_all", 3, 3, rng(), p=0.5)


def test_draws():
    np.testing.assert_array_equal(draw(2.5, 3, rng()), [2.5, 2.5, 2.5])
    u = draw({"uniform": {"low": 8, "high": 20}}, 1000, rng())
    assert u.min() >= 8 and u.max() <= 20 and 13 < u.mean() < 15
    n = draw({"normal": {"mean": 1.0, "std": 0.5}}, 5000, rng())
    assert abs(n.mean() - 1.0) < 0.05 and abs(n.std() - 0.5) < 0.05
    c = draw({"normal_clipped": {"mean": 0.0, "std": 1.0, "low": -0.5, "high": 2.0}}, 2000, rng())
    assert c.min() >= -0.5 and c.max() <= 2.0
    with pytest.raises(UserError, match="unknown distribution"):
        draw({"gamma": {"k": 1}}, 3, rng())
    with pytest.raises(UserError, match="needs exactly low, high"):
        draw({"uniform": {"low": 1}}, 3, rng())
