"""``contact``: two curves touch somewhere, wherever that is on each frame (the real Mickey's nose, §7.4).

Residual: the minimum distance between the curves, in px, at exact closest points:
each curve is sampled at :data:`CONTACT_SAMPLES` parameters per segment, the
:data:`CANDIDATES` closest sampled pairs are refined by Newton's method on the squared
distance ``f(u, v) = |a(u) − b(v)|²`` with the curves' exact first and second
derivatives (at most :data:`NEWTON_STEPS` steps, each kept only when it lowers ``f``,
until a step is below :data:`STEP_DONE`, the parameters kept inside the curves' ranges), and the smallest is the distance. With
``tangent: true`` a second part measures the angle, in degrees, between the two
tangents at those closest points (as lines: 0 and 180° are both tangent).

An inequality-like condition on where the curves are, not a linear map of the CVs:
only measured.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ...geom.basis import CurveBasis
from ..criteria import Criterion
from ..words import FIX_INEQUALITY, NOT_LINEAR
from .base import Array, NoParams, Part, expands, register

if TYPE_CHECKING:
    from ..evaluate import Evaluator
    from ..parts import Builder

#: Parameters sampled per segment of each curve before refining.
CONTACT_SAMPLES = 32
#: Closest sampled pairs refined by Newton's method.
CANDIDATES = 4
#: Newton steps per candidate.
NEWTON_STEPS = 12


#: A Newton step in ``u`` and ``v`` below this has converged (parameters are ``O(segments)``).
STEP_DONE = 1e-13
#: Binomial coefficients ``C(q, i)`` by degree ``q`` (up to 16).
_BINOMIAL = [np.array([comb(q, i) for i in range(q + 1)], dtype=np.float64) for q in range(17)]
#: Times searched at once (bounds memory: ``BATCH × samples_a × samples_b`` distances).
BATCH = 32


class _Pieces:
    """One curve at ``m`` times as Bézier pieces, evaluated at a few parameters per time at once.

    Hand-written because the closest-point search evaluates a few points per time,
    dozens of times (and ``--repair`` measures often): a basis row per point
    (:meth:`~inbetween_cli.geom.basis.CurveBasis.at`) cost 0.5 ms each, 97 % of a
    repaired contact's time; the exact Bézier pieces
    (:attr:`~inbetween_cli.geom.basis.CurveBasis.bezier_pieces`) and Bernstein
    polynomials give the same points and derivatives, for every time at once.
    """

    def __init__(self, basis: CurveBasis, cvs: Array) -> None:
        d, segs = basis.degree, basis.segments
        self.closed, self.segs = basis.closed, segs
        m = cvs.shape[0]
        ctrl = np.einsum("rn,mnd->mrd", basis.bezier_pieces, cvs).reshape(m, segs, d + 1, -1)
        #: Bézier CVs of each piece and of its first and second derivatives (hodographs).
        self.ctrl = (ctrl, d * np.diff(ctrl, axis=2), d * (d - 1) * np.diff(ctrl, n=2, axis=2))
        self.rows = np.arange(m)[:, None]

    def clamp(self, u: Array) -> Array:
        """Parameters kept inside the curve: wrapped when closed, clipped when open."""
        top = float(self.segs)
        return np.mod(u, top) if self.closed else np.clip(u, 0.0, top)

    def at(self, u: Array, order: int) -> Array:
        """The ``order``-th derivative (0, 1, 2) at global parameters ``u`` (m, k); shape (m, k, dim)."""
        return self.jet(u, order + 1)[order]

    def jet(self, u: Array, orders: int = 3) -> list[Array]:
        """The point and derivatives up to order ``orders − 1`` at ``u`` (m, k); each (m, k, dim)."""
        seg = np.minimum(np.floor(u).astype(np.int64), self.segs - 1)
        s = (u - seg)[..., None]
        out = []
        for order in range(orders):
            ctrl = self.ctrl[order][self.rows, seg]  # (m, k, q + 1, dim), q = d - order
            q = ctrl.shape[2] - 1
            if q < 0:
                out.append(np.zeros((*u.shape, ctrl.shape[3])))
                continue
            j = np.arange(q + 1)
            weights = _BINOMIAL[q][: q + 1] * s**j * (1.0 - s) ** (q - j)  # (m, k, q + 1)
            out.append(np.einsum("mkj,mkjd->mkd", weights, ctrl))
        return out


def closest_many(ba: CurveBasis, ca: Array, bb: CurveBasis, cb: Array) -> tuple[Array, Array, Array]:
    """The closest points of two curves at each of ``m`` times: ``(distance, u, v)``, each (m,).

    Parameters
    ----------
    ba, bb : CurveBasis
    ca, cb : ndarray, shape (m, n, dim)
        The curves' CVs at each time.
    """
    out = [_closest_batch(ba, ca[k : k + BATCH], bb, cb[k : k + BATCH]) for k in range(0, ca.shape[0], BATCH)]
    if not out:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    return tuple(np.concatenate(x) for x in zip(*out, strict=True))  # type: ignore[return-value]


def _closest_batch(ba: CurveBasis, ca: Array, bb: CurveBasis, cb: Array) -> tuple[Array, Array, Array]:
    """:func:`closest_many` on one batch of times."""
    m = ca.shape[0]
    pa_, pb_ = _Pieces(ba, ca), _Pieces(bb, cb)
    ua = np.linspace(0.0, ba.segments, ba.segments * CONTACT_SAMPLES + 1)
    ub = np.linspace(0.0, bb.segments, bb.segments * CONTACT_SAMPLES + 1)
    pa, pb = (
        pa_.at(np.broadcast_to(ua, (m, ua.shape[0])), 0),
        pb_.at(np.broadcast_to(ub, (m, ub.shape[0])), 0),
    )
    d2 = np.sum((pa[:, :, None, :] - pb[:, None, :, :]) ** 2, axis=3).reshape(m, -1)
    flat = np.argsort(d2, axis=1, kind="stable")[:, :CANDIDATES]  # (m, C), ranked
    i, j = np.divmod(flat, ub.shape[0])
    u, v, f = ua[i], ub[j], np.take_along_axis(d2, flat, axis=1)
    alive = np.ones(u.shape, dtype=bool)
    for _ in range(NEWTON_STEPS):  # every candidate at once; each stops at its first step that does not help
        if not alive.any():
            break
        a0, a1, a2 = pa_.jet(u)
        b0, b1, b2 = pb_.jet(v)
        g = a0 - b0
        gu, gv = 2 * np.sum(g * a1, axis=2), -2 * np.sum(g * b1, axis=2)
        huu = 2 * (np.sum(a1 * a1, axis=2) + np.sum(g * a2, axis=2))
        huv = -2 * np.sum(a1 * b1, axis=2)
        hvv = 2 * (np.sum(b1 * b1, axis=2) - np.sum(g * b2, axis=2))
        det = huu * hvv - huv * huv
        with np.errstate(divide="ignore", invalid="ignore"):
            su = (hvv * gu - huv * gv) / det
            sv = (huu * gv - huv * gu) / det
        ok = alive & (det != 0) & np.isfinite(su) & np.isfinite(sv)
        nu = pa_.clamp(np.where(ok, u - su, u))
        nv = pb_.clamp(np.where(ok, v - sv, v))
        nf = np.sum((pa_.at(nu, 0) - pb_.at(nv, 0)) ** 2, axis=2)
        better = ok & (nf < f)
        u, v, f = np.where(better, nu, u), np.where(better, nv, v), np.where(better, nf, f)
        alive = better & (np.maximum(np.abs(su), np.abs(sv)) > STEP_DONE)  # a step this small: converged
    best = np.argmin(f, axis=1)[:, None]  # the first among equals, as the candidates were ranked
    pick = lambda x: np.take_along_axis(x, best, axis=1)[:, 0]  # noqa: E731
    return np.sqrt(pick(f)), pick(u), pick(v)


#: The last single-time search: ``--repair`` asks for the same CVs twice in a row (a step's
#: trial, then the next step's base), and a search costs about 10 ms.
_LAST: dict[tuple[CurveBasis, CurveBasis, bytes, bytes], tuple[float, float, float]] = {}


def closest(ba: CurveBasis, ca: Array, bb: CurveBasis, cb: Array) -> tuple[float, float, float]:
    """The closest points of two curves at one time, ``ca`` and ``cb`` (n, dim): ``(distance, u, v)``."""
    key = (ba, bb, np.ascontiguousarray(ca).tobytes(), np.ascontiguousarray(cb).tobytes())
    found = _LAST.get(key)
    if found is None:
        d, u, v = closest_many(ba, ca[None], bb, cb[None])
        found = float(d[0]), float(u[0]), float(v[0])
        _LAST.clear()
        _LAST[key] = found
    return found


@dataclass(frozen=True, kw_only=True)
class ContactPart(Part[NoParams]):
    """Curves ``a`` and ``b`` touch: their minimum distance is 0 (px)."""

    kind = "contact"
    unit = "px"
    glyph = "closest"
    tangent: ClassVar[bool] = False
    a: str
    b: str

    @property
    def curves(self) -> tuple[str, ...]:
        """``a`` and ``b``, without repeats."""
        return tuple(dict.fromkeys((self.a, self.b)))

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """The scene's point tolerance."""
        return point_tolerance

    def params(self, ev: Evaluator) -> NoParams:
        """Nothing is inferred."""
        return NoParams()

    def closest_at(self, ev: Evaluator, idx: slice | Array) -> tuple[Array, Array, Array]:
        """``(distance, u, v)`` at each time of ``idx``; each shape (m,)."""
        ra, rb = ev.rig.curves[self.a], ev.rig.curves[self.b]
        ca, cb = ev.cvs_at(self.a, idx), ev.cvs_at(self.b, idx)
        if ca.shape[0] == 1:
            d, u, v = closest(ra.basis, ca[0], rb.basis, cb[0])
            return np.array([d]), np.array([u]), np.array([v])
        return closest_many(ra.basis, ca, rb.basis, cb)

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """The minimum distance at each time; shape (m,)."""
        return self.closest_at(ev, idx)[0]

    def repair_residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """``a(u) − b(v)`` at the first row's closest points ``(u, v)``, held for every row; (m, dim).

        Its length is the residual on the first row. The other rows are the solver's
        small moves of the first: the distance at the closest points is a minimum, so
        its derivative is that of the gap at the points held (the envelope theorem),
        and one closest-point search serves the whole batch.
        """
        ra, rb = ev.rig.curves[self.a], ev.rig.curves[self.b]
        ca, cb = ev.cvs_at(self.a, idx), ev.cvs_at(self.b, idx)
        _, u, v = closest(ra.basis, ca[0], rb.basis, cb[0])
        row_a, row_b = ra.basis.at(np.array([u]))[0], rb.basis.at(np.array([v]))[0]
        return np.einsum("n,mnd->md", row_a, ca) - np.einsum("n,mnd->md", row_b, cb)

    def linear(self, ev: Evaluator, params: NoParams) -> Criterion:
        """Never: the touching points move along the curves."""
        return Criterion(
            False,
            "the curves can part or cross between keys: touching is not kept by interpolation",
            FIX_INEQUALITY,
            detail="contact holds wherever the curves touch, at points that move along them: not a linear "
            f"map of the CVs ({NOT_LINEAR})",
        )


