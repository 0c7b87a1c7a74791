"""Tensor-product patches animated by their keys: the theorem one dimension up (§7.5).

A patch has a grid of CVs ``P`` (rows × columns, each a point) and two curve bases:
``B_u`` over the rows and ``B_v`` over the columns, so

.. math:: S(u, v) = \\sum_{r, c} B_{u,r}(u) \\, B_{v,c}(v) \\, P_{rc}

is linear in the CVs: a point at fixed ``(u, v)`` is the row ``B_u(u) ⊗ B_v(v)`` times
the flattened grid, and the iso-line ``u = u_0`` is a curve in the ``v`` basis whose
CVs are ``(B_u(u_0) ⊗ I) P``. Animated as curves are (every CV on its own trajectory,
``P(t) = W(t) @ keys``), a linear relation between a patch and a curve at fixed
parameters that holds in every key holds on every frame, when both use the same track.

Numpy only: the scene format has no ``surfaces`` yet; this is the mathematics the
checker would use for them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..geom import trajectory
from ..geom.basis import CurveBasis
from ..geom.trajectory import Track

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PatchBasis:
    """The two bases of a tensor-product patch: ``u`` over rows, ``v`` over columns."""

    u: CurveBasis
    v: CurveBasis

    @property
    def shape(self) -> tuple[int, int]:
        """CV grid shape ``(rows, columns)``."""
        return (self.u.count, self.v.count)

    def point_rows(self, u: Array, v: Array) -> Array:
        """Rows ``B_u(u_k) ⊗ B_v(v_k)``: ``point_rows @ P.reshape(R C, dim)`` are the points.

        Parameters
        ----------
        u, v : array_like, shape (m,)

        Returns
        -------
        ndarray, shape (m, R C)
        """
        bu, bv = self.u.at(np.asarray(u, dtype=np.float64)), self.v.at(np.asarray(v, dtype=np.float64))
        return np.einsum("mr,mc->mrc", bu, bv).reshape(bu.shape[0], -1)

    def iso_u(self, u0: float) -> Array:
        """The map from the grid to the CVs of the iso-line ``u = u_0`` (a ``v``-basis curve).

        Returns
        -------
        ndarray, shape (C, R C)
            ``iso_u(u0) @ P.reshape(R C, dim)`` are the iso-line's ``C`` CVs.
        """
        row = self.u.at(np.array([u0]))[0]
        return np.kron(row[None, :], np.eye(self.v.count))

    def evaluate(self, cvs: Array, u: Array, v: Array) -> Array:
        """``S(u_i, v_j)`` on a grid; ``cvs`` shape (R, C, dim), result (len(u), len(v), dim)."""
        bu, bv = self.u.at(np.asarray(u, dtype=np.float64)), self.v.at(np.asarray(v, dtype=np.float64))
        return np.einsum("ir,jc,rcd->ijd", bu, bv, cvs)


def animate(track: Track, keys: Array, t: Array) -> Array:
    """CV grids at times ``t``: every CV on its own trajectory.

    Parameters
    ----------
    keys : ndarray, shape (K, R, C, dim)
    t : array_like, shape (m,)

    Returns
    -------
    ndarray, shape (m, R, C, dim)
    """
    k = keys.shape[0]
    values = trajectory.interpolate(track, keys.reshape(k, -1), np.asarray(t, dtype=np.float64))
    return values.reshape((-1, *keys.shape[1:]))
