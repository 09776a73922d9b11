"""The compiled kernels of :mod:`flexdyn.control.locus.fast` (imported only when numba is
installed; numba caches them on disk, so a new process loads rather than compiles them).

Scaled units throughout: roots, poles and zeros divided by the open loop's largest pole.
"""

import numba
import numpy as np

__all__ = ["crossings", "locus"]

EPS = float(np.finfo(float).eps)
# numpy's error model: a division by zero gives inf (caught by the finite checks), not a
# Python exception, so divisions need no zero test
jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@jit
def _sq(z):
    return z.real * z.real + z.imag * z.imag


@jit
def _evaluate(z, x, lam, zer, kk):
    """``p(z)``, ``p'(z)`` and the square of ``p``'s evaluation error bound's scale."""
    pv, dpv = 1.0 + 0.0j, 0.0j
    for v in lam:
        dpv = dpv * (z - v) + pv
        pv = pv * (z - v)
    qv, dqv = 1.0 + 0.0j, 0.0j
    for v in zer:
        dqv = dqv * (z - v) + qv
        qv = qv * (z - v)
    xq = x * kk
    return pv + xq * qv, dpv + xq * dqv, 2.0 * (_sq(pv) + _sq(xq * qv))


@jit
def _inverse(d):
    """``1 / d`` without complex division's scaling (scaled units: no overflow)."""
    r = 1.0 / _sq(d)
    return complex(d.real * r, -d.imag * r)


@jit
def _aberth(z0, x, lam, zer, kk):
    n = z0.size
    z = z0.copy()
    for k in range(n):  # coincident starts (a double pole): part them
        for j in range(k):
            if _sq(z[k] - z[j]) <= 1e-20 * max(1.0, _sq(z[k])):
                z[k] += 1e-7 * (0.6 + 0.8j) * max(1.0, abs(z[k]))
    done = np.zeros(n, dtype=np.bool_)
    bound = (4.0 * (lam.size + zer.size + 2) * EPS) ** 2
    tiny = (4.0 * EPS) ** 2
    for _ in range(80):
        left = 0
        for k in range(n):
            if done[k]:
                continue
            p, dp, mag = _evaluate(z[k], x, lam, zer, kk)
            if _sq(p) <= bound * mag:
                done[k] = True
                continue
            if dp == 0:
                return z, False
            corr = p / dp
            acc = 0.0j
            for j in range(n):
                if j != k:
                    acc += _inverse(z[k] - z[j])
            w = corr / (1.0 - corr * acc)
            if not np.isfinite(w.real) or not np.isfinite(w.imag):
                return z, False
            z[k] -= w
            if _sq(w) <= tiny * _sq(z[k]):
                done[k] = True
            else:
                left += 1
        if left == 0:
            break
    for k in range(n):  # a real root's round-off imaginary part is zero
        if abs(z[k].imag) <= EPS * abs(z[k].real):
            z[k] = z[k].real + 0.0j
    return z, bool(np.all(done))


@jit
def _seps(z, out):
    n = z.size
    for k in range(n):
        best = np.inf
        for j in range(n):
            if j != k:
                best = min(best, _sq(z[k] - z[j]))
        out[k] = np.sqrt(best)


@jit
def _checked(z, sep, trace, ok):
    """A converged set (Aberth finds all ``n`` roots of ``p`` or fails): summing to the trace
    of ``A - x b c`` (a cluster's spread allowed beside 1e-9) and closed under conjugation
    (1e-8, or 1e-6 for a root within 1e-4 of another: a near-double root is
    sqrt(eps)-conditioned)."""
    if not ok:
        return False
    n = z.size
    total, size, loose = 0.0j, 0.0, 0.0
    for k in range(n):
        total += z[k]
        size += abs(z[k])
        if sep[k] < 1e-4:  # a cluster's roots carry errors of its spread's order
            loose += sep[k]
    if abs(total - trace) > 1e-9 * (size + 1.0) + loose:
        return False
    for k in range(n):
        best = np.inf
        for j in range(n):
            best = min(best, _sq(z[k] - np.conj(z[j])))
        if best > (1e-12 if sep[k] < 1e-4 else 1e-16):
            return False
    return True


@jit
def _solve_row(guess, x, lam, zer, kk, trace, sep):
    """The roots at gain ``x`` from ``guess``; a real polynomial keeps real starts real, so
    a failed start is retried with its roots nudged off the axis (alternating sides)."""
    for nudge in (0.0, 1e-4, 1e-2):
        start = guess.copy()
        for k in range(start.size):
            if nudge > 0:
                start[k] += 1j * nudge * (1.0 if k % 2 == 0 else -1.0) * max(abs(start[k]), 0.1)
        z, ok = _aberth(start, x, lam, zer, kk)
        _seps(z, sep)
        if _checked(z, sep, trace, ok):
            return z, True
    return z, False


@jit
def _n_real(z):
    m = 0
    for v in z:
        if abs(v.imag) <= 1e-10 * max(1.0, abs(v)):
            m += 1
    return m


