"""Exact time derivatives of the trajectories: ``∂/∂t`` of ``values(t) = W(t) @ keys``.

Every linear method's weights are, inside a segment, polynomials in the eased local
time ``s = e(r)`` with ``r = (t - t_k) / h`` and ``h = t_{k+1} - t_k``; by the chain rule

.. math:: \\frac{∂W}{∂t} = \\frac{∂W}{∂s} \\, e'(r) \\, \\frac{1}{h}

with ``e' = 1`` without easing. ``∂W/∂s`` is written out from the same formulas as
:func:`~inbetween_cli.geom.trajectory.weights`: ``-1, +1`` for ``linear``, the
derivative of the Hermite basis (thesis §2.3) for ``tcb`` and ``catmull-rom``, the
derivative of the cubic-spline form (de Boor, ch. IV) for ``natural``, zero for
``step``. ``clamped`` has no weights; :func:`rates` differentiates its Hermite form
with the data's own tangents. No finite differences: the rates are exact up to
rounding.

At a key time the derivative is the one-sided derivative of the segment that starts
there (at the last key, of the segment that ends there), the side
:func:`~inbetween_cli.geom.trajectory.locate` picks.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..geom import hermite, tcb, trajectory
from ..geom.trajectory import Track

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def hermite_rate_basis(s: Array) -> Array:
    """``d/ds`` of the Hermite basis ``[h1, h2, h3, h4]``; shape (m, 4)."""
    s = np.asarray(s, dtype=np.float64)
    power = np.stack([3.0 * s**2, 2.0 * s, np.ones_like(s), np.zeros_like(s)], axis=1)
    return np.einsum("mj,ij->mi", power, hermite.HERMITE)


def _segments(track: Track, t: Array) -> tuple[IntArray, IntArray, Array, Array]:
    """Segment, its end key, eased local time ``s`` and ``ds/dt`` of each sample time."""
    times = np.asarray(track.times, dtype=np.float64)
    period = getattr(track, "period", None)
    ends = times if period is None else np.append(times, times[0] + period)
    if period is not None:
        t = trajectory.wrap(track, t)
    seg = np.clip(np.searchsorted(ends, t, side="right") - 1, 0, ends.shape[0] - 2).astype(np.int64)
    nxt = (seg + 1) % times.shape[0]
    h = ends[seg + 1] - ends[seg]
    r = np.clip((t - ends[seg]) / h, 0.0, 1.0)
    if not (track.ease_in or track.ease_out):
        return seg, nxt, r, 1.0 / h
    ease_out, ease_in = track.param("ease_out")[seg], track.param("ease_in")[nxt]
    d = hermite_rate_basis(r)
    slope = d[:, 1] + (1.0 - ease_out) * d[:, 2] + (1.0 - ease_in) * d[:, 3]
    return seg, nxt, trajectory.ease(r, ease_out, ease_in), slope / h


def rate_weights(track: Track, t: Array) -> Array:
    """``dW/dt``: the time derivative of :func:`~inbetween_cli.geom.trajectory.weights`.

    Parameters
    ----------
    track : Track
        Must use one of :data:`~inbetween_cli.geom.trajectory.LINEAR_METHODS`.
    t : array_like, shape (m,)
        Sample times in frames, within the keys' span (outside, values are held and
        the derivative is zero).

    Returns
    -------
    ndarray, shape (m, K)
        ``R`` with ``d values/dt = R @ keys``; every row sums to zero.
    """
    times = np.asarray(track.times, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    k_count = times.shape[0]
    if track.method not in trajectory.LINEAR_METHODS:
        raise ValueError(f"method {track.method!r} is not linear in the data")
    out = np.zeros((t.shape[0], k_count))
    if k_count == 1 or track.method == "step":
        return out
    cyclic = getattr(track, "period", None) is not None
    if not cyclic:
        held = (t < times[0]) | (t > times[-1])
    else:
        held = np.zeros(t.shape[0], dtype=bool)
    seg, nxt, s, ds_dt = _segments(track, t)
    m = np.arange(t.shape[0])
    method = track.method
    if method == "natural" and k_count == 2 and track.ends == "natural":
        method = "linear"
    if method == "linear":
        np.add.at(out, (m, seg), -1.0)
        np.add.at(out, (m, nxt), 1.0)
    elif method == "natural":
        e = track.natural_operator
        h = (np.diff(np.append(times, times[0] + track.period)) if cyclic else np.diff(times))[seg][:, None]
        b = s[:, None]
        lo = 1.0 - b
        out = h**2 / 6.0 * ((1.0 - 3.0 * lo**2) * e[seg] + (3.0 * b**2 - 1.0) * e[nxt])
        np.add.at(out, (m, seg), -1.0)
        np.add.at(out, (m, nxt), 1.0)
    else:
        zeros = np.zeros(k_count)
        if method == "catmull-rom":
            tension = continuity = bias = zeros
        else:
            tension, continuity, bias = track.param("tension"), track.param("continuity"), track.param("bias")
        if cyclic:
            t_out, t_in = tcb.tangent_maps(times, tension, continuity, bias, track.ends, track.period)
        else:
            t_out, t_in = tcb.tangent_maps(times, tension, continuity, bias, track.ends)
        d = hermite_rate_basis(s)
        out = d[:, 2:3] * t_out[seg] + d[:, 3:4] * t_in[nxt]
        np.add.at(out, (m, seg), d[:, 0])
        np.add.at(out, (m, nxt), d[:, 1])
    out = out * ds_dt[:, None]
    out[held] = 0.0
    return out


def rates(track: Track, keys: Array, t: Array) -> Array:
    """Time derivative of every CV coordinate at times ``t``, for any method.

    The partner of :func:`~inbetween_cli.geom.trajectory.interpolate`.

    Parameters
    ----------
    keys : ndarray, shape (K, c)
    t : array_like, shape (m,)

    Returns
    -------
    ndarray, shape (m, c)
        ``d values / dt`` in units per frame.
    """
    t = np.asarray(t, dtype=np.float64)
    if track.method in trajectory.LINEAR_METHODS:
        return np.einsum("mk,kc->mc", rate_weights(track, t), keys)
    if track.method != "clamped":
        raise ValueError(f"unknown method {track.method!r}; expected one of {trajectory.METHODS}")
    times = np.asarray(track.times, dtype=np.float64)
    if times.shape[0] == 1:
        return np.zeros((t.shape[0], keys.shape[1]))
    seg, nxt, s, ds_dt = _segments(track, t)
    d_out, d_in = trajectory.clamped_tangents(track, keys)
    d = hermite_rate_basis(s)
    out = d[:, 0:1] * keys[seg] + d[:, 1:2] * keys[nxt] + d[:, 2:3] * d_out[seg] + d[:, 3:4] * d_in[nxt]
    out = out * ds_dt[:, None]
    if getattr(track, "period", None) is None:
        out[(t < times[0]) | (t > times[-1])] = 0.0
    return out
