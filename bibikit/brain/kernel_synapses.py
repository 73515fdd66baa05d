"""The synapse side of the kernel: NEST's plastic synapses and their postsynaptic archive.

``stdp_synapse`` and ``stdp_dopamine_synapse`` update in NEST's event-driven way (Morrison et
al. 2008; Potjans et al. 2010) at presynaptic spikes and volume-transmitter deliveries;
``tsodyks_synapse`` (short-term depression and facilitation) computes the weight each spike
carries. Every function takes single records (passed by reference: a synapse, its plastic
state, its parameters, the target's archive) and one neuron's history row, not the whole
network: a call with every array of the network costs more than the update it makes.
"""

from __future__ import annotations

import math
from enum import IntEnum

from bibikit.brain.kernel_base import inline, jit, ms, remembered_exp, remembered_expm1

# -- the post-spike archive of STDP targets -------------------------------------------------


@jit
def _slot(archive, q, cap):  # type: ignore[no-untyped-def]
    """Where the q-th oldest history entry of an archive is stored in its ring."""
    idx = archive.end - archive.count + q
    return idx + cap if idx < 0 else idx


@jit
def archive_spike(archive, history, stamp, mult, tics):  # type: ignore[no-untyped-def]
    """Record a post spike for STDP: update the K- trace and append to the history ring."""
    t_ms = ms(stamp, tics)
    for _ in range(mult):
        archive.K_minus = (
            archive.K_minus * math.exp((archive.last_spike - t_ms) * archive.tau_minus_inv) + 1.0
        )
        archive.last_spike = t_ms
    cap = history.shape[0]
    entry = history[archive.end]
    entry.stamp = stamp
    entry.K_minus = archive.K_minus
    entry.mult = mult
    archive.end = archive.end + 1 if archive.end + 1 < cap else 0
    if archive.count < cap:
        archive.count += 1


@jit
def _window_start(archive, history, after):  # type: ignore[no-untyped-def]
    """The rank (0 = oldest) of the first history entry later than step ``after``, found
    from the newest end because the windows asked for are short."""
    cap = history.shape[0]
    q = archive.count
    while q > 0 and history[_slot(archive, q - 1, cap)].stamp > after:
        q -= 1
    return q


@jit
def _k_minus(archive, history, before, t_ms, tics):  # type: ignore[no-untyped-def]
    """The K- trace at ``t_ms`` from the last post spike strictly before step ``before``."""
    cap = history.shape[0]
    for q in range(archive.count - 1, -1, -1):
        entry = history[_slot(archive, q, cap)]
        if entry.stamp < before:
            return entry.K_minus * math.exp(
                (ms(entry.stamp, tics) - t_ms) * archive.tau_minus_inv
            )
    return 0.0


# -- stdp_dopamine_synapse --------------------------------------------------------------------


class Site(IntEnum):
    """Call sites of the remembered exponentials of stdp_dopamine_synapse (``Network.memo``);
    :func:`_process_dopa` uses ``PROCESS`` sites from a base, one base per caller."""

    FACILITATE = 0  # K+ at a post spike
    SEND_K_PLUS = 1
    DELIVER_K_PLUS = 2
    DELIVER_N = 3
    AT_POST_SPIKE = 4  # base of _process_dopa up to a post spike
    TO_END = AT_POST_SPIKE + 15  # base of _process_dopa up to the update time
    COUNT = TO_END + 15


@jit
def _da_weight(synapse, c0, n0, minus_dt, p, memo, site):  # type: ignore[no-untyped-def]
    """Integrate dw/dt = c (n - b) exactly over ``-minus_dt`` ms, then clip to [Wmin, Wmax]
    (memo sites ``site`` and ``site + 1``)."""
    w = synapse.weight - c0 * (
        n0 / p.taus * remembered_expm1(memo, site, p.taus * minus_dt)
        - p.b * p.tau_c * remembered_expm1(memo, site + 1, minus_dt / p.tau_c)
    )
    if w < p.Wmin:
        w = p.Wmin
    if w > p.Wmax:
        w = p.Wmax
    synapse.weight = w