@jit
def locus(lam, zer, kk, g0, row0, trace_a, cb, fraction, max_gains, g_top, xscale):
    """The refined gains and the tracked roots from ``g0``'s gains (scaled units); returns
    ``(gains, rows, m, status)``: the first ``m`` rows hold the locus, status 0 (done), 1
    (more than ``max_gains``) or 2 (a set failed its checks: the numpy path decides)."""
    n = row0.size
    cap = max_gains + 1
    gains = np.empty(cap)
    rows = np.empty((cap, n), dtype=np.complex128)
    sep = np.empty((cap, n))
    gains[0] = g0[0]
    rows[0] = row0
    _seps(row0, sep[0])
    m = 1
    pend = np.empty(cap + 64)  # pending gains, the next on top
    top = 0
    for i in range(g0.size - 1, 0, -1):
        pend[top] = g0[i]
        top += 1
    sep1 = np.empty(n)
    floor, branch = 1e-9, 1e-6
    while top > 0:
        x1 = pend[top - 1]
        x0 = gains[m - 1]
        if m >= 2:
            f = (x1 - x0) / (x0 - gains[m - 2])
            guess = rows[m - 1] + (rows[m - 1] - rows[m - 2]) * f
        else:
            guess = rows[m - 1].copy()
        z1, ok = _solve_row(guess, x1 * xscale, lam, zer, kk, trace_a - x1 * cb, sep1)
        if not ok:
            return gains, rows, m, 2
        ratio = 0.0
        if not (np.min(sep[m - 1]) < branch or np.min(sep1) < branch):
            for k in range(n):
                allowed = max(fraction * max(sep[m - 1, k], sep1[k]), floor)
                ratio = max(ratio, abs(z1[k] - rows[m - 1, k]) / allowed)
        width = x1 - x0
        if width <= 1e-9 * g_top:
            ratio = 0.0
        if width <= 1e-4 * x1 and _n_real(z1) != _n_real(rows[m - 1]):
            ratio = 0.0
        if ratio > 1.0:
            pieces = min(32, max(2, int(np.ceil(1.5 * ratio))))
            if m + top + pieces - 1 > max_gains:
                return gains, rows, m, 1
            for j in range(pieces - 1, 0, -1):
                pend[top] = x0 + (j / pieces) * width
                top += 1
            continue
        gains[m] = x1
        rows[m] = z1
        sep[m] = sep1
        m += 1
        top -= 1
    return gains, rows, m, 0


@jit
def crossings(gains, rows, m, lam, zer, kk, xscale, trace, cb):
    """Every sign change of a column's real part, bracketed by Illinois on ``Re z(x)``:
    ``(gain, omega, interval, column)`` arrays and whether every solve converged."""
    n = rows.shape[1]
    sep = np.empty(n)
    count = 0
    for i in range(m - 1):
        for k in range(n):
            if np.sign(rows[i, k].real) * np.sign(rows[i + 1, k].real) < 0:
                count += 1
    cg = np.empty(count)
    cw = np.empty(count)
    ci = np.empty(count, dtype=np.int64)
    ck = np.empty(count, dtype=np.int64)
    good = True
    t = 0
    for i in range(m - 1):
        for k in range(n):
            if not (np.sign(rows[i, k].real) * np.sign(rows[i + 1, k].real) < 0):
                continue
            lo, hi = gains[i], gains[i + 1]
            r_lo, r_hi = rows[i].copy(), rows[i + 1].copy()
            f_lo, f_hi = r_lo[k].real, r_hi[k].real
            z_last = r_lo[k]
            side = 0
            for _ in range(100):
                if not (hi - lo > 1e-12 * max(1.0, hi)):
                    break
                xt = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
                if not (xt > lo and xt < hi):
                    xt = 0.5 * (lo + hi)
                u = (xt - lo) / (hi - lo)
                pred = r_lo + u * (r_hi - r_lo)
                zr, conv = _solve_row(pred, xt * xscale, lam, zer, kk, trace - xt * cb, sep)
                good = good and conv
                zm = zr[int(np.argmin(np.abs(zr - pred[k])))]
                zr = pred.copy()  # the other columns: the prediction (starts only)
                zr[k] = zm
                z_last = zm
                fm = zm.real
                if abs(fm) <= 4e-16 * abs(zm):
                    lo = hi = xt
                    break
                if np.sign(fm) == np.sign(f_lo):
                    lo, f_lo, r_lo = xt, fm, zr
                    if side == -1:
                        f_hi *= 0.5
                    side = -1
                else:
                    hi, f_hi, r_hi = xt, fm, zr
                    if side == 1:
                        f_lo *= 0.5
                    side = 1
            cg[t] = 0.5 * (lo + hi)
            cw[t] = abs(z_last.imag)
            ci[t] = i
            ck[t] = k
            t += 1
    return cg, cw, ci, ck, good
