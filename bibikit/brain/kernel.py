"""The built-in engine's time-stepping kernel, written once for two executors.

This module is plain Python over numpy arrays: interpreted, it is the reference path. Loaded a
second time by :mod:`bibikit.brain.fast` with numba's ``njit`` injected as ``_JIT_DECORATOR``,
the same source becomes the compiled fast path, so the two cannot drift apart (tests check that
they give identical results).

The order of operations is NEST 3.10's, because that is what makes the engines agree:
neurons are updated step by step (``iaf_psc_alpha``: propagate V with the old currents, then
the currents, then add the spikes arriving in this step, then threshold, then read the
injected current for the next step); a spike emitted during step s has the stamp s + 1 (it is
reported at (s + 1)·h) and is read by its target in step stamp + delay - 1. Spikes are handed
to synapses at the start of the next min-delay interval ("slice"), after the volume
transmitters delivered the slice's dopamine at its end, exactly as NEST does; a spike of
multiplicity m is delivered as m single spikes (NEST unrolls multiplicities); plastic
synapses update in NEST's event-driven way (Morrison et al. 2008; Potjans et al. 2010).
Times in ms are computed as NEST computes them (tics · ms per tic).
"""

from __future__ import annotations

import math

import numpy as np

_jit = globals().get("_JIT_DECORATOR")


def _compiled(function):  # type: ignore[no-untyped-def]
    """Compile ``function`` when loaded as the fast path; leave it as is otherwise."""
    return _jit(function) if _jit is not None else function


DOUBLE_EPSILON = 2.220446049250313e-16
"""The spacing of doubles at 1.0 (C's DBL_EPSILON)."""
LN2 = math.log(2.0)


@_compiled
def nest_expm1(x):  # type: ignore[no-untyped-def]
    """e**x - 1 exactly as NEST 3.10 computes it: its PyPI build lacks HAVE_EXPM1, so NEST's
    ``numerics::expm1`` is the fallback, not the C library's expm1 (they differ in the last bit
    for some x, enough to tell the engines apart after a few hundred weight updates).

    The fallback sums the Taylor series x + x²/2! + x³/3! + ... term by term until a term no
    longer changes the sum (relative to double precision), and is exp(x) - 1 for |x| > ln 2."""
    if x == 0.0:
        return 0.0
    if abs(x) > LN2:
        return math.exp(x) - 1.0
    total = x
    term = x * x / 2.0
    k = 2
    while abs(term) > abs(total) * DOUBLE_EPSILON:
        total += term
        k += 1
        term *= x / k
    return total


@_compiled
def _archive(i, stamp, mult, tps, kminus, last_spk, tmi, hist_t, hist_k, hist_c, hist_n, hist_end):  # type: ignore[no-untyped-def]
    """Record a post spike for STDP: update the K- trace and append to the history ring."""
    t_ms = (stamp * tps) * 0.001
    for _ in range(mult):
        kminus[i] = kminus[i] * math.exp((last_spk[i] - t_ms) * tmi[i]) + 1.0
        last_spk[i] = t_ms
    cap = hist_t.shape[1]
    pos = hist_end[i]
    hist_t[i, pos] = stamp
    hist_k[i, pos] = kminus[i]
    hist_c[i, pos] = mult
    hist_end[i] = pos + 1 if pos + 1 < cap else 0
    if hist_n[i] < cap:
        hist_n[i] += 1


@_compiled
def _power(x, mu):  # type: ignore[no-untyped-def]
    """x ** mu, skipping pow() for the common exponents 1 and 0 (same result, exactly)."""
    if mu == 1.0:
        return x
    if mu == 0.0:
        return 1.0
    return x**mu


@_compiled
def _ring_index(i, q, hist_n, hist_end, cap):  # type: ignore[no-untyped-def]
    """Where the q-th oldest history entry of neuron i is stored."""
    idx = hist_end[i] - hist_n[i] + q
    return idx + cap if idx < 0 else idx


@_compiled
def _window_start(i, after, hist_t, hist_n, hist_end):  # type: ignore[no-untyped-def]
    """The rank (0 = oldest) of neuron i's first history entry later than step ``after``,
    found from the newest end because the windows asked for are short."""
    cap = hist_t.shape[1]
    q = hist_n[i]
    while q > 0 and hist_t[i, _ring_index(i, q - 1, hist_n, hist_end, cap)] > after:
        q -= 1
    return q