@inline
def _process_dopa(  # type: ignore[no-untyped-def]
    synapse, state, p, dopa, n_dopa, t0, t1_step, t1, memo, base
):
    """Advance a synapse's weight, eligibility c and dopamine n from t0 to t1 (ms), piecewise
    between the dopamine spikes ``dopa[:n_dopa]`` of its volume transmitter (NEST's
    process_dopa_spikes_); memo sites ``base`` to ``base + 14``."""
    idx = state.dopa_index
    if n_dopa > idx + 1 and dopa[idx + 1].stamp <= t1_step:
        n0 = state.n * remembered_exp(memo, base, (dopa[idx].t - t0) / p.tau_n)
        _da_weight(synapse, state.c, n0, t0 - dopa[idx + 1].t, p, memo, base + 1)
        minus = dopa[idx].t - dopa[idx + 1].t
        idx += 1
        decay = remembered_exp(memo, base + 3, minus / p.tau_n)
        state.n = state.n * decay + dopa[idx].mult / p.tau_n
        while n_dopa > idx + 1 and dopa[idx + 1].stamp <= t1_step:
            cd = state.c * remembered_exp(memo, base + 4, (t0 - dopa[idx].t) / p.tau_c)
            _da_weight(synapse, cd, state.n, dopa[idx].t - dopa[idx + 1].t, p, memo, base + 5)
            minus = dopa[idx].t - dopa[idx + 1].t
            idx += 1
            decay = remembered_exp(memo, base + 7, minus / p.tau_n)
            state.n = state.n * decay + dopa[idx].mult / p.tau_n
        cd = state.c * remembered_exp(memo, base + 8, (t0 - dopa[idx].t) / p.tau_c)
        _da_weight(synapse, cd, state.n, dopa[idx].t - t1, p, memo, base + 9)
    else:
        n0 = state.n * remembered_exp(memo, base + 11, (dopa[idx].t - t0) / p.tau_n)
        _da_weight(synapse, state.c, n0, t0 - t1, p, memo, base + 12)
    state.c = state.c * remembered_exp(memo, base + 14, (t0 - t1) / p.tau_c)
    state.dopa_index = idx


@inline
def da_update(  # type: ignore[no-untyped-def]
    synapse, state, p, archive, history, dopa, n_dopa, t_end, is_send, tics, memo
):
    """A stdp_dopamine_synapse at a presynaptic spike (``is_send``) or at a volume-transmitter
    delivery, at step ``t_end``: NEST's send() / trigger_update_weight(). ``archive`` and
    ``history`` are the target's, ``dopa[:n_dopa]`` its transmitter's dopamine spikes."""
    d = synapse.delay
    dms = ms(d, tics)
    t_end_ms = ms(t_end, tics)
    t_last = state.t_last
    hi = t_end - d
    cap = history.shape[0]
    t0 = t_last
    for q in range(_window_start(archive, history, state.t_last_step - d), archive.count):
        entry = history[_slot(archive, q, cap)]
        if entry.stamp > hi:
            break
        t1 = ms(entry.stamp, tics) + dms
        for _ in range(entry.mult):
            _process_dopa(
                synapse, state, p, dopa, n_dopa, t0, entry.stamp + d, t1, memo, Site.AT_POST_SPIKE
            )
            t0 = t1
            decay = remembered_exp(memo, Site.FACILITATE, (t_last - t0) / p.tau_plus)
            k_plus = state.K_plus * decay
            state.c += p.A_plus * k_plus
    _process_dopa(synapse, state, p, dopa, n_dopa, t0, t_end, t_end_ms, memo, Site.TO_END)
    if is_send:
        state.c -= p.A_minus * _k_minus(archive, history, hi, t_end_ms - dms, tics)
        decay = remembered_exp(memo, Site.SEND_K_PLUS, (t_last - t_end_ms) / p.tau_plus)
        state.K_plus = state.K_plus * decay + 1.0
    else:
        t_dopa = dopa[state.dopa_index].t
        state.n = state.n * remembered_exp(memo, Site.DELIVER_N, (t_dopa - t_end_ms) / p.tau_n)
        state.K_plus = state.K_plus * remembered_exp(
            memo, Site.DELIVER_K_PLUS, (t_last - t_end_ms) / p.tau_plus
        )
        state.dopa_index = 0
    state.t_last = t_end_ms
    state.t_last_step = t_end


