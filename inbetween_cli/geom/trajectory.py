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

Cyclic ends
-----------
With ``ends="cyclic"`` the motion repeats every ``period`` frames: the key after the
last is the first again, at ``t_0 + period``, so there is one more segment (from the
last key back to the first) and no end key. Every method uses the wrapped
neighbours (``tcb``/``catmull-rom`` tangents, ``clamped`` slopes), ``natural`` solves
the periodic spline (its system is cyclic tridiagonal), and a time ``t`` is evaluated
at ``t_0 + ((t - t_0) mod period)`` instead of being held. The weights stay linear in
the keys and sum to one, and value and velocity are continuous across the loop point
(``natural``: the second derivative too).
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
    period : float or None
        Cycle length in frames, for ``ends="cyclic"`` only (required there): more than
        ``times[-1] - times[0]``, so the segment from the last key back to the first
        has positive length.
    """

    times: tuple[float, ...]
    method: str = "tcb"
    ends: str = "natural"
    tension: tuple[float, ...] = field(default=())
    continuity: tuple[float, ...] = field(default=())
    bias: tuple[float, ...] = field(default=())
    ease_in: tuple[float, ...] = field(default=())
    ease_out: tuple[float, ...] = field(default=())
    period: float | None = None

    def __post_init__(self) -> None:
        if self.ends == "cyclic":
            if self.period is None:
                raise ValueError("cyclic ends need a period")
            if not self.period > self.times[-1] - self.times[0]:
                raise ValueError(
                    f"the period {self.period:g} must be more than the keys' span "
                    f"{self.times[-1] - self.times[0]:g}"
                )
        elif self.period is not None:
            raise ValueError(f"a period applies to cyclic ends only, not {self.ends!r}")

    @property
    def cyclic(self) -> bool:
        """Whether the track loops (``ends="cyclic"``)."""
        return self.ends == "cyclic"

    @property
    def segment_times(self) -> Array:
        """Start and end times of the segments: the key times, then ``t_0 + period`` if cyclic."""
        times = np.asarray(self.times, dtype=np.float64)
        if self.cyclic:
            assert self.period is not None
            return np.append(times, times[0] + self.period)
        return times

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
        a, r = natural_system(np.asarray(self.times, dtype=np.float64), self.ends, self.period)
        e: Array = np.asarray(np.linalg.solve(a, r), dtype=np.float64)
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


def wrap(track: Track, t: Array) -> Array:
    """Sample times of a cyclic track brought into its first cycle ``[t_0, t_0 + period)``.

    Other tracks' times are returned as they are. Exact for whole frames: frame
    ``f + period`` maps to the same time as frame ``f``.
    """
    t = np.asarray(t, dtype=np.float64)
    if not track.cyclic:
        return t
    assert track.period is not None
    t0 = track.times[0]
    u = t0 + np.mod(t - t0, track.period)
    # mod of a tiny negative number can round up to the period itself
    return np.where(u >= t0 + track.period, t0, u)


def next_key(track: Track, seg: IntArray) -> IntArray:
    """The key each segment ends at: ``seg + 1``, or key 0 after a cyclic track's last key."""
    return (seg + 1) % len(track.times) if track.cyclic else seg + 1


def locate(times: Array, t: Array, track: Track) -> tuple[IntArray, Array]:
    """Segment and eased local time of each sample time (held outside the keys, or wrapped).

    Returns
    -------
    seg : ndarray of int, shape (m,)
        Index of the segment's first key, in ``[0, K - 2]`` (``[0, K - 1]`` when cyclic:
        segment ``K - 1`` runs from the last key back to the first).
    s : ndarray, shape (m,)
        Local time in ``[0, 1]`` after easing.
    """
    t = wrap(track, t)
    ends = track.segment_times if track.cyclic else times
    seg = np.clip(np.searchsorted(ends, t, side="right") - 1, 0, ends.shape[0] - 2)
    s = np.clip((t - ends[seg]) / (ends[seg + 1] - ends[seg]), 0.0, 1.0)
    if track.ease_in or track.ease_out:
        s = ease(s, track.param("ease_out")[seg], track.param("ease_in")[next_key(track, seg)])
    return seg.astype(np.int64), s