#: Default tolerance of a contact's tangent part, in degrees (see its ``default_tolerance``).
CONTACT_ANGLE_TOLERANCE = 2.0


@register
@dataclass(frozen=True, kw_only=True)
class ContactTangentPart(ContactPart):
    """At the closest points of ``a`` and ``b``, their tangents are parallel (degrees)."""

    kind = "contact-tangent"
    unit = "degrees"
    tangent = True

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """Two degrees: where two curves touch, the tangent there is known only coarsely.

        Two curves touching tangentially have closest points that slide along them: a
        shape difference ``ε`` moves the contact by about ``sqrt(ε / κ)`` (``κ`` the
        curvature), so the tangents at the closest points agree only to about ``sqrt(ε κ)``
        radians. Two cubic Bézier circles (radius 25 and 80, radial error 0.027 %) touching
        exactly meet at 0.86°; the angle kind's 6e-05° would call every drawn contact broken
        at its keys. Two degrees is below what the eye sees at a contact.
        """
        return CONTACT_ANGLE_TOLERANCE

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """The angle between the tangents at the closest points, as lines (0..90°); shape (m,)."""
        ra, rb = ev.rig.curves[self.a], ev.rig.curves[self.b]
        ca, cb = ev.cvs_at(self.a, idx), ev.cvs_at(self.b, idx)
        _, u, v = self.closest_at(ev, idx)
        da = _Pieces(ra.basis, ca).at(u[:, None], 1)[:, 0, :2]
        db = _Pieces(rb.basis, cb).at(v[:, None], 1)[:, 0, :2]
        na, nb = np.linalg.norm(da, axis=1), np.linalg.norm(db, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            cos = np.abs(np.sum(da * db, axis=1)) / (na * nb)
        return np.where((na == 0) | (nb == 0), np.nan, np.degrees(np.arccos(np.minimum(cos, 1.0))))


register(ContactPart)


@expands("contact")
def _contact(builder: Builder, c: Any) -> list[ContactPart]:
    name = f"contact: {c.a.curve} touches {c.b.curve}"
    parts = [
        ContactPart(
            label=name,
            tolerance=builder.tol(ContactPart, c.tolerance, ContactPart.unit),
            a=c.a.curve,
            b=c.b.curve,
        )
    ]
    if c.tangent:
        parts.append(
            ContactTangentPart(
                label=f"{name}, tangent",
                tolerance=builder.tol(ContactTangentPart, None, ContactTangentPart.unit),
                a=c.a.curve,
                b=c.b.curve,
            )
        )
    return parts
