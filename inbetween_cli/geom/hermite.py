"""Cubic Hermite segments (thesis §2.3) as weights on key values.

On a segment with local time ``s in [0, 1]`` from key ``k`` to key ``k + 1``:

.. math:: ρ(s) = ρ_k h_1(s) + ρ_{k+1} h_2(s) + D^{out}_k h_3(s) + D^{in}_{k+1} h_4(s)

with ``h1 = 2s³-3s²+1``, ``h2 = -2s³+3s²``, ``h3 = s³-2s²+s``, ``h4 = s³-s²``.
Tangents ``D`` are derivatives with respect to ``s``. When the tangents are linear
maps of the keys (``D_out = T_out @ keys``, ``D_in = T_in @ keys``), so is every
point, and :func:`weights` returns the matrix ``W`` with ``ρ(t) = W @ keys``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Hermite basis as a matrix on the power basis ``[s³, s², s, 1]``.
HERMITE = np.array(
    [
        [2.0, -3.0, 0.0, 1.0],
        [-2.0, 3.0, 0.0, 0.0],
        [1.0, -2.0, 1.0, 0.0],
        [1.0, -1.0, 0.0, 0.0],
    ]
)


def basis(s: Array) -> Array:
    """Hermite basis ``[h1, h2, h3, h4]`` at ``s``; shape (m, 4)."""
    s = np.asarray(s, dtype=np.float64)
    power = np.stack([s**3, s**2, s, np.ones_like(s)], axis=1)
    # einsum, not BLAS: a row must not depend on the other rows asked for with it
    return np.einsum("mj,ij->mi", power, HERMITE)


def weights(seg: IntArray, s: Array, t_out: Array, t_in: Array, nxt: IntArray | None = None) -> Array:
    """Weights of the keys for points on Hermite segments.

    Parameters
    ----------
    seg : ndarray of int, shape (m,)
        Segment (index of its first key) of each sample.
    s : ndarray, shape (m,)
        Local time in ``[0, 1]``.
    t_out, t_in : ndarray, shape (K, K)
        Tangent maps: row ``k`` of ``t_out @ keys`` is the outgoing tangent of key
        ``k``; row ``k`` of ``t_in @ keys`` its incoming tangent.
    nxt : ndarray of int, shape (m,), optional
        The key each sample's segment ends at: ``seg + 1`` unless given (a cyclic
        track's last segment ends at key 0).

    Returns
    -------
    ndarray, shape (m, K)
    """
    h = basis(s)
    count = t_out.shape[0]
    m = np.arange(seg.shape[0])
    end = seg + 1 if nxt is None else nxt
    w = h[:, 2:3] * t_out[seg] + h[:, 3:4] * t_in[end]
    np.add.at(w, (m, seg), h[:, 0])
    np.add.at(w, (m, end), h[:, 1])
    assert w.shape == (seg.shape[0], count)
    return w