def natural_system(times: Array, ends: str, period: float | None = None) -> tuple[Array, Array]:
    """The global cubic spline's system ``A M = R ρ`` for second derivatives ``M``.

    Row ``k`` (interior) is ``h₋ M_{k-1} + 2(h₋ + h₊) M_k + h₊ M_{k+1} =
    6((ρ_{k+1} - ρ_k)/h₊ - (ρ_k - ρ_{k-1})/h₋)``. End rows: ``M = 0`` for
    ``natural``; zero first derivative for ``zero-velocity``. ``cyclic``: every row is
    interior, with indices modulo ``K`` and the wrapped interval ``t_0 + period -
    t_{K-1}`` (the periodic spline; ``A`` is cyclic tridiagonal and strictly
    diagonally dominant, so it is regular for any ``K ≥ 2``).

    Returns
    -------
    a, r : ndarray, shape (K, K)
    """
    k_count = times.shape[0]
    a = np.zeros((k_count, k_count))
    r = np.zeros((k_count, k_count))
    if ends == "cyclic":
        if period is None:
            raise ValueError("cyclic ends need a period")
        h = np.diff(np.append(times, times[0] + period))
        for k in range(k_count):
            prev, nxt = (k - 1) % k_count, (k + 1) % k_count
            hp, hn = h[prev], h[k]
            # with two keys prev = next: add, do not overwrite
            for col, av, rv in ((prev, hp, 6 / hp), (k, 2 * (hp + hn), -6 / hp - 6 / hn), (nxt, hn, 6 / hn)):
                a[k, col] += av
                r[k, col] += rv
        return a, r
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
    a, _ = natural_system(np.asarray(track.times), track.ends, track.period)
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
        idx = np.clip(np.searchsorted(times, wrap(track, t), side="right") - 1, 0, k_count - 1)
        w[m, idx] = 1.0
        return w
    seg, s = locate(times, t, track)
    nxt = next_key(track, seg)
    if track.method == "linear":
        w = np.zeros((t.shape[0], k_count))
        np.add.at(w, (m, seg), 1.0 - s)
        np.add.at(w, (m, nxt), s)
        return w
    if track.method == "natural":
        if k_count == 2 and track.ends == "natural":
            return weights(Track(track.times, "linear", ease_in=track.ease_in, ease_out=track.ease_out), t)
        e = track.natural_operator  # M = E @ ρ, solved once per track
        ends = track.segment_times
        h = (ends[seg + 1] - ends[seg])[:, None]
        b = s[:, None]
        lo = 1.0 - b
        w = h**2 / 6.0 * ((lo**3 - lo) * e[seg] + (b**3 - b) * e[nxt])
        np.add.at(w, (m, seg), lo[:, 0])
        np.add.at(w, (m, nxt), b[:, 0])
        return w
    if track.method == "catmull-rom":
        zeros = np.zeros(k_count)
        t_out, t_in = tcb.tangent_maps(times, zeros, zeros, zeros, track.ends, track.period)
    else:
        t_out, t_in = tcb.tangent_maps(
            times,
            track.param("tension"),
            track.param("continuity"),
            track.param("bias"),
            track.ends,
            track.period,
        )
    return hermite.weights(seg, s, t_out, t_in, nxt)


def clamped_tangents(track: Track, keys: Array) -> tuple[Array, Array]:
    """Non-overshooting tangents, per coordinate (nonlinear in the data).

    Slopes in time units: the average of the neighbouring chord slopes ``δ``, set to
    zero where ``δ`` changes sign (an extremum stays a flat key), scaled by ``1 - τ``
    and then limited to ``3 min(|δ₋|, |δ₊|)`` (Fritsch–Carlson), so no tension makes it
    overshoot. End keys use the end condition, with the same limit; as in ``tcb``, their
    tangents come from the end condition alone, so their tension has no effect. A
    cyclic track has no end keys: every key's slope comes from its wrapped neighbours.

    Parameters
    ----------
    keys : ndarray, shape (K, c)

    Returns
    -------
    d_out, d_in : ndarray, shape (K, c)
        Tangents per unit of local segment time.
    """
    scale = (1.0 - track.param("tension"))[:, None]
    if track.cyclic:
        hn = np.diff(track.segment_times)[:, None]  # segment k: key k to key k + 1 (wrapped)
        hi = np.diff(np.concatenate([keys, keys[:1]]), axis=0) / hn
        hp, lo = np.roll(hn, 1, axis=0), np.roll(hi, 1, axis=0)
        avg = (lo * hn + hi * hp) / (hp + hn) * scale
        limit = 3.0 * np.minimum(np.abs(lo), np.abs(hi))
        slope = np.where(lo * hi > 0, np.sign(avg) * np.minimum(np.abs(avg), limit), 0.0)
        return slope * hn, slope * hp
    times = np.asarray(track.times, dtype=np.float64)
    h = np.diff(times)[:, None]
    delta = np.diff(keys, axis=0) / h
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
    nxt = next_key(track, seg)
    d_out, d_in = clamped_tangents(track, keys)
    h = hermite.basis(s)
    return h[:, 0:1] * keys[seg] + h[:, 1:2] * keys[nxt] + h[:, 2:3] * d_out[seg] + h[:, 3:4] * d_in[nxt]
