"""The exact margin of a loop with ONE real uncertain parameter (any repetition).

With ``Delta = d I_r`` (one real scalar, repeated ``r`` times) the perturbed closed loop is
``A(d) = A + B d (I - d D)^-1 C``. It stays stable for every ``|d| < k`` iff, along each side
of ``d = 0``, no eigenvalue reaches the imaginary axis and the LFT stays well posed before
``|d| = k`` (eigenvalues are continuous in ``d`` where ``I - d D`` is invertible). Every way
of reaching the boundary is a real eigenvalue of a constant matrix, so the first one is found
without a frequency grid and without mu's upper bound:

* **ill-posed**: ``det(I - d D) = 0``: ``d = 1 / lambda``, ``lambda`` a real eigenvalue of ``D``;
* **a pole at 0**: ``det A(d) = det A det(I - d D)^-1 det(I - d M(0))``,
  ``M(0) = D - C A^-1 B``: ``d = 1 / lambda``, ``lambda`` a real eigenvalue of ``M(0)``;
* **a pair at** ``+-j w``, ``w > 0``: then ``lambda_i + lambda_j = 0`` for two eigenvalues of
  ``A(d)``, so the Kronecker sum ``K(d) = A(d) (+) A(d) = A(d) x I + I x A(d)`` is singular.
  ``K(d)`` is itself an LFT in the same scalar: ``K(d) = K0 + B_K d (I - d D_K)^-1 C_K`` with
  ``K0 = A (+) A``, ``B_K = [B x I, I x B]``, ``C_K = [C x I; I x C]``, ``D_K = diag(D x I, I x D)``
  (``Phi x I = d (I - d D x I)^-1`` for ``Phi = d (I - d D)^-1``), and ``K0`` is invertible
  (``lambda_i + lambda_j`` has a negative real part for a stable ``A``). So
  ``det K(d) = 0`` iff ``d = 1 / lambda``, ``lambda`` a real eigenvalue of
  ``N = D_K - C_K K0^-1 B_K`` (``2 r n`` square).

The candidates ``1 / lambda`` hold every boundary point; the one nearest ``d = 0`` on each
side is a true boundary (the loop is stable before it, and ``lambda_i + lambda_j = 0`` with
both in the open left half-plane is impossible). The margin is the smaller side's, or the
parameter's own cap (its model's range) when no candidate lies inside it: then **no
destabilising value exists in the admissible range** and the result says so instead of an
upper bound. This is the real mu of a repeated real scalar, ``max |real eigenvalue of M(jw)|``,
taken over every frequency at once (the Kronecker/bialternate sum: Fuller 1968; the eigenvalue
test of a one-parameter family: Fu & Barmish 1988). The
eigenvalues are computed in floating point: the result holds to round-off. Each pair
crossing appears twice in ``N`` (as ``(i, j)`` and ``(j, i)``: a semisimple double eigenvalue,
which round-off may split into a complex pair of relative imaginary part ~1e-11, measured), so
an eigenvalue is taken as real when its imaginary part is below ``1e-6`` of its modulus; more
candidates only lower the margin. ``K0^-1 B_K`` is a dense solve up to 40 states and
column-wise Sylvester solves (``A X + X A^T = Y``, Bartels-Stewart) above.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from flexdyn.control.robust.frequency import FrequencySearch

__all__ = ["SingleMargin", "exact_search", "first_crossing", "single_parameter_margin"]

FloatArray = NDArray[np.float64]

#: An eigenvalue is real when its imaginary part is below this fraction of its modulus.
_REAL = 1e-6


@dataclass(frozen=True)
class SingleMargin:
    """The exact margin of one real parameter (module docstring).

    Attributes
    ----------
    margin : float
        ``min(k+, k-, cap)``, dimensionless: stable for every ``|d| < margin``.
    positive, negative : float
        The first boundary value of ``d`` on each side (``inf``/``-inf``: none).
    kind : str
        ``"ill-posed"``, ``"pole at 0"``, ``"imaginary pair"`` or ``"cap"`` (no boundary before
        the parameter's cap).
    stable_to_cap : bool
        No boundary inside ``|d| < cap``: no destabilising value in the admissible range.
    candidates : int
        How many real ``1 / lambda`` were examined.
    """

    margin: float
    positive: float
    negative: float
    kind: str
    stable_to_cap: bool
    candidates: int


def _real_inverses(m: Any) -> FloatArray:
    lam = np.linalg.eigvals(np.asarray(m, dtype=float))
    lam = lam[(np.abs(lam.imag) <= _REAL * np.abs(lam)) & (np.abs(lam) > 0)]
    return np.asarray(1.0 / lam.real, dtype=float)


def _kron_sum_solve(a: FloatArray, y: FloatArray) -> FloatArray:
    """``(A x I + I x A)^-1 Y`` (row-major Kronecker products, as ``np.kron``)."""
    n = a.shape[0]
    if n <= 40:
        eye = np.eye(n)
        return np.asarray(np.linalg.solve(np.kron(a, eye) + np.kron(eye, a), y))
    import scipy.linalg

    out = np.empty_like(y)
    for k in range(y.shape[1]):  # row-major vec: (A x I + I x A) vec(X) = vec(A X + X A^T)
        x = scipy.linalg.solve_sylvester(a, a.T, y[:, k].reshape(n, n))
        out[:, k] = x.reshape(-1)
    return out


def single_parameter_margin(
    a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray, cap: float = np.inf
) -> SingleMargin:
    """The exact margin of ``A(d) = A + B d (I - d D)^-1 C`` in one real scalar ``d``.

    Parameters
    ----------
    a, b, c, d : ndarray
        The LFT with ``Delta = d I_r``, shapes (n, n), (n, r), (r, n), (r, r),
        dimensionless (the normalised parameter); ``a`` stable.
    cap : float
        The parameter's largest admissible scaling (its model's range), dimensionless.

    Returns
    -------
    SingleMargin

    Examples
    --------
    ``x' = -x + d x`` is stable for ``d < 1``:

    >>> import numpy as np
    >>> m = single_parameter_margin(-np.eye(1), np.eye(1), np.eye(1), np.zeros((1, 1)))
    >>> float(m.margin), m.kind
    (1.0, 'pole at 0')
    """
    a, b, c, d = (np.atleast_2d(np.asarray(x, dtype=float)) for x in (a, b, c, d))
    n = a.shape[0]
    eye = np.eye(n)
    kinds: list[tuple[FloatArray, str]] = [(_real_inverses(d), "ill-posed")]
    m0 = d - c @ np.linalg.solve(a, b)
    kinds.append((_real_inverses(m0), "pole at 0"))
    bk = np.hstack([np.kron(b, eye), np.kron(eye, b)])
    ck = np.vstack([np.kron(c, eye), np.kron(eye, c)])
    r = d.shape[0]
    dk = np.zeros((2 * r * n, 2 * r * n))
    dk[: r * n, : r * n] = np.kron(d, eye)
    dk[r * n :, r * n :] = np.kron(eye, d)
    nk = dk - ck @ _kron_sum_solve(a, bk)
    kinds.append((_real_inverses(nk), "imaginary pair"))
    best = {1.0: (np.inf, "cap"), -1.0: (np.inf, "cap")}
    count = 0
    for vals, kind in kinds:
        count += vals.size
        for v in vals:
            side = 1.0 if v > 0 else -1.0
            if abs(v) < best[side][0]:
                best[side] = (abs(float(v)), kind)
    pos, neg = best[1.0][0], best[-1.0][0]
    first = min(pos, neg)
    kind = best[1.0][1] if pos <= neg else best[-1.0][1]
    # a boundary at the cap itself to round-off (a slosh mass reaching 0) is outside the
    # open admissible range
    stable_to_cap = bool(first >= cap * (1 - 1e-9))
    return SingleMargin(
        margin=float(cap if stable_to_cap else first),
        positive=float(pos),
        negative=float(-neg),
        kind="cap" if stable_to_cap else kind,
        stable_to_cap=stable_to_cap,
        candidates=count,
    )


def exact_search(
    a: FloatArray, b: FloatArray, c: FloatArray, d: FloatArray, cap: float
) -> tuple[FrequencySearch, float]:
    """:func:`single_parameter_margin` as the certified frequency search of a margin.

    ``bound = 1 / margin`` holds at every frequency at once (no grid); the one point is the
    boundary's frequency (the imaginary pair's ``w``, 0 for a pole at 0 or no boundary).
    Also the boundary's signed ``d`` (nan when stable up to the cap), a start for the
    destabilising perturbation's search (a scan along ``d`` can step over a narrow window
    of instability).

    Parameters
    ----------
    a, b, c, d : ndarray
        The LFT in one real scalar, dimensionless (:func:`single_parameter_margin`).
    cap : float
        The parameter's largest admissible scaling, dimensionless.

    Returns
    -------
    search : FrequencySearch
    boundary : float
        The first boundary's ``d``, dimensionless (nan: none inside the cap).
    """
    s = single_parameter_margin(a, b, c, d, cap)
    w = 0.0
    x = float("nan") if s.stable_to_cap else s.positive if s.positive <= -s.negative else s.negative
    if s.kind == "imaginary pair":
        r = d.shape[0]
        a_x = a + (b * x) @ np.linalg.solve(np.eye(r) - x * d, c)
        lam = np.linalg.eigvals(a_x)
        w = float(abs(lam[np.argmin(np.abs(lam.real))].imag))
    how = (
        f"one real parameter: exact ({s.candidates} real eigenvalue candidates of D, M(0) and "
        "the Kronecker sum A(d) (+) A(d); every frequency at once, no grid); "
        + (
            "no boundary inside the parameter's admissible range: stable up to the model's cap"
            if s.stable_to_cap
            else f"the first boundary: {s.kind}"
        )
    )
    bound = 1.0 / s.margin if s.margin > 0 else np.inf
    om = np.array([w])
    return FrequencySearch(float(bound), w, om, np.array([bound]), True, how, exact=True), x


def first_crossing(
    a: FloatArray,
    b: FloatArray,
    c: FloatArray,
    d: FloatArray,
    delta: FloatArray,
    t_max: float = np.inf,
) -> float:
    """The exact first ``t > 0`` at which ``A + B t Delta (I - t D Delta)^-1 C`` leaves stability.

    Along one direction ``Delta`` (the diagonal of the channels' values at ``t = 1``) the
    loop is an LFT in the one real scalar ``t`` (``B Delta``, ``D Delta``), so
    :func:`single_parameter_margin` finds the boundary without a scan (a scan of ``t`` can
    step over a narrow window of instability).

    Parameters
    ----------
    a, b, c, d : ndarray
        The LFT, shapes (n, n), (n, m), (m, n), (m, m), dimensionless; ``a`` stable.
    delta : ndarray, shape (m,)
        The channels' perturbation at ``t = 1`` (real), dimensionless.
    t_max : float
        Search no farther, dimensionless.

    Returns
    -------
    float
        The first boundary (``inf`` when none below ``t_max``), dimensionless.

    Examples
    --------
    >>> import numpy as np
    >>> a = np.array([[0.0, 1.0], [-1.0, -1.0]])
    >>> b, c = np.array([[0.0], [1.0]]), np.array([[0.0, 1.0]])
    >>> round(first_crossing(a, b, c, np.zeros((1, 1)), np.array([0.5])), 9)
    2.0
    """
    dl = np.asarray(delta, dtype=float)
    s = single_parameter_margin(a, np.asarray(b) * dl, c, np.asarray(d) * dl, t_max)
    return float("inf") if s.stable_to_cap else float(s.positive)