# -- stdp_synapse -----------------------------------------------------------------------------


@jit
def _power(x, mu):  # type: ignore[no-untyped-def]
    """x ** mu, skipping pow() for the common exponents 1 and 0 (same result, exactly)."""
    if mu == 1.0:
        return x
    if mu == 0.0:
        return 1.0
    return x**mu


@jit
def stdp_facilitate(  # type: ignore[no-untyped-def]
    synapse, state, p, archive, history, upto, tics
):
    """Potentiate an stdp_synapse for the post spikes reaching it in (facilitated, upto]
    (steps); ``archive`` and ``history`` are its target's.

    NEST does this lazily at the next presynaptic spike; doing it earlier (when the post
    neuron's bounded history is full) with the same trace values and in the same order gives
    the same numbers. The running weight (``PLASTIC.c``) becomes the visible weight at the next
    presynaptic spike, when NEST would update it."""
    d = synapse.delay
    dms = ms(d, tics)
    cap = history.shape[0]
    for q in range(_window_start(archive, history, state.facilitated - d), archive.count):
        entry = history[_slot(archive, q, cap)]
        if entry.stamp + d > upto:
            break
        minus_dt = state.t_last - (ms(entry.stamp, tics) + dms)
        for _ in range(entry.mult):
            k = state.K_plus * math.exp(minus_dt / p.tau_plus)
            norm = state.c / p.Wmax + p.lambda_ * _power(1.0 - state.c / p.Wmax, p.mu_plus) * k
            state.c = norm * p.Wmax if norm < 1.0 else p.Wmax
    state.facilitated = upto


@jit
def stdp_send(synapse, state, p, archive, history, t_s, tics):  # type: ignore[no-untyped-def]
    """An stdp_synapse at a presynaptic spike with stamp ``t_s``: potentiate, depress, update
    the presynaptic trace (NEST's all-to-all stdp_synapse::send)."""
    stdp_facilitate(synapse, state, p, archive, history, t_s, tics)
    d = synapse.delay
    ts_ms = ms(t_s, tics)
    k_minus = _k_minus(archive, history, t_s - d, ts_ms - ms(d, tics), tics)
    norm = state.c / p.Wmax - p.alpha * p.lambda_ * _power(state.c / p.Wmax, p.mu_minus) * k_minus
    state.c = norm * p.Wmax if norm > 0.0 else 0.0
    synapse.weight = state.c
    state.K_plus = state.K_plus * math.exp((state.t_last - ts_ms) / p.tau_plus) + 1.0
    state.t_last = ts_ms


# -- tsodyks_synapse --------------------------------------------------------------------------


@jit
def tsodyks_send(state, p, t_spike):  # type: ignore[no-untyped-def]
    """A tsodyks_synapse at a presynaptic spike at ``t_spike`` (ms): propagate its resources
    (x recovered, y active, u release probability) from the last spike, release, and return
    the fraction of the weight this spike carries (NEST's tsodyks_synapse::send, in its
    order; NEST uses the C library's expm1 here)."""
    h = t_spike - state.t_last
    p_uu = 0.0 if p.tau_fac == 0.0 else math.exp(-h / p.tau_fac)
    p_yy = math.exp(-h / p.tau_psc)
    p_zz = math.expm1(-h / p.tau_rec)
    p_xy = (p_zz * p.tau_rec - (p_yy - 1.0) * p.tau_psc) / (p.tau_psc - p.tau_rec)
    z = 1.0 - state.x - state.y
    state.u *= p_uu
    state.x += p_xy * state.y - p_zz * z
    state.y *= p_yy
    state.u += p.U * (1.0 - state.u)
    released = state.u * state.x
    state.x -= released
    state.y += released
    state.t_last = t_spike
    return released
