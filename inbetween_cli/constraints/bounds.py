"""Exact bounds: a part's largest residual over continuous time, not only at samples (§7.2).

With a linear trajectory method every CV is a polynomial in ``t`` between consecutive
key times (:mod:`~inbetween_cli.geom.polytime`), so on every *piece* of the scene's time
range (cut at every key time of the part's curves, every key time of a moving
parameter, and every time a moving parameter crosses a joint of its curve) each side
of a part is a polynomial too:

- at a fixed parameter, ``a(t) = R · X(t)``: the degree of the CVs ``X``;
- at a moving parameter (linear in ``t`` on the piece, in one segment), ``a(t) =
  R(u(t)) · X(t)``: that degree plus the basis degree minus the derivative order.

Each side is computed at Chebyshev points of the piece from the weight polynomials
(``X(t) = W(t) @ keys``) and interpolated (:func:`~inbetween_cli.geom.polytime.fit`,
which checks the fit on more times); products are interpolated the same way at
``2 d + 1`` points, which is exact for a product of degree ``2 d``
(:func:`product`). The residuals then come from polynomials whose extrema are exact
(:mod:`~inbetween_cli.geom.polymax`).

Each kind gives its own bound (:meth:`~.kinds.base.Part.bound`): a kind whose residual
comes from such polynomials says, per piece, where it can be largest (its *peaks*) and
:func:`exact_bound` does the rest; this module names no kind and imports none. The
point, distance, area and derivative kinds have exact bounds; angles, inclusion and
contact do not (the default: ``None``). Any part with a curve on a nonlinear method
(``clamped``) has none either: :func:`part_bound` returns ``None`` and the caller
reports the sampled maximum with ``exact: false``.

Before the first key and after the last, CVs hold: the pieces there are constants.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.typing import NDArray

from ..geom import polymax, polytime
from ..geom.polytime import TimePoly
from ..geom.trajectory import Track
from ..timeline import Rig
from .evaluate import Evaluator
from .where import Where

if TYPE_CHECKING:
    from .kinds.base import Part

Array = NDArray[np.float64]

#: Where a part's residual can be largest on one piece ``[lo, hi]`` (besides its ends):
#: ``peaks(rig, lo, hi)``. May raise :class:`ValueError` (a fit that fails its check, a
#: denominator that vanishes): the part then has no exact bound.
Peaks = Callable[[Rig, float, float], list[float]]


@dataclass(frozen=True)
class Bound:
    """The largest residual of a part over ``[t₀, t₁]`` and a time ``t`` where it is reached.

    ``value`` is in the part's unit; ``exact`` says it comes from exact extrema of
    polynomials (else it is a sampled maximum).
    """

    value: float
    t: float
    exact: bool


#: Each piece is also measured this fraction of its width inside its ends: at a joint
#: crossed by a moving parameter a derivative may jump, and its limit from inside the
#: piece (not reached at the joint itself) is the supremum there.
INSIDE = 1e-12


def part_bound(ev: Evaluator, part: Part[Any], params: Any, span: tuple[float, float]) -> Bound | None:
    """The exact bound of ``part`` over the times ``span = (t₀, t₁)``, or ``None`` when there is none.

    The part's kind gives it (:meth:`~.kinds.base.Part.bound`), asked only when every
    curve of the part is on a linear method (else the CVs are no polynomials in ``t``:
    ``None``) and ``t₀ < t₁``. Over a single time the residual there is the bound, for
    every kind.

    Parameters
    ----------
    ev : Evaluator
        Gives the rig (curves, tracks, keys).
    part : Part
    params : object
        ``part.params(ev)``.
    span : (float, float)
        The scene's time range, ``t₀ <= t₁``.

    Returns
    -------
    Bound or None
        ``None`` for kinds without an exact bound (angle, inside, outside), for a curve
        on a nonlinear method, or when a fit fails its check.
    """
    if any(not ev.rig.curves[c].track.linear for c in part.curves):
        return None
    lo, hi = float(span[0]), float(span[1])
    if hi <= lo:
        return Bound(float(residual_at(ev.rig, part, params, np.array([lo]))[0]), lo, True)
    return part.bound(ev, params, (lo, hi))


def exact_bound(
    ev: Evaluator, part: Part[Any], params: Any, span: tuple[float, float], peaks: Peaks
) -> Bound | None:
    """A kind's exact bound over ``span`` (``t₀ < t₁``) from where it ``peaks`` on each piece.

    The polynomials locate the times where the residual can be largest (per piece:
    its ends and the kind's ``peaks``); the value is the part's own
    :meth:`~.kinds.base.Part.residual` there, in its unit, so the bound is a value the
    residual reaches and at least every sampled one. ``None`` when ``peaks`` raises
    :class:`ValueError`.
    """
    times = candidates(ev.rig, part, span, peaks)
    if times is None:
        return None
    values = residual_at(ev.rig, part, params, times)
    i = int(np.argmax(values))  # earliest among equals (times are sorted), or the first NaN
    return Bound(float(values[i]), float(times[i]), True)


def candidates(rig: Rig, part: Part[Any], span: tuple[float, float], peaks: Peaks) -> Array | None:
    """Sorted times of ``span`` where the residual of ``part`` is largest on some piece, or ``None``.

    For every piece: its ends, just inside its ends (:data:`INSIDE`), and the times
    ``peaks`` gives. ``None`` when ``peaks`` raises :class:`ValueError`.
    """
    lo, hi = float(span[0]), float(span[1])
    sides = tuple(w for w, _ in part.sides)
    found: list[float] = []
    try:
        for a, b in polytime.pieces(breaks(rig, sides, part.curves, (lo, hi)), lo, hi):
            found += [a, b, a + INSIDE * (b - a), b - INSIDE * (b - a)]
            found += peaks(rig, a, b)
    except ValueError:
        # A fit that fails its check (PolyFitError), or a ratio whose denominator reaches 0
        # inside a piece (a tangent that vanishes with a zero floor): no exact bound, and the
        # caller falls back to the sampled maximum (exact false).
        return None
    return np.unique(np.clip(np.asarray(found, dtype=np.float64), lo, hi))


def residual_at(rig: Rig, part: Part[Any], params: Any, times: Array) -> Array:
    """The part's own residual at ``times`` (shape (m,)); shape (m,).

    Measured on the part's curves alone (a rig of those), not on every curve of the scene.
    """
    from .detect import detect  # detection imports the kinds, which import this module

    mine = Rig({c: rig.curves[c] for c in part.curves})
    ev = Evaluator(mine, np.arange(times.shape[0], dtype=np.int64), times, samples=0)
    return detect(ev, [part], [params])[0].frame_residuals


# --- pieces and sides ---------------------------------------------------------------------


def breaks(
    rig: Rig, sides: tuple[Where, ...], curves: tuple[str, ...], span: tuple[float, float] | None = None
) -> Array:
    """Times where a side may stop being one polynomial: keys, moving keys, joint crossings.

    A cyclic track's keys repeat every period: within ``span`` they break at ``t + n · period``
    too (every cycle's keys and the wrap at ``t₀ + period``).
    """
    out: list[float] = []
    for c in curves:
        track = rig.curves[c].track
        out += list(track.times)
        if track.cyclic and span is not None and track.period is not None:
            knots = track.segment_times
            n0 = int(np.floor((span[0] - knots[-1]) / track.period))
            n1 = int(np.ceil((span[1] - knots[0]) / track.period))
            for n in range(n0, n1 + 1):
                out += [float(k) for k in knots + n * track.period]
    for w in sides:
        if w.moving is None:
            continue
        out += [p[0] for p in w.moving]
        for (t0, u0), (t1, u1) in zip(w.moving, w.moving[1:], strict=False):
            if u1 == u0:
                continue
            for j in range(int(np.floor(min(u0, u1))) + 1, int(np.ceil(max(u0, u1)))):
                out.append(t0 + (j - u0) / (u1 - u0) * (t1 - t0))
    return np.asarray(out, dtype=np.float64)


def cv_poly(rig: Rig, curve: str, lo: float, hi: float) -> tuple[TimePoly, int]:
    """CVs of ``curve`` on ``[lo, hi]`` (coefficients (d + 1, n, dim)) and their degree ``d``."""
    c = rig.curves[curve]
    w = _weight_poly(c.track, lo, hi)
    assert w is not None  # linear tracks only (checked by part_bound)
    return TimePoly(lo, hi, np.einsum("jk,knd->jnd", w.coef, c.keys)), w.degree


@lru_cache(maxsize=4096)
def _weight_poly(track: Track, lo: float, hi: float) -> TimePoly | None:
    """:func:`~.polytime.weight_poly`, once per track and piece (curves share tracks)."""
    return polytime.weight_poly(track, lo, hi)


def side_values(rig: Rig, where: Where, order: int, x: TimePoly, t: Array) -> Array:
    """``where``'s point (or derivative of ``order``) at times ``t`` from the CV polynomial ``x``; (m, dim)."""
    rows = where.rows(rig.curves[where.curve].basis, t, order)
    return np.einsum("mn,mnd->md", rows, x(t))


def side_poly(rig: Rig, where: Where, order: int, lo: float, hi: float) -> TimePoly:
    """``where``'s point (or derivative) on ``[lo, hi]`` as a polynomial; coefficients (d + 1, dim)."""
    x, deg = cv_poly(rig, where.curve, lo, hi)
    if where.moving is None:  # a fixed row: the CVs' polynomial, combined (no fit)
        basis = rig.curves[where.curve].basis
        row = basis.matrix(np.array([where.seg]), np.array([where.local]), order)[0]
        return TimePoly(lo, hi, np.einsum("n,jnd->jd", row, x.coef))
    deg += max(rig.curves[where.curve].basis.degree - order, 0)
    return polytime.fit(lambda t: side_values(rig, where, order, x, t), lo, hi, deg)


def product(
    fn: Callable[..., Array], polys: tuple[TimePoly, ...], deg: int, factor: float = 1.0
) -> Chebyshev:
    """The scalar polynomial ``fn(*values)`` (a quadratic form, of degree ``deg``) on the polys' interval.

    Its fit is checked relative to ``(factor · Σ |coefficients|)²``, a bound on the
    square of the polys' values (``|T_j| ≤ 1``): a squared gap between nearly equal
    sides is round-off at that scale, not a misfit. ``factor`` covers what ``fn``
    multiplies the values by (``σ``, a matrix, an offset).
    """
    lo, hi = polys[0].lo, polys[0].hi
    size = factor * sum(float(np.abs(p.coef).sum()) for p in polys)
    return polytime.fit(lambda t: fn(*(p(t) for p in polys)), lo, hi, deg, size * size).scalar()


def extrema(p: Chebyshev, lo: float, hi: float) -> list[float]:
    """Where ``p`` is smallest and largest on ``[lo, hi]``."""
    return [polymax.minimize(p, (lo, hi))[1], polymax.maximize(p, (lo, hi))[1]]


def norm1(matrix: tuple[tuple[float, ...], ...] | None) -> float:
    """``Σ |M_ij|`` (0 without a matrix): a bound on how much ``M`` scales a vector."""
    return float(np.abs(np.array(matrix, dtype=np.float64)).sum()) if matrix is not None else 0.0
