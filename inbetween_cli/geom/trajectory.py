"""Time interpolation of control vertices: the trajectory methods.

Every method except ``clamped`` is linear in the key values: :func:`weights` returns
``W`` (samples × keys) with ``values(t) = W @ keys`` (thesis §5.5, "equality 4").
``W`` depends on key times and per-key parameters only, never on the CVs, and each
row sums to one (constant data is reproduced).

Methods
-------
step
    Hold the last key until the next.
linear
    ``(1 - s) ρ_k + s ρ_{k+1}``.
catmull-rom
    Hermite with ``D_k = (ρ_{k+1} - ρ_{k-1})/2`` (with the step-size adjustment, so it
    equals ``tcb`` with ``τ = χ = β = 0`` on any key spacing).
tcb
    Kochanek–Bartels, see :mod:`.tcb`.
natural
    The global C² cubic spline through all keys in real time (de Boor, ch. IV), solved
    as the linear system ``A M = R ρ`` for the second derivatives ``M`` (thesis
    eq. 5.10); non-local: every key moves every sample.
clamped
    Non-overshooting tangents (Fritsch & Carlson, SIAM J. Numer. Anal. 17, 1980, as in
    the "auto clamped" default of popular animation packages). **Nonlinear in the
    data**: tangents depend on the values through sign and min tests, so it has no
    weights matrix and breaks the inbetweening theorem on purpose.

Local time ``s`` inside a segment can be remapped per key by ease-out (at the
segment's first key) and ease-in (at its last key), see :func:`ease`. Times before the
first key hold the first key, times after the last key hold the last.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from . import hermite, tcb

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

METHODS = ("step", "linear", "catmull-rom", "tcb", "natural", "clamped")
LINEAR_METHODS = ("step", "linear", "catmull-rom", "tcb", "natural")
ENDS = tcb.ENDS


@dataclass(frozen=True)
class Track:
    """Everything that decides how one curve's CVs move in time (no CV positions).

    Attributes
    ----------
    times : tuple of float, length K
        Strictly increasing key times, in frames.
    method, ends : str
    tension, continuity, bias, ease_in, ease_out : tuple of float, length K
    """

    times: tuple[float, ...]
    method: str = "tcb"
    ends: str = "natural"
    tension: tuple[float, ...] = field(default=())
    continuity: tuple[float, ...] = field(default=())
    bias: tuple[float, ...] = field(default=())
    ease_in: tuple[float, ...] = field(default=())
    ease_out: tuple[float, ...] = field(default=())

    def param(self, name: str) -> Array:
        """Per-key parameter ``name`` as an array, zeros when not given."""
        values = getattr(self, name)
        return np.asarray(values if values else [0.0] * len(self.times), dtype=np.float64)

    @cached_property
    def natural_operator(self) -> Array:
        """``E`` with ``M = E @ ρ``: the ``natural`` system solved once per track.

        ``A M = R ρ`` (:func:`natural_system`) depends on the key times and end
        condition only, so it is solved once, here, and every call of
        :func:`weights` reuses it (thesis eq. 5.11). Shape (K, K), read-only.
        """
        a, r = natural_system(np.asarray(self.times, dtype=np.float64), self.ends)
        e = np.linalg.solve(a, r)
        e.setflags(write=False)
        return e

    @property
    def linear(self) -> bool:
        """Whether the method claims to be linear (the checker verifies it numerically)."""
        return self.method in LINEAR_METHODS


def ease(s: Array, ease_out: Array, ease_in: Array) -> Array:
    """Remap local time with a monotone cubic: ``e(0) = 0``, ``e(1) = 1``.

    ``e'(0) = 1 - ease_out`` and ``e'(1) = 1 - ease_in`` (each in ``[0, 1]``): 0 keeps
    time linear, 1 makes the motion start (or stop) at rest. Monotone since both
    slopes lie in ``[0, 1] ⊂ [0, 3]`` (Fritsch–Carlson).
    """
    h = hermite.basis(s)
    return h[:, 1] + (1.0 - ease_out) * h[:, 2] + (1.0 - ease_in) * h[:, 3]


def locate(times: Array, t: Array, track: Track) -> tuple[IntArray, Array]:
    """Segment and eased local time of each sample time (held outside the keys).

    Returns
    -------
    seg : ndarray of int, shape (m,)
        Index of the segment's first key, in ``[0, K - 2]``.
    s : ndarray, shape (m,)
        Local time in ``[0, 1]`` after easing.
    """
    t = np.asarray(t, dtype=np.float64)
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.shape[0] - 2)
    s = np.clip((t - times[seg]) / (times[seg + 1] - times[seg]), 0.0, 1.0)
    if track.ease_in or track.ease_out:
        s = ease(s, track.param("ease_out")[seg], track.param("ease_in")[seg + 1])
    return seg.astype(np.int64), s


def natural_system(times: Array, ends: str) -> tuple[Array, Array]:
    """The global cubic spline's system ``A M = R ρ`` for second derivatives ``M``.

    Row ``k`` (interior) is ``h₋ M_{k-1} + 2(h₋ + h₊) M_k + h₊ M_{k+1} =
    6((ρ_{k+1} - ρ_k)/h₊ - (ρ_k - ρ_{k-1})/h₋)``. End rows: ``M = 0`` for
    ``natural``; zero first derivative for ``zero-velocity``.

    Returns
    -------
    a, r : ndarray, shape (K, K)
    """
    k_count = times.shape[0]
    a = np.zeros((k_count, k_count))
    r = np.zeros((k_count, k_count))
    h = np.diff(times)
    for k in range(1, k_count - 1):
        a[k, [k - 1, k, k + 1]] = [h[k - 1], 2 * (h[k - 1] + h[k]), h[k]]
        r[k, [k - 1, k, k + 1]] = [6 / h[k - 1], -6 / h[k - 1] - 6 / h[k], 6 / h[k]]
    last = k_count - 1
    if ends == "natural":
        a[0, 0] = a[last, last] = 1.0
    elif ends == "zero-velocity":
        # s'(t_0) = (ρ_1-ρ_0)/h_0 - h_0 (2 M_0 + M_1)/6 = 0, and its mirror at the end
        a[0, [0, 1]] = [2 * h[0], h[0]]
        r[0, [0, 1]] = [-6 / h[0], 6 / h[0]]
        a[last, [last - 1, last]] = [h[-1], 2 * h[-1]]
        r[last, [last - 1, last]] = [6 / h[-1], -6 / h[-1]]
    else:
        raise ValueError(f"unknown end condition {ends!r}; expected one of {ENDS}")
    return a, r


def condition_number(track: Track) -> float:
    """Condition number of the method's linear system (1 for local methods)."""
    if track.method != "natural" or len(track.times) < 2:
        return 1.0
    a, _ = natural_system(np.asarray(track.times), track.ends)
    return float(np.linalg.cond(a))


