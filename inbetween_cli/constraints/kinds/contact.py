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


def _clamp(basis: CurveBasis, u: float) -> float:
    top = float(basis.segments)
    return float(np.mod(u, top)) if basis.closed else float(np.clip(u, 0.0, top))


def closest(ba: CurveBasis, ca: Array, bb: CurveBasis, cb: Array) -> tuple[float, float, float]:
    """The closest points of two curves: ``(distance, u, v)``.

    Parameters
    ----------
    ba, bb : CurveBasis
    ca, cb : ndarray, shape (n, dim)
        The curves' CVs at one time.
    """
    ua = np.linspace(0.0, ba.segments, ba.segments * CONTACT_SAMPLES + 1)
    ub = np.linspace(0.0, bb.segments, bb.segments * CONTACT_SAMPLES + 1)
    pa, pb = ba.at(ua) @ ca, bb.at(ub) @ cb
    d2 = np.sum((pa[:, None, :] - pb[None, :, :]) ** 2, axis=2)
    flat = np.argsort(d2, axis=None, kind="stable")[:CANDIDATES]
    best = (np.inf, 0.0, 0.0)
    for k in flat:
        i, j = divmod(int(k), d2.shape[1])
        u, v = float(ua[i]), float(ub[j])
        f = float(d2[i, j])
        for _ in range(NEWTON_STEPS):
            a0, a1, a2 = _eval(ba, ca, u)
            b0, b1, b2 = _eval(bb, cb, v)
            g = a0 - b0
            grad = np.array([2 * g @ a1, -2 * g @ b1])
            hess = np.array(
                [[2 * (a1 @ a1 + g @ a2), -2 * (a1 @ b1)], [-2 * (a1 @ b1), 2 * (b1 @ b1 - g @ b2)]]
            )
            try:
                step = np.linalg.solve(hess, grad)
            except np.linalg.LinAlgError:
                break
            if not np.all(np.isfinite(step)):
                break
            nu, nv = _clamp(ba, u - step[0]), _clamp(bb, v - step[1])
            nf = float(np.sum((_eval(ba, ca, nu)[0] - _eval(bb, cb, nv)[0]) ** 2))
            if not nf < f:
                break
            u, v, f = nu, nv, nf
        if f < best[0]:
            best = (f, u, v)
    return float(np.sqrt(best[0])), best[1], best[2]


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
