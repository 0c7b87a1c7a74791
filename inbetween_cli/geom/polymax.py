"""Exact extrema of polynomials (and ratios of polynomials) on a closed interval.

A polynomial ``p`` continuous on ``[lo, hi]`` reaches its maximum at an end or at a
real root of ``p'`` inside. The roots are the eigenvalues of ``p'``'s companion matrix
(the colleague matrix for a Chebyshev series: numpy's ``roots``); those with a real
part in the interval and a small imaginary part (a double root comes out as a complex
pair ``≈ √ε`` apart) are polished by :data:`NEWTON_STEPS` Newton steps on ``p'`` and
kept as candidates with the ends. The maximum is the largest value of ``p`` at the
candidates: every candidate is a time of the interval, so the value is reached (no
overestimate), and no interior extremum is left out.

The functions take any :mod:`numpy.polynomial` series (``Polynomial``,
``Chebyshev``, ...), evaluated in the caller's time (its ``domain`` maps it).
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial._polybase import ABCPolyBase
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Newton steps polishing each root of ``p'``.
NEWTON_STEPS = 4
#: Roots with an imaginary part up to this fraction of the interval's width are
#: candidates (a real double root comes out as a complex pair ~1e-8 apart). A spurious
#: candidate costs one evaluation and cannot raise the maximum: it is a time of the
#: interval.
IMAG_FRACTION = 1e-3
#: Trailing Chebyshev/power coefficients below this fraction of the largest are
#: dropped before root finding (a cubic fitted as a degree-9 series has ~1e-17 ones).
TRIM = 1e-14


def critical_points(p: ABCPolyBase, lo: float, hi: float) -> Array:
    """The ends and the (polished) real roots of ``p'`` in ``[lo, hi]``, sorted; shape (c,)."""
    d = p.deriv()
    scale = float(np.abs(d.coef).max(initial=0.0))
    out = [lo, hi]
    if scale > 0:
        d = d.trim(TRIM * scale)
        if d.degree() >= 1:
            width = hi - lo
            roots = np.asarray(d.roots())
            near = roots[np.abs(np.imag(roots)) <= IMAG_FRACTION * max(width, 1e-300)]
            real = np.real(near)
            real = real[(real >= lo - IMAG_FRACTION * width) & (real <= hi + IMAG_FRACTION * width)]
            dd = d.deriv()
            for x in real:
                x = float(x)
                for _ in range(NEWTON_STEPS):
                    slope = float(dd(x))
                    if slope == 0 or not np.isfinite(slope):
                        break
                    step = float(d(x)) / slope
                    if not np.isfinite(step):
                        break
                    x -= step
                out.append(min(max(x, lo), hi) if np.isfinite(x) else lo)
    return np.unique(np.asarray(out, dtype=np.float64))


def maximize(p: ABCPolyBase, interval: tuple[float, float] = (0.0, 1.0)) -> tuple[float, float]:
    """Maximum of ``p`` on the closed interval and the earliest time it is reached.

    Parameters
    ----------
    p : numpy.polynomial series
    interval : (lo, hi)
        ``lo <= hi``; default ``[0, 1]``.

    Returns
    -------
    value, argmax : float
    """
    lo, hi = float(interval[0]), float(interval[1])
    if hi <= lo:
        return float(p(lo)), lo
    x = critical_points(p, lo, hi)
    v = np.asarray(p(x), dtype=np.float64)
    i = int(np.argmax(v))
    return float(v[i]), float(x[i])


def minimize(p: ABCPolyBase, interval: tuple[float, float] = (0.0, 1.0)) -> tuple[float, float]:
    """Minimum of ``p`` on the closed interval and the earliest time it is reached."""
    value, at = maximize(-p, interval)
    return -value, at


def maximize_sqrt(p: ABCPolyBase, interval: tuple[float, float] = (0.0, 1.0)) -> tuple[float, float]:
    """Maximum of ``√max(p, 0)`` (a length from its square ``p``) and where; ``√`` is increasing."""
    value, at = maximize(p, interval)
    return float(np.sqrt(max(value, 0.0))), at


def maximize_ratio(
    num: ABCPolyBase, den: ABCPolyBase, interval: tuple[float, float] = (0.0, 1.0)
) -> tuple[float, float]:
    """Maximum of ``num / den`` on the interval, where ``den > 0``, and the earliest time.

    The critical points of a ratio are the roots of ``num' den − num den'`` (a
    polynomial), so the maximum is at one of them or at an end, as for a polynomial.

    Raises
    ------
    ValueError
        ``den`` is not positive at a candidate.
    """
    lo, hi = float(interval[0]), float(interval[1])
    if hi <= lo:
        x = np.array([lo])
    else:
        cross = num.deriv() * den - num * den.deriv()
        x = critical_points(cross.integ(), lo, hi)  # the roots of (∫cross)' = cross
    d = np.asarray(den(x), dtype=np.float64)
    if not np.all(d > 0):
        raise ValueError("the denominator is not positive on the interval")
    v = np.asarray(num(x), dtype=np.float64) / d
    i = int(np.argmax(v))
    return float(v[i]), float(x[i])


def real_roots(p: ABCPolyBase, interval: tuple[float, float]) -> Array:
    """Real roots of ``p`` inside the open interval, polished and sorted; shape (r,).

    Where the sign of ``p`` may change: a near-double root may be returned when ``p``
    only touches zero (harmless for splitting an interval).
    """
    lo, hi = float(interval[0]), float(interval[1])
    x = critical_points(p.integ(), lo, hi)
    inside = x[(x > lo) & (x < hi)]
    return np.asarray(inside, dtype=np.float64)