def weights(track: Track, t: Array) -> Array:
    """Weights matrix of a linear method.

    Parameters
    ----------
    track : Track
        Must use one of :data:`LINEAR_METHODS`.
    t : array_like, shape (m,)
        Sample times in frames.

    Returns
    -------
    ndarray, shape (m, K)
        ``W`` with ``values(t) = W @ keys``.
    """
    times = np.asarray(track.times, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    k_count = times.shape[0]
    if track.method not in LINEAR_METHODS:
        raise ValueError(f"method {track.method!r} is not linear in the data")
    if k_count == 1:
        return np.ones((t.shape[0], 1))
    m = np.arange(t.shape[0])
    if track.method == "step":
        w = np.zeros((t.shape[0], k_count))
        idx = np.clip(np.searchsorted(times, t, side="right") - 1, 0, k_count - 1)
        w[m, idx] = 1.0
        return w
    seg, s = locate(times, t, track)
    if track.method == "linear":
        w = np.zeros((t.shape[0], k_count))
        np.add.at(w, (m, seg), 1.0 - s)
        np.add.at(w, (m, seg + 1), s)
        return w
    if track.method == "natural":
        if k_count == 2 and track.ends == "natural":
            return weights(Track(track.times, "linear", ease_in=track.ease_in, ease_out=track.ease_out), t)
        e = track.natural_operator  # M = E @ ρ, solved once per track
        h = (times[seg + 1] - times[seg])[:, None]
        b = s[:, None]
        lo = 1.0 - b
        w = h**2 / 6.0 * ((lo**3 - lo) * e[seg] + (b**3 - b) * e[seg + 1])
        np.add.at(w, (m, seg), lo[:, 0])
        np.add.at(w, (m, seg + 1), b[:, 0])
        return w
    if track.method == "catmull-rom":
        zeros = np.zeros(k_count)
        t_out, t_in = tcb.tangent_maps(times, zeros, zeros, zeros, track.ends)
    else:
        t_out, t_in = tcb.tangent_maps(
            times, track.param("tension"), track.param("continuity"), track.param("bias"), track.ends
        )
    return hermite.weights(seg, s, t_out, t_in)


def clamped_tangents(track: Track, keys: Array) -> tuple[Array, Array]:
    """Non-overshooting tangents, per coordinate (nonlinear in the data).

    Slopes in time units: the average of the neighbouring chord slopes ``δ``, set to
    zero where ``δ`` changes sign (an extremum stays a flat key), scaled by ``1 - τ``
    and then limited to ``3 min(|δ₋|, |δ₊|)`` (Fritsch–Carlson), so no tension makes it
    overshoot. End keys use the end condition, with the same limit; as in ``tcb``, their
    tangents come from the end condition alone, so their tension has no effect.

    Parameters
    ----------
    keys : ndarray, shape (K, c)

    Returns
    -------
    d_out, d_in : ndarray, shape (K, c)
        Tangents per unit of local segment time.
    """
    times = np.asarray(track.times, dtype=np.float64)
    h = np.diff(times)[:, None]
    delta = np.diff(keys, axis=0) / h
    scale = (1.0 - track.param("tension"))[:, None]
    slope = np.zeros_like(keys)
    if keys.shape[0] > 2:
        lo, hi = delta[:-1], delta[1:]
        avg = (lo * h[1:] + hi * h[:-1]) / (h[:-1] + h[1:]) * scale[1:-1]
        limit = 3.0 * np.minimum(np.abs(lo), np.abs(hi))
        inner = np.sign(avg) * np.minimum(np.abs(avg), limit)
        slope[1:-1] = np.where(lo * hi > 0, inner, 0.0)
    if track.ends == "natural":
        first = (3 * delta[0] - slope[1]) / 2 if keys.shape[0] > 2 else delta[0]
        last = (3 * delta[-1] - slope[-2]) / 2 if keys.shape[0] > 2 else delta[-1]
        for i, value, chord in ((0, first, delta[0]), (-1, last, delta[-1])):
            same = value * chord > 0
            slope[i] = np.where(same, np.minimum(np.abs(value), 3 * np.abs(chord)), 0.0) * np.sign(chord)
    d_out = np.zeros_like(keys)
    d_in = np.zeros_like(keys)
    d_out[:-1] = slope[:-1] * h
    d_in[1:] = slope[1:] * h
    return d_out, d_in


def interpolate(track: Track, keys: Array, t: Array) -> Array:
    """Values of every CV coordinate at times ``t``, for any method.

    Parameters
    ----------
    keys : ndarray, shape (K, c)
        Key values, one column per CV coordinate.
    t : array_like, shape (m,)

    Returns
    -------
    ndarray, shape (m, c)
    """
    if track.method in LINEAR_METHODS:
        # einsum, not BLAS: each row's sum runs in one fixed order whatever the number of
        # rows, so a time's values do not depend on which other times are asked for.
        return np.einsum("mk,kc->mc", weights(track, t), keys)
    if track.method != "clamped":
        raise ValueError(f"unknown method {track.method!r}; expected one of {METHODS}")
    times = np.asarray(track.times, dtype=np.float64)
    if times.shape[0] == 1:
        return np.repeat(keys[:1], np.asarray(t).shape[0], axis=0)
    seg, s = locate(times, t, track)
    d_out, d_in = clamped_tangents(track, keys)
    h = hermite.basis(s)
    return (
        h[:, 0:1] * keys[seg] + h[:, 1:2] * keys[seg + 1] + h[:, 2:3] * d_out[seg] + h[:, 3:4] * d_in[seg + 1]
    )
