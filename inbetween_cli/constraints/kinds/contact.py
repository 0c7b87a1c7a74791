"""``contact``: two curves touch somewhere, wherever that is on each frame (the real Mickey's nose, §7.4).

Residual: the minimum distance between the curves, in px, at exact closest points:
each curve is sampled at :data:`CONTACT_SAMPLES` parameters per segment, the
:data:`CANDIDATES` closest sampled pairs are refined by Newton's method on the squared
distance ``f(u, v) = |a(u) − b(v)|²`` with the curves' exact first and second
derivatives (:data:`NEWTON_STEPS` steps, each kept only when it lowers ``f``, the
parameters kept inside the curves' ranges), and the smallest is the distance. With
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


def _eval(basis: CurveBasis, cvs: Array, u: float) -> tuple[Array, Array, Array]:
    """Point, first and second derivative of a curve at ``u``; each shape (dim,)."""
    uu = np.array([u])
    p, d1, d2 = (basis.at(uu, k)[0] @ cvs for k in (0, 1, 2))
    return p, d1, d2


class _Pieces:
    """One curve at one time as Bézier pieces, evaluated at many parameters at once.

    Hand-written because the closest-point search evaluates a few points at a time,
    dozens of times per time measured (and ``--repair`` measures often): building a
    basis row per point (:meth:`~inbetween_cli.geom.basis.CurveBasis.at`) cost 0.5 ms
    each, 97 % of a repaired contact's time; the exact Bézier pieces
    (:attr:`~inbetween_cli.geom.basis.CurveBasis.bezier_pieces`) and Bernstein
    polynomials give the same points and derivatives for a few microseconds.
    """

    def __init__(self, basis: CurveBasis, cvs: Array) -> None:
        d, segs = basis.degree, basis.segments
        self.closed, self.segs, self.d = basis.closed, segs, d
        ctrl = (basis.bezier_pieces @ cvs).reshape(segs, d + 1, -1)
        #: Bézier CVs of each piece and of its first and second derivatives (hodographs).
        self.ctrl = (ctrl, d * np.diff(ctrl, axis=1), d * (d - 1) * np.diff(ctrl, n=2, axis=1))

    def clamp(self, u: Array) -> Array:
        """Parameters kept inside the curve: wrapped when closed, clipped when open."""
        top = float(self.segs)
        return np.mod(u, top) if self.closed else np.clip(u, 0.0, top)

    def at(self, u: Array, order: int) -> Array:
        """The ``order``-th derivative (0, 1, 2) at global parameters ``u`` (m,); shape (m, dim)."""
        seg = np.minimum(np.floor(u).astype(np.int64), self.segs - 1)
        s = (u - seg)[:, None]
        ctrl = self.ctrl[order][seg]  # (m, k + 1, dim), k = d - order
        k = ctrl.shape[1] - 1
        if k < 0:
            return np.zeros((u.shape[0], ctrl.shape[2]))
        j = np.arange(k + 1)
        weights = np.array([comb(k, i) for i in j]) * s**j * (1.0 - s) ** (k - j)  # (m, k + 1)
        return np.einsum("mj,mjd->md", weights, ctrl)


def closest(ba: CurveBasis, ca: Array, bb: CurveBasis, cb: Array) -> tuple[float, float, float]:
    """The closest points of two curves: ``(distance, u, v)``.

    Parameters
    ----------
    ba, bb : CurveBasis
    ca, cb : ndarray, shape (n, dim)
        The curves' CVs at one time.
    """
    pa_, pb_ = _Pieces(ba, ca), _Pieces(bb, cb)
    ua = np.linspace(0.0, ba.segments, ba.segments * CONTACT_SAMPLES + 1)
    ub = np.linspace(0.0, bb.segments, bb.segments * CONTACT_SAMPLES + 1)
    pa, pb = pa_.at(ua, 0), pb_.at(ub, 0)
    d2 = np.sum((pa[:, None, :] - pb[None, :, :]) ** 2, axis=2)
    flat = np.argsort(d2, axis=None, kind="stable")[:CANDIDATES]
    i, j = np.divmod(flat, d2.shape[1])
    u, v, f = ua[i], ub[j], d2[i, j]
    alive = np.ones(u.shape[0], dtype=bool)
    for _ in range(NEWTON_STEPS):  # every candidate at once; each stops at its first step that does not help
        if not alive.any():
            break
        a0, a1, a2 = (pa_.at(u, k) for k in (0, 1, 2))
        b0, b1, b2 = (pb_.at(v, k) for k in (0, 1, 2))
        g = a0 - b0
        gu, gv = 2 * np.sum(g * a1, axis=1), -2 * np.sum(g * b1, axis=1)
        huu = 2 * (np.sum(a1 * a1, axis=1) + np.sum(g * a2, axis=1))
        huv = -2 * np.sum(a1 * b1, axis=1)
        hvv = 2 * (np.sum(b1 * b1, axis=1) - np.sum(g * b2, axis=1))
        det = huu * hvv - huv * huv
        with np.errstate(divide="ignore", invalid="ignore"):
            su = (hvv * gu - huv * gv) / det
            sv = (huu * gv - huv * gu) / det
        ok = alive & (det != 0) & np.isfinite(su) & np.isfinite(sv)
        nu = pa_.clamp(np.where(ok, u - su, u))
        nv = pb_.clamp(np.where(ok, v - sv, v))
        nf = np.sum((pa_.at(nu, 0) - pb_.at(nv, 0)) ** 2, axis=1)
        better = ok & (nf < f)
        u, v, f = np.where(better, nu, u), np.where(better, nv, v), np.where(better, nf, f)
        alive = better
    best = int(np.argmin(f))  # the first among equals, as the candidates were ranked
    return float(np.sqrt(f[best])), float(u[best]), float(v[best])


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

    def closest_at(self, ev: Evaluator, idx: slice | Array) -> list[tuple[float, float, float]]:
        """``(distance, u, v)`` at each time of ``idx``."""
        ra, rb = ev.rig.curves[self.a], ev.rig.curves[self.b]
        ca, cb = ev.cvs_at(self.a, idx), ev.cvs_at(self.b, idx)
        return [closest(ra.basis, ca[i], rb.basis, cb[i]) for i in range(ca.shape[0])]

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """The minimum distance at each time; shape (m,)."""
        return np.array([d for d, _, _ in self.closest_at(ev, idx)], dtype=np.float64)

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
        out = np.empty(ca.shape[0])
        for i, (_, u, v) in enumerate(self.closest_at(ev, idx)):
            da = _eval(ra.basis, ca[i], u)[1][:2]
            db = _eval(rb.basis, cb[i], v)[1][:2]
            na, nb = float(np.linalg.norm(da)), float(np.linalg.norm(db))
            if na == 0 or nb == 0:
                out[i] = np.nan
                continue
            cos = abs(float(da @ db)) / (na * nb)
            out[i] = float(np.degrees(np.arccos(min(cos, 1.0))))
        return out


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
