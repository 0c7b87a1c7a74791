"""``angle``: the angle between the tangents ``a'`` and ``b'`` is ``degrees``.

Residual ``| ∠(a', b') − θ |`` in degrees (180 where a tangent is zero). An angle is not
a linear map, but in 2D its restricted form ``a' = σ Rot(φ) b'`` (the first key's
rotation ``φ`` and magnitude ratio ``σ``) is one: when that form holds at every key,
the part is linear (docs/theory.md; Hardock 1989, §4.9).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import copysign, radians
from math import degrees as to_degrees
from typing import TYPE_CHECKING, Any

import numpy as np

from ...geom import shapes
from ..criteria import Criterion
from ..words import NOT_LINEAR, at_t, fmt, primed
from .base import RESTRICTED_NEAR, Array, LinearMap, PairPart, expands, register
from .tangent import tangent_floor, zero_tangent_note

if TYPE_CHECKING:
    from ...timeline import Rig
    from ..evaluate import Evaluator
    from ..parts import Builder
    from ..where import Where

#: Fix of an angle whose restricted form fails.
FIX_ANGLE = (
    "keep the turn and length ratio of a' to b' the same at every key (then `inbetween snap` makes it "
    "exact); otherwise it cannot be guaranteed by the theorem: an angle is not linear in the CVs; "
    "it is only measured"
)
#: Fix of an angle between 3D tangents.
FIX_ANGLE_3D = "cannot be guaranteed by the theorem: an angle between 3D tangents is not linear in the CVs; it is only measured"

#: Tolerance of angles, in degrees: about 1e-6 radians.
ANGLE_TOLERANCE = 6e-5


@dataclass(frozen=True)
class AngleParams:
    """``floor`` (zero magnitude), ``sigma`` ``|a'|/|b'|`` and signed ``phi`` (2D only) at the first key."""

    floor: float
    sigma: float
    phi: float | None


@dataclass(frozen=True)
class AngleSnap:
    """Snap's plan: the parameters, and whether the keys are near the restricted form."""

    params: AngleParams
    restricted: bool


