"""Connection rules and weight/delay distributions, as pure functions of a seeded generator.

bibikit draws the network itself (from ``bibikit.seeding.stream(seed, "brain.connectivity")``)
and hands every engine the same explicit synapse lists, so numpy and NEST simulate one network.
Rule names and parameters follow NEST's ``conn_spec``; the draw order is fixed, so the same
generator state gives the same network on every machine.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from bibikit.errors import UserError

RULES = (
    "all_to_all",
    "one_to_one",
    "fixed_indegree",
    "fixed_outdegree",
    "pairwise_bernoulli",
    "explicit",
)
DISTRIBUTIONS = {
    "uniform": ("low", "high"),
    "normal": ("mean", "std"),
    "normal_clipped": ("mean", "std", "low", "high"),
}


def connect(
    rule: str, n_pre: int, n_post: int, rng: np.random.Generator, **params: Any
) -> tuple[np.ndarray, np.ndarray]:
    """Draw the synapses of one projection.

    Args:
        rule: one of :data:`RULES` (NEST's names).
        n_pre: presynaptic population size.
        n_post: postsynaptic population size.
        rng: the generator all draws come from.
        **params: ``indegree`` / ``outdegree`` (fixed_*), ``p`` (pairwise_bernoulli), ``pre`` and
            ``post`` index lists (explicit), ``allow_autapses`` (default True; pass False only
            for a projection of a population onto itself), ``allow_multapses`` (default True).

    Returns:
        ``(pre, post)`` int64 index arrays, one element per synapse, ordered by post then draw.
    """
    autapses = bool(params.pop("allow_autapses", True))
    multapses = bool(params.pop("allow_multapses", True))
    if rule == "all_to_all":
        _no_more(rule, params)
        post, pre = np.divmod(np.arange(n_pre * n_post, dtype=np.int64), n_pre)
    elif rule == "one_to_one":
        _no_more(rule, params)
        if n_pre != n_post:
            raise UserError(f"one_to_one needs equal sizes, got {n_pre} and {n_post}")
        pre = post = np.arange(n_pre, dtype=np.int64)
    elif rule == "fixed_indegree":
        k = _count(rule, params, "indegree", n_pre, multapses)
        post = np.repeat(np.arange(n_post, dtype=np.int64), k)
        pre = _choose(rng, n_pre, post, k, autapses, multapses)
    elif rule == "fixed_outdegree":
        k = _count(rule, params, "outdegree", n_post, multapses)
        pre = np.repeat(np.arange(n_pre, dtype=np.int64), k)
        post = _choose(rng, n_post, pre, k, autapses, multapses)
        order = np.argsort(post, kind="stable")
        pre, post = pre[order], post[order]
    elif rule == "pairwise_bernoulli":
        p = float(_take(rule, params, "p"))
        _no_more(rule, params)
        if not 0.0 <= p <= 1.0:
            raise UserError(f"pairwise_bernoulli.p must be in [0, 1], got {p}")
        hit = rng.random((n_post, n_pre)) < p
        post, pre = np.nonzero(hit)
        pre, post = pre.astype(np.int64), post.astype(np.int64)
    elif rule == "explicit":
        pre = np.asarray(_take(rule, params, "pre"), dtype=np.int64).reshape(-1)
        post = np.asarray(_take(rule, params, "post"), dtype=np.int64).reshape(-1)
        _no_more(rule, params)
        if pre.shape != post.shape:
            raise UserError(
                f"explicit connections need as many pre as post indices, got "
                f"{pre.size} and {post.size}"
            )
        if pre.size and (pre.min() < 0 or pre.max() >= n_pre):
            raise UserError(f"explicit pre indices must be in [0, {n_pre - 1}]")
        if post.size and (post.min() < 0 or post.max() >= n_post):
            raise UserError(f"explicit post indices must be in [0, {n_post - 1}]")
    else:
        raise UserError(f"unknown connection rule '{rule}'", hint=f"valid: {', '.join(RULES)}")
    if not autapses and rule in ("all_to_all", "one_to_one", "pairwise_bernoulli"):
        keep = pre != post
        pre, post = pre[keep], post[keep]
    return pre, post


def draw(
    value: float | Mapping[str, Mapping[str, float]], n: int, rng: np.random.Generator
) -> np.ndarray:
    """``n`` values: a constant, or draws from ``{"uniform": {"low": 8, "high": 20}}``,
    ``{"normal": {"mean", "std"}}`` or ``{"normal_clipped": {"mean", "std", "low", "high"}}``
    (values outside [low, high] are redrawn, as NEST's ``redraw`` does)."""
    if isinstance(value, bool):
        raise UserError(f"expected a number or a distribution, got {value!r}")
    if isinstance(value, (int, float, np.integer, np.floating)):
        return np.full(n, float(value))
    if not isinstance(value, Mapping) or len(value) != 1:
        raise UserError(
            f"expected a number or one distribution, got {value!r}",
            hint=f"distributions: {', '.join(DISTRIBUTIONS)}",
        )
    ((kind, args),) = value.items()
    if kind not in DISTRIBUTIONS:
        raise UserError(f"unknown distribution '{kind}'", hint=f"valid: {', '.join(DISTRIBUTIONS)}")
    names = DISTRIBUTIONS[kind]
    if not isinstance(args, Mapping) or set(args) != set(names):
        raise UserError(f"{kind} needs exactly {', '.join(names)}, got {args!r}")
    a = {k: float(v) for k, v in args.items()}
    if kind == "uniform":
        if a["high"] < a["low"]:
            raise UserError(f"uniform needs low <= high, got {a['low']} > {a['high']}")
        return rng.uniform(a["low"], a["high"], n)
    if a["std"] < 0:
        raise UserError(f"{kind}.std must be >= 0, got {a['std']}")
    out = rng.normal(a["mean"], a["std"], n)
    if kind == "normal_clipped":
        if not a["low"] < a["high"]:
            raise UserError(f"normal_clipped needs low < high, got {a['low']} >= {a['high']}")
        bad = (out < a["low"]) | (out > a["high"])
        for _ in range(1000):
            if not bad.any():
                break
            out[bad] = rng.normal(a["mean"], a["std"], int(bad.sum()))
            bad = (out < a["low"]) | (out > a["high"])
        else:
            raise UserError(f"normal_clipped: [{a['low']}, {a['high']}] is too far from the mean")
    return out


def _choose(
    rng: np.random.Generator, n: int, fixed: np.ndarray, k: int, autapses: bool, multapses: bool
) -> np.ndarray:
    """k partners in [0, n) for each element of ``fixed`` (grouped by k), without self-links
    when autapses are off and without repeats when multapses are off."""
    groups = fixed.size // k if k else 0
    if multapses:
        out = rng.integers(0, n, fixed.size, dtype=np.int64)
        if not autapses:
            bad = out == fixed
            while bad.any():
                out[bad] = rng.integers(0, n, int(bad.sum()), dtype=np.int64)
                bad = out == fixed
        return out
    out = np.empty(fixed.size, dtype=np.int64)
    for g in range(groups):
        me = fixed[g * k]
        pool = np.arange(n, dtype=np.int64) if autapses else np.delete(np.arange(n), me)
        if pool.size < k:
            raise UserError(f"cannot draw {k} distinct partners from {pool.size} neurons")
        out[g * k : (g + 1) * k] = rng.choice(pool, k, replace=False)
    return out


def _count(rule: str, params: dict[str, Any], key: str, n: int, multapses: bool) -> int:
    k = _take(rule, params, key)
    _no_more(rule, params)
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 0:
        raise UserError(f"{rule}.{key} must be a non-negative integer, got {k!r}")
    if not multapses and k > n:
        raise UserError(f"{rule}.{key} = {k} exceeds the {n} available neurons")
    return int(k)


def _take(rule: str, params: dict[str, Any], key: str) -> Any:
    if key not in params:
        raise UserError(f"connection rule {rule} needs '{key}'")
    return params.pop(key)


def _no_more(rule: str, params: dict[str, Any]) -> None:
    if params:
        raise UserError(f"unexpected parameter(s) for {rule}: {', '.join(sorted(params))}")