@_compiled
def _k_value(i, before, t_ms, tps, tmi, hist_t, hist_k, hist_n, hist_end):  # type: ignore[no-untyped-def]
    """The K- trace of neuron i at ``t_ms`` from its last spike strictly before step ``before``."""
    cap = hist_t.shape[1]
    for q in range(hist_n[i] - 1, -1, -1):
        idx = _ring_index(i, q, hist_n, hist_end, cap)
        if hist_t[i, idx] < before:
            return hist_k[i, idx] * math.exp(((hist_t[i, idx] * tps) * 0.001 - t_ms) * tmi[i])
    return 0.0


@_compiled
def _da_weight(j, c0, n0, minus_dt, spar, r, c_w):  # type: ignore[no-untyped-def]
    """Integrate dw/dt = c (n - b) exactly over ``-minus_dt`` ms, then clip to [Wmin, Wmax]."""
    tau_c, tau_n, b = spar[r, 3], spar[r, 4], spar[r, 5]
    taus = (tau_c + tau_n) / (tau_c * tau_n)
    w = c_w[j] - c0 * (
        n0 / taus * nest_expm1(taus * minus_dt) - b * tau_c * nest_expm1(minus_dt / tau_c)
    )
    if w < spar[r, 6]:
        w = spar[r, 6]
    if w > spar[r, 7]:
        w = spar[r, 7]
    c_w[j] = w


@_compiled
def _process_dopa(
    j, v, t0, t1_step, t1, spar, r, c_w, cel, nda, didx, dopa_s, dopa_t, dopa_m, dopa_n
):  # type: ignore[no-untyped-def]
    """Advance synapse j's weight, eligibility c and dopamine n from t0 to t1 (ms), piecewise
    between the dopamine spikes of volume transmitter v (NEST's process_dopa_spikes_)."""
    tau_c, tau_n = spar[r, 3], spar[r, 4]
    idx = didx[j]
    if dopa_n[v] > idx + 1 and dopa_s[v, idx + 1] <= t1_step:
        n0 = nda[j] * math.exp((dopa_t[v, idx] - t0) / tau_n)
        _da_weight(j, cel[j], n0, t0 - dopa_t[v, idx + 1], spar, r, c_w)
        minus = dopa_t[v, idx] - dopa_t[v, idx + 1]
        idx += 1
        nda[j] = nda[j] * math.exp(minus / tau_n) + dopa_m[v, idx] / tau_n
        while dopa_n[v] > idx + 1 and dopa_s[v, idx + 1] <= t1_step:
            cd = cel[j] * math.exp((t0 - dopa_t[v, idx]) / tau_c)
            _da_weight(j, cd, nda[j], dopa_t[v, idx] - dopa_t[v, idx + 1], spar, r, c_w)
            minus = dopa_t[v, idx] - dopa_t[v, idx + 1]
            idx += 1
            nda[j] = nda[j] * math.exp(minus / tau_n) + dopa_m[v, idx] / tau_n
        cd = cel[j] * math.exp((t0 - dopa_t[v, idx]) / tau_c)
        _da_weight(j, cd, nda[j], dopa_t[v, idx] - t1, spar, r, c_w)
    else:
        n0 = nda[j] * math.exp((dopa_t[v, idx] - t0) / tau_n)
        _da_weight(j, cel[j], n0, t0 - t1, spar, r, c_w)
    cel[j] = cel[j] * math.exp((t0 - t1) / tau_c)
    didx[j] = idx