@register
@dataclass(frozen=True, kw_only=True)
class AnglePart(PairPart[AngleParams]):
    """``∠(a', b') = degrees``."""

    kind = "angle"
    unit = "degrees"
    glyph = "directions"
    order: int = 1
    degrees: float = 0.0

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """:data:`ANGLE_TOLERANCE`."""
        return ANGLE_TOLERANCE

    @classmethod
    def between(
        cls, builder: Builder, a: Where, b: Where, degrees: float, override: float | None, primary: str
    ) -> AnglePart:
        """``∠(a', b') = degrees``; ``primary``: unit of ``override``."""
        label = f"angle: between {primed(a.text)} and {primed(b.text)} = {degrees:g}°"
        return cls(label=label, tolerance=builder.tol(cls, override, primary), a=a, b=b, degrees=degrees)

    def params(self, ev: Evaluator) -> AngleParams:
        """The floor, ``σ = |a'|/|b'|`` and ``φ`` = signed angle from ``b'`` to ``a'`` at the first key."""
        floor = tangent_floor(ev, self, 1)
        i = ev.first_key(self.curves)
        ea, eb = ev.side(self.a, 1, i), ev.side(self.b, 1, i)
        phi = float(shapes.signed_angle(ea, eb)[0]) if ea.shape[1] == 2 else None
        nb = float(np.linalg.norm(eb))
        return AngleParams(floor, float(np.linalg.norm(ea)) / nb if nb > 0 else 1.0, phi)

    def residual(self, ev: Evaluator, idx: slice | Array, params: AngleParams) -> Array:
        """``|∠(a', b') − θ|``; shape (m,)."""
        angle = shapes.unsigned_angle(ev.side(self.a, 1, idx), ev.side(self.b, 1, idx))
        return np.nan_to_num(np.degrees(np.abs(angle - radians(float(self.degrees)))), nan=180.0)

    def linear(self, ev: Evaluator, params: AngleParams) -> Criterion:
        """Linear when the restricted form ``a' = σ Rot(φ) b'`` holds at every key (2D)."""
        if ev.rig.curves[self.a.curve].dim != 2:
            return Criterion(
                False,
                "an angle between 3D tangents is not kept by interpolation",
                FIX_ANGLE_3D,
                detail="not a linear map of the CVs; only the 2D restricted form a' = σ·Rot(φ)·b' is checked "
                f"({NOT_LINEAR})",
            )
        keys = ev.key_index(self.curves)
        ea, eb = ev.side(self.a, 1, keys), ev.side(self.b, 1, keys)
        phi, sigma = float(params.phi), params.sigma  # type: ignore[arg-type]  # 2D: phi is set
        target = sigma * eb @ shapes.rotation(phi).T
        size = np.maximum(
            np.maximum(np.linalg.norm(ea, axis=1), np.linalg.norm(target, axis=1)), params.floor
        )
        r = np.linalg.norm(ea - target, axis=1) / size
        worst = int(np.argmax(r))
        form = f"a' = σ·Rot(φ)·b' with σ={fmt(sigma)}, φ={fmt(to_degrees(phi))}° from the first key"
        if r[worst] <= radians(self.tolerance):  # a relative error: the tolerance in radians
            return Criterion(
                True,
                f"the turn ({fmt(to_degrees(phi))}°) and length ratio ({fmt(sigma)}) between the two tangents "
                "are the same at every key: kept by interpolation",
                detail=f"restricted form {form} holds at every key: a linear map",
            )
        return Criterion(
            False,
            "an angle is not kept by interpolation, and here the turn or length ratio between the two "
            f"tangents changes between keys (at {at_t(ev.times[keys][worst])})",
            FIX_ANGLE,
            detail=f"an angle is not a linear map of the CVs; its restricted form {form} fails at "
            f"{at_t(ev.times[keys][worst])} (rotation or magnitude ratio changes; relative error {fmt(r[worst])}) "
            f"({NOT_LINEAR})",
        )

    def linear_map(self, ev: Evaluator, params: AngleParams) -> LinearMap | None:
        """The restricted form ``a' − σ Rot(φ) b' = 0`` (2D)."""
        if params.phi is None:
            return None
        return self.pair_map(ev, params.sigma * shapes.rotation(params.phi), None)

    def key_note(self, ev: Evaluator, idx: Array, params: AngleParams) -> str:
        """A zero tangent has no direction, so no angle."""
        return zero_tangent_note(
            ev,
            self,
            idx,
            1,
            params.floor,
            params.sigma,
            True,
            "no angle is defined there (it counts as 180°)",
        )

    def snappable(self, rig: Rig) -> bool:
        """At fixed parameters, between 2D tangents."""
        return not self.moving and rig.curves[self.a.curve].dim == 2

    def prepare_snap(self, ev: Evaluator, params: AngleParams) -> AngleSnap:
        """Whether every key is within :data:`RESTRICTED_NEAR` of the restricted form."""
        keys = ev.key_index(self.curves)
        ea, eb = ev.side(self.a, 1, keys), ev.side(self.b, 1, keys)
        target = params.sigma * eb @ shapes.rotation(float(params.phi or 0.0)).T
        size = np.maximum(np.linalg.norm(ea, axis=1), 1e-300)
        near = bool(np.all(np.linalg.norm(ea - target, axis=1) / size <= RESTRICTED_NEAR))
        return AngleSnap(params, near)

    def snap_target(self, plan: object, rig: Rig, t: float) -> tuple[Array, Array]:
        """Near the restricted form: ``a' = σ Rot(±θ) b'`` with the first key's σ and sign.

        Else this key's own sign and length of ``a'``, turned to exactly θ from ``b'``.
        """
        assert isinstance(plan, AngleSnap)
        row, eb = self.snap_sides(rig, t)
        if plan.restricted:
            phi = copysign(radians(float(self.degrees)), plan.params.phi or 1.0)
            return row, plan.params.sigma * (shapes.rotation(phi) @ eb)
        ea = row @ rig.curves[self.a.curve].cvs(np.array([t]))[0]
        turn = shapes.signed_angle(ea[None, :2], eb[None, :2])[0] or 1.0
        phi = copysign(radians(float(self.degrees)), turn)
        length = float(np.linalg.norm(eb))
        return row, (float(np.linalg.norm(ea)) / length if length else 0.0) * (shapes.rotation(phi) @ eb)


@expands("angle")
def _angle(builder: Builder, c: Any) -> list[AnglePart]:
    return [
        AnglePart.between(
            builder, builder.where(c.a), builder.where(c.b), c.degrees, c.tolerance, AnglePart.unit
        )
    ]
