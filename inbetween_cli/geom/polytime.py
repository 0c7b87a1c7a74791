"""Weights of a linear trajectory method as exact polynomials in time, interval by interval.

With a linear method (:data:`~.trajectory.LINEAR_METHODS`) every CV is
``x(t) = W(t) @ keys``, and between two consecutive key times each weight is a
polynomial in ``t`` of a degree read off the method (:func:`degree`):

=================================  ======  ===========
method                             plain   with ease
=================================  ======  ===========
step                               0       0
linear                             1       3
catmull-rom, tcb, natural          3       9
=================================  ======  ===========

The ease remap (:func:`~.trajectory.ease`) is a cubic Hermite in local time, so it
multiplies the degree by 3 (a cubic of a cubic is of degree 9). Before the first key
and after the last the CVs hold: degree 0.

The polynomials are found without reading the method's internals: ``W`` is evaluated by
:func:`~.trajectory.weights` at ``d + 1`` Chebyshev points of the interval and
interpolated in the Chebyshev basis of ``x = 2 (t − lo)/(hi − lo) − 1`` (the
Vandermonde matrix ``T_j(x_i)`` at Chebyshev points has condition number ``√2``,
whatever ``d``), then checked against ``W`` on :data:`CHECK_POINTS` more times; a
misfit beyond :data:`FIT_TOLERANCE` raises :class:`PolyFitError`. The nonlinear
``clamped`` method has no weights: :func:`weight_poly` returns ``None`` for it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as C
from numpy.polynomial import polynomial as P
from numpy.typing import NDArray

from . import trajectory
from .trajectory import Track

Array = NDArray[np.float64]

#: Largest misfit allowed between a fitted polynomial and the values it reproduces,
#: relative to the largest value (weights are O(1)); interpolation at Chebyshev points
#: of an exact polynomial of degree ≤ 9 reproduces it to ~1e-15.
FIT_TOLERANCE = 1e-12
#: Extra times where every fit is checked: the midpoints of this many equal parts, so
#: the ends, where a ``step`` jumps, are not among them (a fit is of the interval's
#: inside; its value at an end is the limit from inside).
CHECK_POINTS = 33


class PolyFitError(ValueError):
    """The values are not a polynomial of the stated degree on the interval."""


@dataclass(frozen=True, eq=False)
class TimePoly:
    """Values that are a polynomial in time on ``[lo, hi]``, in the Chebyshev basis.

    ``f(t) = Σ_j coef[j] T_j(x)`` with ``x = 2 (t − lo)/(hi − lo) − 1``.

    Attributes
    ----------
    lo, hi : float
        The interval, ``lo < hi``.
    coef : ndarray, shape (d + 1, ...)
        Chebyshev coefficients; trailing axes are the values' shape.
    """

    lo: float
    hi: float
    coef: Array

    @property
    def degree(self) -> int:
        """``d``."""
        return int(self.coef.shape[0]) - 1

    def __call__(self, t: Array) -> Array:
        """Values at times ``t`` (shape (m,)); shape (m, ...)."""
        x = to_unit(np.asarray(t, dtype=np.float64), self.lo, self.hi)
        values = C.chebval(x, self.coef)  # shape (..., m)
        return np.moveaxis(np.asarray(values, dtype=np.float64), -1, 0)

    def scalar(self) -> C.Chebyshev:
        """A scalar polynomial as a :class:`numpy.polynomial.Chebyshev` on domain ``[lo, hi]``."""
        if self.coef.ndim != 1:
            raise ValueError(f"not a scalar polynomial: coefficients of shape {self.coef.shape}")
        return C.Chebyshev(self.coef, domain=[self.lo, self.hi])

    def monomial(self) -> Array:
        """Coefficients ``c`` (shape (d + 1, ...)) with ``f(t) = Σ_j c[j] (t − lo)^j``.

        Worse conditioned than :attr:`coef` (the power basis on a long interval); for
        reading, not for computing maxima.
        """
        flat = self.coef.reshape(self.coef.shape[0], -1)
        half = (self.hi - self.lo) / 2.0
        out = np.empty_like(flat)
        for i in range(flat.shape[1]):
            in_x = np.asarray(
                C.cheb2poly(flat[:, i]), dtype=np.float64
            )  # power series in x = (t - lo)/half - 1
            in_s = _compose(in_x, -1.0, 1.0 / half)[: flat.shape[0]]
            out[:, i] = np.pad(in_s, (0, flat.shape[0] - in_s.shape[0]))
        return out.reshape(self.coef.shape)


def _compose(c: Array, a: float, b: float) -> Array:
    """Power series of ``Σ c_j (a + b y)^j`` in ``y`` (Horner on polynomials)."""
    out = np.zeros(1)
    for cj in c[::-1]:
        out = P.polyadd(P.polymul(out, [a, b]), [cj])
    return np.asarray(out, dtype=np.float64)


def to_unit(t: Array, lo: float, hi: float) -> Array:
    """``x = 2 (t − lo)/(hi − lo) − 1``: ``[lo, hi]`` onto ``[−1, 1]``."""
    return 2.0 * (t - lo) / (hi - lo) - 1.0


def nodes(count: int, lo: float, hi: float) -> Array:
    """``count`` Chebyshev points of the first kind in ``(lo, hi)``, increasing; shape (count,)."""
    x = -np.cos((2.0 * np.arange(count) + 1.0) * np.pi / (2.0 * count))
    return lo + (x + 1.0) * (hi - lo) / 2.0


def fit(values: Callable[[Array], Array], lo: float, hi: float, deg: int, scale: float = 0.0) -> TimePoly:
    """The polynomial of degree ``deg`` through ``values`` at Chebyshev points of ``[lo, hi]``.

    Parameters
    ----------
    values : callable
        ``values(t)`` for times ``t`` (shape (m,)) gives an array of shape (m, ...).
    lo, hi : float
        ``lo < hi``.
    deg : int
        The exact degree of ``values`` on ``[lo, hi]``, as the caller knows it.
    scale : float, optional
        Magnitude the misfit is relative to, when larger than the values' own: a
        squared gap of two nearly equal sides is round-off of the sides' size.

    Raises
    ------
    PolyFitError
        ``values`` differs from the fit at :data:`CHECK_POINTS` times of ``[lo, hi]``
        by more than :data:`FIT_TOLERANCE` relative to its largest magnitude (or ``scale``).

    Notes
    -----
    The nodes and check times lie inside ``(lo, hi)``: the fit is of ``values`` on the
    open interval, and at an end it gives the limit from inside (a ``step`` track's
    weight at a key is the next interval's).
    """
    if not hi > lo:
        raise ValueError(f"empty interval [{lo!r}, {hi!r}]")
    deg = max(int(deg), 0)
    t = nodes(deg + 1, lo, hi)
    v = np.asarray(values(t), dtype=np.float64)
    vander = C.chebvander(to_unit(t, lo, hi), deg)  # (deg+1, deg+1), condition √2
    coef = np.asarray(np.linalg.solve(vander, v.reshape(deg + 1, -1)), dtype=np.float64).reshape(v.shape)
    poly = TimePoly(float(lo), float(hi), coef)
    check = lo + (hi - lo) * (np.arange(CHECK_POINTS) + 0.5) / CHECK_POINTS
    want = np.asarray(values(check), dtype=np.float64)
    scale = max(float(np.abs(want).max(initial=0.0)), float(np.abs(v).max(initial=0.0)), scale, 1e-300)
    miss = float(np.abs(poly(check) - want).max(initial=0.0))
    if not miss <= FIT_TOLERANCE * scale:
        raise PolyFitError(
            f"not a polynomial of degree {deg} on [{lo:g}, {hi:g}]: misfit {miss:.3g} (relative {miss / scale:.3g})"
        )
    return poly


def eased(track: Track) -> bool:
    """Whether any key of the track eases in or out."""
    return any(track.ease_in) or any(track.ease_out)


def degree(track: Track, lo: float, hi: float) -> int:
    """Degree of the weights on ``[lo, hi]``, an interval inside one key interval (or outside the keys).

    Read off the method (see the module's table): 0 for ``step``, for one key, and
    outside the keys; 1 for ``linear``; 3 for the cubic methods; times 3 when the
    track eases (the remap is a cubic in local time).

    Raises
    ------
    ValueError
        The method is not linear in the data (``clamped``).
    """
    if not track.linear:
        raise ValueError(f"method {track.method!r} is not linear in the data")
    times = track.times
    outside = not track.cyclic and (hi <= times[0] or lo >= times[-1])  # a cyclic track loops: no hold
    if track.method == "step" or len(times) == 1 or outside:
        return 0
    base = 1 if track.method == "linear" else 3
    return base * 3 if eased(track) else base


def weight_poly(track: Track, lo: float, hi: float) -> TimePoly | None:
    """``W(t)`` on ``[lo, hi]`` as a polynomial; ``None`` for a nonlinear method.

    Parameters
    ----------
    track : Track
    lo, hi : float
        An interval inside one key interval ``[t_k, t_{k+1}]`` of the track, or before
        its first key, or after its last (see :func:`pieces`).

    Returns
    -------
    TimePoly, coefficients of shape (d + 1, K), or None
        ``W(t) = Σ_j coef[j] T_j(x)``: row ``W(t)`` of :func:`~.trajectory.weights`.

    Raises
    ------
    PolyFitError
        ``[lo, hi]`` straddles a key (the weights are piecewise there).
    """
    if not track.linear:
        return None
    return fit(lambda t: trajectory.weights(track, t), lo, hi, degree(track, lo, hi))


def pieces(breaks: Array, lo: float, hi: float) -> list[tuple[float, float]]:
    """``[lo, hi]`` cut at the ``breaks`` inside it: consecutive ``(a, b)`` with ``a < b``.

    An empty list when ``hi <= lo``.
    """
    if not hi > lo:
        return []
    inner = np.asarray(breaks, dtype=np.float64)
    inner = inner[(inner > lo) & (inner < hi)]
    cuts = np.unique(np.concatenate([[lo], inner, [hi]]))
    return [(float(a), float(b)) for a, b in zip(cuts[:-1], cuts[1:], strict=True) if b > a]
