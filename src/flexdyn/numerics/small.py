"""Closed forms for stacks of small (2x2, 3x3) matrices, as elementwise array operations.

LAPACK called through numpy's batched ``inv``/``svd`` spends most of its time
on per-matrix overhead when the matrices are 3x3; these closed forms run at
memory speed on a million of them. Each is checked against LAPACK in the tests.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["cond2_small", "inv_small", "lambda_max_sym"]

FloatArray = NDArray[np.float64]


def inv_small(h: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Inverse and determinant of a stack of 2x2 or 3x3 matrices by the adjugate.

    The stack is transposed once to component-major order, so that every
    cofactor is one pass over contiguous memory.

    Parameters
    ----------
    h : ndarray, shape (..., k, k), k in (2, 3)

    Returns
    -------
    inv : ndarray, shape (..., k, k)
        ``adj(h) / det(h)`` (``inf``/``nan`` where ``det = 0``; screen first).
    det : ndarray, shape (...)

    Examples
    --------
    >>> inv, det = inv_small(np.array([[2.0, 0.0], [0.0, 4.0]]))
    >>> inv.tolist(), float(det)
    ([[0.5, 0.0], [0.0, 0.25]], 8.0)
    """
    k = h.shape[-1]
    if h.shape[-2] != k or k not in (2, 3):
        raise ValueError(f"inv_small handles 2x2 and 3x3 matrices, got shape {h.shape[-2:]}")
    c = np.ascontiguousarray(np.reshape(h, (-1, k * k)).T)  # (k*k, N)
    if k == 2:
        a, b, cc, d = c
        det = a * d - b * cc
        adj = np.stack([d, -b, -cc, a])
    else:
        m00, m01, m02, m10, m11, m12, m20, m21, m22 = c
        adj = np.empty_like(c)
        np.subtract(m11 * m22, m12 * m21, out=adj[0])
        np.subtract(m02 * m21, m01 * m22, out=adj[1])
        np.subtract(m01 * m12, m02 * m11, out=adj[2])
        np.subtract(m12 * m20, m10 * m22, out=adj[3])
        np.subtract(m00 * m22, m02 * m20, out=adj[4])
        np.subtract(m02 * m10, m00 * m12, out=adj[5])
        np.subtract(m10 * m21, m11 * m20, out=adj[6])
        np.subtract(m01 * m20, m00 * m21, out=adj[7])
        np.subtract(m00 * m11, m01 * m10, out=adj[8])
        det = m00 * adj[0] + m01 * adj[3] + m02 * adj[6]
    with np.errstate(divide="ignore", invalid="ignore"):
        adj *= 1.0 / det
    inv = adj.T.reshape(h.shape)
    return inv, det.reshape(h.shape[:-2])


def lambda_max_sym(a: FloatArray) -> FloatArray:
    """Largest eigenvalue of a stack of symmetric positive semi-definite 2x2 or 3x3 matrices.

    3x3: the trigonometric (Smith 1961) formula; the largest eigenvalue is
    well conditioned, so it is accurate to a few ulps of ``||a||``.

    Parameters
    ----------
    a : ndarray, shape (..., k, k), k in (2, 3)

    Returns
    -------
    ndarray, shape (...)
    """
    k = a.shape[-1]
    if k == 2:
        p, q, r = a[..., 0, 0], a[..., 1, 1], a[..., 0, 1]
        return np.asarray(0.5 * (p + q) + np.hypot(0.5 * (p - q), r))
    if k != 3:
        raise ValueError(f"lambda_max_sym handles 2x2 and 3x3 matrices, got {k}x{k}")
    a00, a11, a22 = a[..., 0, 0], a[..., 1, 1], a[..., 2, 2]
    a01, a02, a12 = a[..., 0, 1], a[..., 0, 2], a[..., 1, 2]
    q = (a00 + a11 + a22) / 3.0
    b00, b11, b22 = a00 - q, a11 - q, a22 - q
    p2 = b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (a01 * a01 + a02 * a02 + a12 * a12)
    p = np.sqrt(p2 / 6.0)
    det_b = (
        b00 * (b11 * b22 - a12 * a12)
        - a01 * (a01 * b22 - a12 * a02)
        + a02 * (a01 * a12 - b11 * a02)
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(p > 0, det_b / (2.0 * p**3), 0.0)
    phi = np.arccos(np.clip(r, -1.0, 1.0)) / 3.0
    return np.asarray(q + 2.0 * p * np.cos(phi))


def cond2_small(h: FloatArray, inv: FloatArray) -> FloatArray:
    """2-norm condition number ``||h||_2 ||h^-1||_2`` of stacks of 2x2/3x3 matrices.

    Both norms come from the *largest* eigenvalue of a Gram matrix, which is
    well conditioned; the smallest singular value is never formed directly.
    """
    ht = np.swapaxes(h, -1, -2)
    it = np.swapaxes(inv, -1, -2)
    return np.asarray(np.sqrt(lambda_max_sym(ht @ h) * lambda_max_sym(it @ inv)))