@_compiled
def _da_update(
    j,
    v,
    t_end,
    is_send,
    tps,
    c_post,
    c_d,
    c_w,
    spar,
    r,
    kplus,
    cel,
    nda,
    tlast,
    tlast_step,
    didx,
    dopa_s,
    dopa_t,
    dopa_m,
    dopa_n,
    tmi,
    hist_t,
    hist_k,
    hist_c,
    hist_n,
    hist_end,
):  # type: ignore[no-untyped-def]
    """A stdp_dopamine_synapse at a presynaptic spike (``is_send``) or at a volume-transmitter
    delivery, at step ``t_end``: NEST's send() / trigger_update_weight()."""
    tgt = c_post[j]
    d = c_d[j]
    dms = (d * tps) * 0.001
    t_end_ms = (t_end * tps) * 0.001
    t_last = tlast[j]
    lo = tlast_step[j] - d
    hi = t_end - d
    cap = hist_t.shape[1]
    t0 = t_last
    first = _window_start(tgt, lo, hist_t, hist_n, hist_end)
    for q in range(first, hist_n[tgt]):
        idx = _ring_index(tgt, q, hist_n, hist_end, cap)
        te = hist_t[tgt, idx]
        if te > hi:
            break
        t1 = (te * tps) * 0.001 + dms
        for _ in range(hist_c[tgt, idx]):
            _process_dopa(
                j, v, t0, te + d, t1, spar, r, c_w, cel, nda, didx, dopa_s, dopa_t, dopa_m, dopa_n
            )
            t0 = t1
            cel[j] += spar[r, 0] * (kplus[j] * math.exp((t_last - t0) / spar[r, 2]))
    _process_dopa(
        j, v, t0, t_end, t_end_ms, spar, r, c_w, cel, nda, didx, dopa_s, dopa_t, dopa_m, dopa_n
    )
    if is_send:
        cel[j] -= spar[r, 1] * _k_value(
            tgt, hi, t_end_ms - dms, tps, tmi, hist_t, hist_k, hist_n, hist_end
        )
        kplus[j] = kplus[j] * math.exp((t_last - t_end_ms) / spar[r, 2]) + 1.0
    else:
        nda[j] = nda[j] * math.exp((dopa_t[v, didx[j]] - t_end_ms) / spar[r, 4])
        kplus[j] = kplus[j] * math.exp((t_last - t_end_ms) / spar[r, 2])
        didx[j] = 0
    tlast[j] = t_end_ms
    tlast_step[j] = t_end


@_compiled
def _stdp_facilitate(
    j, upto, tps, c_post, c_d, w_run, spar, r, kplus, tlast, fac, hist_t, hist_c, hist_n, hist_end
):  # type: ignore[no-untyped-def]
    """Potentiate stdp_synapse j for the post spikes reaching it in (fac, upto] (steps).

    NEST does this lazily at the next presynaptic spike; doing it earlier (when the post
    neuron's bounded history is full) with the same trace values and in the same order gives
    the same numbers.
    The running weight ``w_run`` (the engine's ``cel`` array, unused otherwise by this model)
    becomes the visible weight at the next presynaptic spike, when NEST would update it."""
    tgt = c_post[j]
    d = c_d[j]
    dms = (d * tps) * 0.001
    lam, mu_plus, wmax = spar[r, 1], spar[r, 3], spar[r, 5]
    cap = hist_t.shape[1]
    first = _window_start(tgt, fac[j] - d, hist_t, hist_n, hist_end)
    for q in range(first, hist_n[tgt]):
        idx = _ring_index(tgt, q, hist_n, hist_end, cap)
        te = hist_t[tgt, idx]
        if te + d > upto:
            break
        minus_dt = tlast[j] - ((te * tps) * 0.001 + dms)
        for _ in range(hist_c[tgt, idx]):
            k = kplus[j] * math.exp(minus_dt / spar[r, 0])
            norm = w_run[j] / wmax + lam * _power(1.0 - w_run[j] / wmax, mu_plus) * k
            w_run[j] = norm * wmax if norm < 1.0 else wmax
    fac[j] = upto


@_compiled
def _stdp_send(
    j,
    t_s,
    tps,
    c_post,
    c_d,
    c_w,
    w_run,
    spar,
    r,
    kplus,
    tlast,
    fac,
    tmi,
    hist_t,
    hist_k,
    hist_c,
    hist_n,
    hist_end,
):  # type: ignore[no-untyped-def]
    """stdp_synapse j at a presynaptic spike with stamp ``t_s``: potentiate, depress, update
    the presynaptic trace (NEST's all-to-all stdp_synapse::send)."""
    _stdp_facilitate(
        j,
        t_s,
        tps,
        c_post,
        c_d,
        w_run,
        spar,
        r,
        kplus,
        tlast,
        fac,
        hist_t,
        hist_c,
        hist_n,
        hist_end,
    )
    d = c_d[j]
    ts_ms = (t_s * tps) * 0.001
    k_minus = _k_value(
        c_post[j], t_s - d, ts_ms - (d * tps) * 0.001, tps, tmi, hist_t, hist_k, hist_n, hist_end
    )
    wmax = spar[r, 5]
    norm = w_run[j] / wmax - spar[r, 2] * spar[r, 1] * _power(w_run[j] / wmax, spar[r, 4]) * k_minus
    w_run[j] = norm * wmax if norm > 0.0 else 0.0
    c_w[j] = w_run[j]
    kplus[j] = kplus[j] * math.exp((tlast[j] - ts_ms) / spar[r, 0]) + 1.0
    tlast[j] = ts_ms


