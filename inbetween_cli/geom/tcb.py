"""Kochanek–Bartels (TCB) tangents as linear maps of the keys.

Kochanek & Bartels, "Interpolating Splines with Local Tension, Continuity, and Bias
Control", SIGGRAPH '84, eqs. 8-9 (their convention: continuity ``χ = -1`` gives a
corner). For key ``k`` with chords ``Δ₋ = ρ_k - ρ_{k-1}`` and ``Δ₊ = ρ_{k+1} - ρ_k``:

.. math::

    D^{out}_k = \\frac{(1-τ)(1+χ)(1+β)}{2} Δ₋ + \\frac{(1-τ)(1-χ)(1-β)}{2} Δ₊

    D^{in}_k = \\frac{(1-τ)(1-χ)(1+β)}{2} Δ₋ + \\frac{(1-τ)(1+χ)(1-β)}{2} Δ₊

The thesis (§5.7) prints these with the continuity terms swapped relative to its own
naming; we follow the 1984 paper (docs/theory.md, "Kochanek–Bartels (TCB)"). For unevenly spaced keys,
with ``N₋ = t_k - t_{k-1}`` and ``N₊ = t_{k+1} - t_k``, the outgoing tangent is scaled by
``2 N₊ / (N₋ + N₊)`` and the incoming one by ``2 N₋ / (N₋ + N₊)`` (the paper's step-size
adjustment). Catmull–Rom is TCB with ``τ = χ = β = 0``.

End keys have one chord only; their tangent comes from the end condition:

- ``natural``: zero second derivative at the end, ``D₀ = (3 Δ - D₁)/2`` on the first
  segment (and its mirror on the last); with two keys the segment is a straight line.
- ``zero-velocity``: ``D = 0``.
- ``cyclic``: there are no end keys. The keys repeat every ``period`` frames (the key
  after the last is the first, ``period`` later), so every key has two chords and the
  formulas above apply with wrapped neighbours: key 0's previous key is key ``K - 1``
  at ``t_{K-1} - period``, the last key's next is key 0 at ``t_0 + period``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: End conditions of a track with a first and a last key.
OPEN_ENDS = ("natural", "zero-velocity")
ENDS = (*OPEN_ENDS, "cyclic")


def neighbours(times: Array, ends: str, period: float | None) -> tuple[Array, Array, Array, Array]:
    """Each key's previous and next key, and the time to each (wrapped when cyclic).

    Returns
    -------
    prev, nxt : ndarray of int, shape (K,)
        Neighbour indices; at the ends of an open track they are the key itself.
    n_prev, n_next : ndarray, shape (K,)
        ``t_k - t_prev`` and ``t_next - t_k``; ``period`` is added across the wrap. Zero at
        the ends of an open track.
    """
    k_count = times.shape[0]
    idx = np.arange(k_count)
    if ends == "cyclic":
        if period is None:
            raise ValueError("cyclic ends need a period")
        prev, nxt = (idx - 1) % k_count, (idx + 1) % k_count
        ext = np.append(times, times[0] + period)
        n_next = ext[idx + 1] - times
        n_prev = n_next[prev]
        return prev, nxt, n_prev, n_next
    prev, nxt = np.maximum(idx - 1, 0), np.minimum(idx + 1, k_count - 1)
    return prev, nxt, times - times[prev], times[nxt] - times


def tangent_maps(
    times: Array,
    tension: Array,
    continuity: Array,
    bias: Array,
    ends: str = "natural",
    period: float | None = None,
) -> tuple[Array, Array]:
    """Outgoing and incoming tangent maps of every key.

    Parameters
    ----------
    times : ndarray, shape (K,)
        Strictly increasing key times.
    tension, continuity, bias : ndarray, shape (K,)
        Per-key ``τ, χ, β``.
    ends : {"natural", "zero-velocity", "cyclic"}
    period : float, optional
        Cycle length in frames (``cyclic`` only), more than ``t_{K-1} - t_0``.

    Returns
    -------
    t_out, t_in : ndarray, shape (K, K)
        ``t_out @ keys`` are the outgoing tangents (per unit of the following
        segment's local time), ``t_in @ keys`` the incoming ones (per unit of the
        preceding segment's local time). With ``cyclic`` ends the segment after the
        last key ends at key 0 (``period`` after it).
    """
    k_count = times.shape[0]
    t_out = np.zeros((k_count, k_count))
    t_in = np.zeros((k_count, k_count))
    if k_count < 2:
        return t_out, t_in
    if ends not in ENDS:
        raise ValueError(f"unknown end condition {ends!r}; expected one of {ENDS}")
    prev, nxt, gaps_prev, gaps_next = neighbours(times, ends, period)
    inner = range(k_count) if ends == "cyclic" else range(1, k_count - 1)
    for k in inner:
        tau, chi, beta = tension[k], continuity[k], bias[k]
        n_prev, n_next = gaps_prev[k], gaps_next[k]
        a_out = (1 - tau) * (1 + chi) * (1 + beta) / 2 * (2 * n_next / (n_prev + n_next))
        b_out = (1 - tau) * (1 - chi) * (1 - beta) / 2 * (2 * n_next / (n_prev + n_next))
        a_in = (1 - tau) * (1 - chi) * (1 + beta) / 2 * (2 * n_prev / (n_prev + n_next))
        b_in = (1 - tau) * (1 + chi) * (1 - beta) / 2 * (2 * n_prev / (n_prev + n_next))
        # a · (ρ_k - ρ_prev) + b · (ρ_next - ρ_k); with two cyclic keys prev = next, so add
        for row, a, b in ((t_out, a_out, b_out), (t_in, a_in, b_in)):
            row[k, prev[k]] -= a
            row[k, k] += a - b
            row[k, nxt[k]] += b
    if ends in ("zero-velocity", "cyclic"):
        return t_out, t_in
    last = k_count - 1
    chord_first = np.zeros(k_count)
    chord_first[[0, 1]] = [-1.0, 1.0]
    chord_last = np.zeros(k_count)
    chord_last[[last - 1, last]] = [-1.0, 1.0]
    if k_count == 2:
        t_out[0] = chord_first
        t_in[1] = chord_last
    else:
        t_out[0] = (3 * chord_first - t_in[1]) / 2
        t_in[last] = (3 * chord_last - t_out[last - 1]) / 2
    return t_out, t_in