@_compiled
def _cond_deriv(v, dge, ge, dgi, gi, refractory, par, pr, i_stim):  # type: ignore[no-untyped-def]
    """Right-hand side of iaf_cond_alpha (NEST's iaf_cond_alpha_dynamics)."""
    vv = par[pr, 2] if refractory else min(v, par[pr, 1])
    if refractory:
        fv = 0.0
    else:
        fv = (
            -par[pr, 5] * (vv - par[pr, 3])
            - ge * (vv - par[pr, 6])
            - gi * (vv - par[pr, 7])
            + i_stim
            + par[pr, 0]
        ) / par[pr, 4]
    return fv, -dge / par[pr, 8], dge - ge / par[pr, 8], -dgi / par[pr, 9], dgi - gi / par[pr, 9]


@_compiled
def run(
    n0,
    steps,
    m,
    h,
    tps,
    nsub,
    model,
    prow,
    par,
    vm,
    refr,
    x1,
    dx1,
    x2,
    dx2,
    y0,
    bex,
    binh,
    bcur,
    src_ptr,
    c_post,
    c_w,
    c_d,
    c_kind,
    c_set,
    c_rport,
    c_vt,
    spar,
    kplus,
    cel,
    nda,
    tlast,
    tlast_step,
    didx,
    fac,
    has_hist,
    kminus,
    last_spk,
    tmi,
    hist_t,
    hist_k,
    hist_c,
    hist_n,
    hist_end,
    hist_flush,
    rev_ptr,
    rev_conn,
    vt_ptr,
    vt_conn,
    vt_di,
    vt_buf,
    dopa_s,
    dopa_t,
    dopa_m,
    dopa_n,
    in_src,
    in_stamp,
    dc_tgt,
    dc_delay,
    dc_amp,
    n_carry,
    out_node,
    out_stamp,
    out_mult,
):  # type: ignore[no-untyped-def]
    """Advance the network ``steps`` steps from step ``n0`` (any of them: the min-delay slices
    of ``m`` steps are counted from step 0, so a call may start or end inside one, as NEST's
    Simulate may).

    ``out_*[:n_carry]`` hold the previous call's spikes of its last slice, complete or not
    (neuron, stamp, multiplicity), still to be delivered; new spikes are appended. ``in_*`` are
    input spikes sorted by stamp, the undelivered ones of the previous call first. Returns
    ``(n_out, first_undelivered_spike, first_undelivered_input)``: spikes are delivered at the
    start of the slice after theirs, by whichever call simulates it, as NEST delivers them."""
    n = model.shape[0]
    ring = bex.shape[0]
    n_out = n_carry
    slice_first = 0
    in_pos = 0
    hsub = h / nsub
    max_d = 0
    for q in range(rev_conn.shape[0]):
        max_d = max(max_d, c_d[rev_conn[q]])
    for s in range(n0, n0 + steps):
        if s % m == 0:
            # deliver the previous slice's spikes (NEST: at the start of the next slice)
            n_total = n_out + in_stamp.shape[0]
            e = slice_first
            while e < n_total:
                if e < n_out:
                    src = out_node[e]
                    stamp = out_stamp[e]
                    mult = out_mult[e]
                else:
                    if in_pos >= in_stamp.shape[0] or in_stamp[in_pos] > s:
                        break
                    src = in_src[in_pos]
                    stamp = in_stamp[in_pos]
                    mult = 1
                    in_pos += 1
                e += 1
                # NEST unrolls a spike's multiplicity into single spikes before delivery:
                # plastic synapses see each copy as a presynaptic spike of its own
                for _ in range(mult):
                    for j in range(src_ptr[src], src_ptr[src + 1]):
                        kind = c_kind[j]
                        tgt = c_post[j]
                        slot_j = (stamp + c_d[j] - 1) % ring
                        if kind == 3:
                            vt_buf[tgt, slot_j] += 1.0
                            continue
                        if kind == 1:
                            _stdp_send(
                                j,
                                stamp,
                                tps,
                                c_post,
                                c_d,
                                c_w,
                                cel,
                                spar,
                                c_set[j],
                                kplus,
                                tlast,
                                fac,
                                tmi,
                                hist_t,
                                hist_k,
                                hist_c,
                                hist_n,
                                hist_end,
                            )
                        elif kind == 2:
                            _da_update(
                                j,
                                c_vt[j],
                                stamp,
                                True,
                                tps,
                                c_post,
                                c_d,
                                c_w,
                                spar,
                                c_set[j],
                                kplus,
                                cel,
                                nda,
                                tlast,
                                tlast_step,
                                didx,
                                dopa_s,
                                dopa_t,
                                dopa_m,
                                dopa_n,
                                tmi,
                                hist_t,
                                hist_k,
                                hist_c,
                                hist_n,
                                hist_end,
                            )
                        w = c_w[j]
                        tm = model[tgt]
                        if tm == 3:
                            if c_rport[j] == 0:
                                bex[slot_j, tgt] += 1.0
                        elif tm == 2:
                            if w > 0.0:
                                bex[slot_j, tgt] += w
                            else:
                                binh[slot_j, tgt] += -w
                        elif w > 0.0:
                            bex[slot_j, tgt] += w
                        else:
                            binh[slot_j, tgt] += w
            slice_first = n_out
        slot = s % ring
        for i in range(n):
            ex = bex[slot, i]
            inh = binh[slot, i]
            cur = bcur[slot, i]
            bex[slot, i] = 0.0
            binh[slot, i] = 0.0
            bcur[slot, i] = 0.0
            mc = model[i]
            pr = prow[i]
            mult = 0
            if mc == 0:
                if refr[i] == 0:
                    v = (
                        par[pr, 4] * (y0[i] + par[pr, 0])
                        + par[pr, 5] * dx1[i]
                        + par[pr, 6] * x1[i]
                        + par[pr, 7] * dx2[i]
                        + par[pr, 8] * x2[i]
                        + par[pr, 9] * vm[i]
                        + vm[i]
                    )
                    vm[i] = par[pr, 3] if v < par[pr, 3] else v
                else:
                    refr[i] -= 1
                x1[i] = par[pr, 12] * dx1[i] + par[pr, 10] * x1[i]
                dx1[i] *= par[pr, 10]
                dx1[i] += par[pr, 14] * ex
                x2[i] = par[pr, 13] * dx2[i] + par[pr, 11] * x2[i]
                dx2[i] *= par[pr, 11]
                dx2[i] += par[pr, 15] * inh
                if vm[i] >= par[pr, 1]:
                    refr[i] = int(par[pr, 16])
                    vm[i] = par[pr, 2]
                    mult = 1
                y0[i] = cur
            elif mc == 1:
                if refr[i] == 0:
                    vm[i] = (
                        vm[i] * par[pr, 9]
                        + x1[i] * par[pr, 5]
                        + x2[i] * par[pr, 7]
                        + (par[pr, 0] + y0[i]) * par[pr, 4]
                    )
                else:
                    refr[i] -= 1
                x1[i] *= par[pr, 10]
                x2[i] *= par[pr, 11]
                x1[i] += ex
                x2[i] += inh
                if vm[i] >= par[pr, 1]:
                    refr[i] = int(par[pr, 16])
                    vm[i] = par[pr, 2]
                    mult = 1
                y0[i] = cur
            elif mc == 2:
                refractory = refr[i] > 0
                v, a1, b1, a2, b2 = vm[i], dx1[i], x1[i], dx2[i], x2[i]
                for _ in range(nsub):
                    k1 = _cond_deriv(v, a1, b1, a2, b2, refractory, par, pr, y0[i])
                    k2 = _cond_deriv(
                        v + 0.5 * hsub * k1[0],
                        a1 + 0.5 * hsub * k1[1],
                        b1 + 0.5 * hsub * k1[2],
                        a2 + 0.5 * hsub * k1[3],
                        b2 + 0.5 * hsub * k1[4],
                        refractory,
                        par,
                        pr,
                        y0[i],
                    )
                    k3 = _cond_deriv(
                        v + 0.5 * hsub * k2[0],
                        a1 + 0.5 * hsub * k2[1],
                        b1 + 0.5 * hsub * k2[2],
                        a2 + 0.5 * hsub * k2[3],
                        b2 + 0.5 * hsub * k2[4],
                        refractory,
                        par,
                        pr,
                        y0[i],
                    )
                    k4 = _cond_deriv(
                        v + hsub * k3[0],
                        a1 + hsub * k3[1],
                        b1 + hsub * k3[2],
                        a2 + hsub * k3[3],
                        b2 + hsub * k3[4],
                        refractory,
                        par,
                        pr,
                        y0[i],
                    )
                    v += hsub / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
                    a1 += hsub / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
                    b1 += hsub / 6.0 * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
                    a2 += hsub / 6.0 * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
                    b2 += hsub / 6.0 * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])
                if refractory:
                    refr[i] -= 1
                    v = par[pr, 2]
                elif v >= par[pr, 1]:
                    refr[i] = int(par[pr, 16])
                    v = par[pr, 2]
                    mult = 1
                vm[i], dx1[i], x1[i], dx2[i], x2[i] = v, a1, b1, a2, b2
                dx1[i] += ex * par[pr, 14]
                dx2[i] += inh * par[pr, 15]
                y0[i] = cur
            else:
                mult = int(ex)
            if mult > 0:
                out_node[n_out] = i
                out_stamp[n_out] = s + 1
                out_mult[n_out] = mult
                n_out += 1
                if has_hist[i]:
                    cap = hist_t.shape[1]
                    oldest = hist_t[i, hist_end[i]]  # overwritten next when the ring is full
                    if hist_n[i] == cap and oldest + max_d > hist_flush[i]:
                        # let every incoming stdp_synapse take the post spikes that reached
                        # it by the last delivery (the slice start) before the ring forgets
                        # them; NEST would do it at each synapse's next pre spike
                        hist_flush[i] = s - s % m
                        for q in range(rev_ptr[i], rev_ptr[i + 1]):
                            j = rev_conn[q]
                            _stdp_facilitate(
                                j,
                                s - s % m,
                                tps,
                                c_post,
                                c_d,
                                cel,
                                spar,
                                c_set[j],
                                kplus,
                                tlast,
                                fac,
                                hist_t,
                                hist_c,
                                hist_n,
                                hist_end,
                            )
                    _archive(
                        i,
                        s + 1,
                        mult,
                        tps,
                        kminus,
                        last_spk,
                        tmi,
                        hist_t,
                        hist_k,
                        hist_c,
                        hist_n,
                        hist_end,
                    )
        for q in range(dc_tgt.shape[0]):
            bcur[(s + dc_delay[q]) % ring, dc_tgt[q]] += dc_amp[q]
        t_end = s + 1
        if t_end % m != 0:
            continue
        t_end_ms = (t_end * tps) * 0.001
        # volume transmitters: collect this slice's dopamine, deliver it when due
        for v in range(vt_di.shape[0]):
            for q in range(t_end - m, t_end):
                count = vt_buf[v, q % ring]
                if count > 0.0:
                    k = dopa_n[v]
                    dopa_s[v, k] = q + 1
                    dopa_t[v, k] = ((q + 1) * tps) * 0.001
                    dopa_m[v, k] = count
                    dopa_n[v] = k + 1
                    vt_buf[v, q % ring] = 0.0
            if t_end % (vt_di[v] * m) == 0:
                for q in range(vt_ptr[v], vt_ptr[v + 1]):
                    j = vt_conn[q]
                    _da_update(
                        j,
                        v,
                        t_end,
                        False,
                        tps,
                        c_post,
                        c_d,
                        c_w,
                        spar,
                        c_set[j],
                        kplus,
                        cel,
                        nda,
                        tlast,
                        tlast_step,
                        didx,
                        dopa_s,
                        dopa_t,
                        dopa_m,
                        dopa_n,
                        tmi,
                        hist_t,
                        hist_k,
                        hist_c,
                        hist_n,
                        hist_end,
                    )
                dopa_s[v, 0] = t_end
                dopa_t[v, 0] = t_end_ms
                dopa_m[v, 0] = 0.0
                dopa_n[v] = 1
    return n_out, slice_first, in_pos


def empty_outputs(capacity: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Output arrays (neuron, stamp, multiplicity) for ``capacity`` spikes."""
    return (
        np.zeros(capacity, np.int64),
        np.zeros(capacity, np.int64),
        np.zeros(capacity, np.int64),
    )
