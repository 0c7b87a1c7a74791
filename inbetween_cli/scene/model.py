"""Pydantic v2 models of the scene file (format version 1).

Models check types and ranges field by field; rules that relate fields (CV counts,
key order, parameters inside a curve) are checked afterwards by
:func:`inbetween_cli.scene.rules.check`, which names the exact field. All models are
frozen and forbid unknown fields, suggesting the closest known name.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator
from pydantic_core import PydanticCustomError

from ..geom.trajectory import ENDS, METHODS
from .colors import parse_color

#: Largest magnitude of a coordinate, key time, knot, parameter or transform entry, and
#: of a canvas side and frame number: far beyond any drawing, and small enough that no
#: product or square the tool computes from these overflows (see the README, Robustness).
LARGEST = 1_000_000_000
Number = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-LARGEST, le=LARGEST)]
Unit = Annotated[float, Field(strict=True, ge=-1.0, le=1.0)]
Ease = Annotated[float, Field(strict=True, ge=0.0, le=1.0)]
Opacity = Annotated[float, Field(strict=True, ge=0.0, le=1.0)]
Cap = Literal["butt", "round", "square"]
Join = Literal["miter", "round", "bevel"]
Method = Literal["step", "linear", "catmull-rom", "tcb", "natural", "clamped"]
Ends = Literal["natural", "zero-velocity", "cyclic"]
assert set(METHODS) == set(Method.__args__) and set(ENDS) == set(Ends.__args__)  # type: ignore[attr-defined]  # a Literal has __args__ at runtime

#: Curve names become SVG ids, so they must be valid XML names without colons.
CURVE_NAME = r"^[A-Za-z_][A-Za-z0-9_.-]*$"


class Model(BaseModel):
    """Base of every scene model: frozen, no NaN/inf, unknown fields rejected."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _known_fields(cls, data: Any) -> Any:
        if isinstance(data, dict):
            allowed = sorted(f.alias or n for n, f in cls.model_fields.items())  # as the file spells them
            for key in data:
                if key not in allowed:
                    close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
                    hint = f"did you mean {close[0]!r}?" if close else "expected one of " + ", ".join(allowed)
                    raise PydanticCustomError(
                        "unknown_field", "unknown field '{field}'; " + hint, {"field": key}
                    )
        return data


def _color(value: Any) -> Any:
    if value is None:
        return None
    if not isinstance(value, str):
        raise PydanticCustomError("color", "expected a colour string such as '#222222'")
    try:
        parse_color(value)
    except ValueError as err:
        raise PydanticCustomError("color", str(err)) from None
    return value


class Canvas(Model):
    """The drawing area, in scene units (one unit is one PNG pixel); y grows downward."""

    width: Annotated[int, Field(strict=True, gt=0, le=LARGEST)] = Field(description="Width in pixels.")
    height: Annotated[int, Field(strict=True, gt=0, le=LARGEST)] = Field(description="Height in pixels.")
    background: str | None = Field("#ffffff", description="Colour, or none for transparent.")

    _bg = field_validator("background", mode="before")(_color)


FrameNumber = Annotated[int, Field(strict=True, ge=-LARGEST, le=LARGEST)]


class Timing(Model):
    """Which frames are written, and how often a new drawing is computed."""

    fps: Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)] = Field(
        24.0, description="Frames per second (recorded in the report; key times are in frames)."
    )
    frames: tuple[FrameNumber, FrameNumber] = Field(description="First and last output frame, inclusive.")
    on: Annotated[int, Field(strict=True, ge=1, le=LARGEST)] = Field(
        1, description="Hold each computed drawing this many frames (2 = on twos)."
    )


Period = Annotated[float, Field(strict=True, gt=0, le=LARGEST, allow_inf_nan=False)]
PERIOD_HELP = (
    "Cycle length in frames, for ends: cyclic only: the motion repeats every period frames, the "
    "first key coming round again at first key + period. Default: the number of frames in "
    "timing.frames (last - first + 1), so frame last + 1 would show frame first's drawing."
)


class Interpolation(Model):
    """How CVs move between keys."""

    method: Method = Field("tcb", description="Trajectory method for every CV.")
    ends: Ends = Field(
        "natural",
        description="End condition at the first and last key; cyclic: the motion loops, the last "
        "key leading on to the first again (see period).",
    )
    period: Period | None = Field(None, description=PERIOD_HELP)


class InterpolationOverride(Model):
    """A curve's override of the scene's interpolation; unset fields inherit."""

    method: Method | None = None
    ends: Ends | None = None
    period: Period | None = Field(None, description=PERIOD_HELP)


class Style(Model):
    """How a curve is drawn."""

    stroke: str | None = Field("#000000", description="Stroke colour, or none.")
    width: Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)] = Field(
        1.0, description="Stroke width in scene units."
    )
    fill: str | None = Field(None, description="Fill colour (closed curves), or none.")
    cap: Cap = Field("butt", description="How open ends of the stroke look (SVG stroke-linecap).")
    join: Join = Field("miter", description="How the stroke turns a corner (SVG stroke-linejoin).")
    opacity: Opacity = Field(
        1.0, description="The whole curve's opacity, multiplying the alpha of its stroke and fill colours."
    )

    _colors = field_validator("stroke", "fill", mode="before")(_color)


class KeyStyle(Model):
    """A key's override of its curve's style; unset fields take the curve's style.

    Between two keys, colours (RGBA components), widths and opacities are interpolated
    linearly in time; ``cap`` and ``join`` hold from the previous key. ``none`` as a
    colour interpolates as the other key's colour with alpha 0.
    """

    stroke: str | None = Field(None, description="Stroke colour at this key, or none.")
    width: Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)] | None = Field(
        None, description="Stroke width at this key."
    )
    fill: str | None = Field(None, description="Fill colour at this key, or none.")
    cap: Cap | None = None
    join: Join | None = None
    opacity: Opacity | None = None

    _colors = field_validator("stroke", "fill", mode="before")(_color)


#: The fields of a key that decide its curve's weights; a curve with ``timing_of`` takes
#: them from the other curve, and its keys give none of them.
TIMING_FIELDS = ("t", "tension", "continuity", "bias", "ease_in", "ease_out")


def _key_schema(schema: dict[str, Any]) -> None:
    # t is required unless the curve has timing_of (the Curve schema says which)
    schema["required"] = [f for f in schema.get("required", []) if f != "t"]


def _curve_schema(schema: dict[str, Any]) -> None:
    # with timing_of: no interpolation and no timing field on a key; without: every key has t
    schema["if"] = {"required": ["timing_of"]}
    schema["then"] = {
        "properties": {
            "interpolation": False,
            "keys": {"items": {"not": {"anyOf": [{"required": [f]} for f in TIMING_FIELDS]}}},
        }
    }
    schema["else"] = {"properties": {"keys": {"items": {"required": ["t"]}}}}


class Key(Model):
    """A curve drawn at one key time."""

    model_config = ConfigDict(json_schema_extra=_key_schema)

    t: Number = Field(
        description="Key time in frames (need not be whole). Not given on a curve with timing_of, "
        "which takes it from the other curve."
    )
    cvs: list[list[Number]] = Field(description="Control vertices, [x, y] or [x, y, z].")
    tension: Unit = Field(0.0, description="Kochanek–Bartels tension τ (1: zero tangents).")
    continuity: Unit = Field(0.0, description="Kochanek–Bartels continuity χ (-1: corner).")
    bias: Unit = Field(0.0, description="Kochanek–Bartels bias β (-1 ahead, 1 behind).")
    ease_in: Ease = Field(0.0, description="Slow down into this key (0 none, 1 stop).")
    ease_out: Ease = Field(0.0, description="Slow start out of this key (0 none, 1 from rest).")
    style: KeyStyle | None = Field(
        None, description="This key's style where it differs from the curve's (interpolated between keys)."
    )


class Curve(Model):
    """A spline curve drawn at a few keys."""

    model_config = ConfigDict(json_schema_extra=_curve_schema)

    basis: Literal["bezier", "bspline", "polyline"] = "bezier"
    degree: Annotated[int, Field(strict=True, ge=1, le=12)] | None = Field(
        None, description="Segment degree; default 3 (1 for polyline)."
    )
    closed: Annotated[bool, Field(strict=True)] = False
    knots: Literal["clamped", "uniform"] | list[Number] | None = Field(
        None,
        description="Open B-splines only: clamped (default, ends interpolate), uniform "
        "(thesis eq. 2.11b) or an explicit knot vector of n + degree + 1 values.",
    )
    style: Style = Style()
    interpolation: InterpolationOverride = InterpolationOverride()
    timing_of: str | None = Field(
        None,
        description="Name of another curve whose timing this one shares: its key times, tension, "
        "continuity, bias and ease, and its interpolation (method, ends, period). This curve's keys "
        "then give cvs (and style) only, one key per key of the other curve, in the same order, and "
        "the two interpolate with the same weights by construction.",
    )
    correspond: Literal["refine", "none"] = Field(
        "none",
        description="refine: keys may have different CV counts (same basis and degree); keys with "
        "fewer segments are refined exactly when the scene is loaded, closed curves aligned.",
    )
    keys: list[Key] = Field(min_length=1)

    @property
    def spline_degree(self) -> int:
        """The degree in effect."""
        if self.degree is not None:
            return self.degree
        return 1 if self.basis == "polyline" else 3


# --- constraints -------------------------------------------------------------------------


class SegmentParam(Model):
    """A point on a curve by segment and local parameter: global ``segment + u``."""

    segment: Annotated[int, Field(strict=True, ge=0)]
    u: Annotated[float, Field(strict=True, ge=0.0, le=1.0)]


Param = Union[Number, Literal["start", "end"], SegmentParam]
PARAM_HELP = "expected a parameter in [0, segments], start, end, {segment: i, u: s} or {time: parameter, ...}"
Positive = Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)]


class CurveRef(Model):
    """A fixed point of a curve, or one that moves between keys (parameter-varying).

    ``at`` is a global parameter in ``[0, segments]``, ``start``, ``end``,
    ``{segment: i, u: s}``, or a mapping from key time to parameter
    (``{0: 0.2, 24: 0.6}``: the parameter moves linearly in time between those keys,
    thesis App. B eq. B.1; never guaranteed).
    """

    curve: str = Field(description="Curve name.")
    at: Param | dict[Annotated[float, Field(allow_inf_nan=False, ge=-LARGEST, le=LARGEST)], Param] = Field(
        description="Where on the curve."
    )

    @field_validator("at", mode="before")
    @classmethod
    def _param_shape(cls, value: Any) -> Any:
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float, str, dict))
            or (isinstance(value, str) and value not in ("start", "end"))
        ):
            raise PydanticCustomError("param", PARAM_HELP + ", got {value}", {"value": repr(value)})
        if isinstance(value, dict) and set(value) != {"segment", "u"}:
            for time, param in value.items():
                if isinstance(param, bool) or not isinstance(param, (int, float, str, dict)):
                    raise PydanticCustomError("param", PARAM_HELP + ", got {value}", {"value": repr(param)})
                if isinstance(time, bool) or not isinstance(time, (int, float, str)):
                    raise PydanticCustomError("param", "key times of a moving parameter are numbers")
        return value


class Transform(Model):
    """An affine map applied to the ``b`` side: ``a = scale · Rot(rotate) · b + translate``.

    Or ``matrix``: a homogeneous ``(dim + 1) × (dim + 1)`` matrix ``M`` with
    ``[a, 1]ᵀ = M [b, 1]ᵀ`` (last row ``0 … 0 1``). ``rotate`` is in degrees,
    counter-clockwise in x-y (clockwise on screen, where y grows downward).
    """

    scale: Number = 1.0
    rotate: Number = 0.0
    translate: list[Number] | None = None
    matrix: list[list[Number]] | None = None


class _Constraint(Model):
    name: str | None = Field(None, description="Name in the report; default kind + index.")
    tolerance: Positive | None = Field(None, description="Tolerance in this kind's unit.")


class PointConstraint(_Constraint):
    """``a`` and ``b`` are the same point (thesis eq. 4.1), optionally through a transform (4.2, 4.4)."""

    kind: Literal["point"]
    a: CurveRef
    b: CurveRef
    transform: Transform | None = None


class TangentConstraint(_Constraint):
    """``a'(u) = scale · b'(v)`` (eq. 4.3, λ = 1); scale inferred from the first key."""

    kind: Literal["tangent"]
    a: CurveRef
    b: CurveRef
    scale: Number | None = None


class DerivativeConstraint(_Constraint):
    """``a^(order)(u) = scale · b^(order)(v)`` (eq. 4.3)."""

    kind: Literal["derivative"]
    order: Annotated[int, Field(strict=True, ge=1, le=12)] = 1
    scale: Number | None = None
    a: CurveRef
    b: CurveRef


class AttachConstraint(_Constraint):
    """Point and tangent (eq. 4.5, Mickey's nose); tangent scale inferred unless given."""

    kind: Literal["attach"]
    a: CurveRef
    b: CurveRef
    scale: Number | None = None


class AngleConstraint(_Constraint):
    """The angle between the tangents ``a'`` and ``b'`` is ``degrees`` (eq. 4.6)."""

    kind: Literal["angle"]
    a: CurveRef
    b: CurveRef
    degrees: Annotated[float, Field(strict=True, ge=0, le=180)]


class DistanceConstraint(_Constraint):
    """``|a - b| = value`` (eq. 4.15); value inferred from the first key."""

    kind: Literal["distance"]
    a: CurveRef
    b: CurveRef
    value: Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)] | None = None


class AreaConstraint(_Constraint):
    """A closed curve's enclosed area is ``value`` (eq. 4.11); inferred from the first key."""

    kind: Literal["area"]
    curve: str
    value: Positive | None = None


class InsideConstraint(_Constraint):
    """Every point of ``curve`` lies inside the closed curve ``of`` (eq. 4.9)."""

    kind: Literal["inside"]
    curve: str
    of: str


class OutsideConstraint(_Constraint):
    """No point of ``curve`` lies inside the closed curve ``of`` (eq. 4.9)."""

    kind: Literal["outside"]
    curve: str
    of: str


class AboveConstraint(_Constraint):
    """No point of ``curve`` goes below ``of`` (an open or closed curve, a line: a floor), measured vertically."""

    kind: Literal["above"]
    curve: str
    of: str = Field(
        description="The floor: at each x it spans, curve's points must have a y no larger than its y "
        "(above, as the canvas is drawn: y grows downward); no constraint outside its x-span."
    )


class BelowConstraint(_Constraint):
    """No point of ``curve`` goes above ``of`` (a ceiling), measured vertically."""

    kind: Literal["below"]
    curve: str
    of: str = Field(
        description="The ceiling: at each x it spans, curve's points must have a y no smaller than its y; "
        "no constraint outside its x-span."
    )


class WholeCurve(Model):
    """A whole curve (no parameter): contact finds where on it the touching point is."""

    curve: str = Field(description="Curve name.")


class ContactConstraint(_Constraint):
    """Curves ``a`` and ``b`` touch somewhere, wherever that is on each frame (the real Mickey's nose)."""

    kind: Literal["contact"]
    a: WholeCurve
    b: WholeCurve
    tangent: bool = Field(
        False, description="Also keep the tangents at the touching points parallel (measured in degrees)."
    )


class CurveRange(Model):
    """A stretch of a curve: the parameters from ``from`` to ``to`` (``to < from`` runs it backwards).

    Each end is a global parameter in ``[0, segments]``, ``start``, ``end`` or
    ``{segment: i, u: s}``. A range on a closed curve does not run past its start.
    """

    curve: str = Field(description="Curve name.")
    from_: Param = Field(alias="from", description="Where the stretch starts (λ = 0).")
    to: Param = Field(description="Where the stretch ends (λ = 1); before from runs it backwards.")

    @field_validator("from_", "to", mode="before")
    @classmethod
    def _param_shape(cls, value: Any) -> Any:
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float, str, dict))
            or (isinstance(value, str) and value not in ("start", "end"))
            or (isinstance(value, dict) and set(value) != {"segment", "u"})
        ):
            raise PydanticCustomError(
                "param",
                "expected a parameter in [0, segments], start, end or {segment: i, u: s}, got {value}",
                {"value": repr(value)},
            )
        return value


class CoincideConstraint(_Constraint):
    """``a``'s stretch lies on ``b``'s, point by point: ``a(λ) = b(λ)`` for λ in [0, 1] along both ranges."""

    kind: Literal["coincide"]
    a: CurveRange
    b: CurveRange


class FilletConstraint(_Constraint):
    """``joiner`` starts on ``a`` and ends on ``b``, tangent to both (eq. 4.8)."""

    kind: Literal["fillet"]
    joiner: str
    a: CurveRef
    b: CurveRef
    degrees: Annotated[float, Field(strict=True, ge=0, le=180)] | None = Field(
        None, description="Optional angle between the tangents of a and b."
    )


class TJunctionConstraint(_Constraint):
    """``b`` (usually a curve's end) lies on ``a``; optional angle between them."""

    kind: Literal["t-junction"]
    a: CurveRef
    b: CurveRef
    degrees: Annotated[float, Field(strict=True, ge=0, le=180)] | None = None


class IntersectionConstraint(_Constraint):
    """``a`` and ``b`` cross at the given points; optional crossing angle."""

    kind: Literal["intersection"]
    a: CurveRef
    b: CurveRef
    degrees: Annotated[float, Field(strict=True, ge=0, le=180)] | None = None


class TwoPointLoopConstraint(_Constraint):
    """``curve`` starts on ``on`` at ``at[0]`` and ends on it at ``at[1]`` (a mug's handle)."""

    kind: Literal["two-point-loop"]
    curve: str
    on: str
    at: tuple[Param, Param]
    degrees: Annotated[float, Field(strict=True, ge=0, le=180)] | None = None


class JoinConstraint(_Constraint):
    """``joiner`` starts on ``a`` and ends on ``b`` (a bridge); optional angles at both ends."""

    kind: Literal["join"]
    joiner: str
    a: CurveRef
    b: CurveRef
    degrees: Annotated[float, Field(strict=True, ge=0, le=180)] | None = None


Constraint = Annotated[
    Union[
        PointConstraint,
        TangentConstraint,
        DerivativeConstraint,
        AttachConstraint,
        AngleConstraint,
        DistanceConstraint,
        AreaConstraint,
        InsideConstraint,
        OutsideConstraint,
        AboveConstraint,
        BelowConstraint,
        ContactConstraint,
        CoincideConstraint,
        FilletConstraint,
        TJunctionConstraint,
        IntersectionConstraint,
        TwoPointLoopConstraint,
        JoinConstraint,
    ],
    Field(discriminator="kind"),
]
CONSTRAINT_KINDS = (
    "point",
    "tangent",
    "derivative",
    "attach",
    "angle",
    "distance",
    "area",
    "inside",
    "outside",
    "above",
    "below",
    "contact",
    "coincide",
    "fillet",
    "t-junction",
    "intersection",
    "two-point-loop",
    "join",
)


# --- surfaces (thesis §7.5) -------------------------------------------------------------


class PatchKey(Model):
    """A surface drawn at one key time: a grid of 3D CVs, rows × columns."""

    t: Number = Field(description="Key time in frames (need not be whole).")
    cvs: list[list[list[Number]]] = Field(
        description="Control vertices as rows of [x, y, z]: the same rows × columns at every key. Rows run "
        "along u, columns along v: S(u, v) = Σ B_r(u) B_c(v) cvs[r][c]."
    )
    tension: Unit = Field(0.0, description="Kochanek–Bartels tension τ (1: zero tangents).")
    continuity: Unit = Field(0.0, description="Kochanek–Bartels continuity χ (-1: corner).")
    bias: Unit = Field(0.0, description="Kochanek–Bartels bias β (-1 ahead, 1 behind).")
    ease_in: Ease = Field(0.0, description="Slow down into this key (0 none, 1 stop).")
    ease_out: Ease = Field(0.0, description="Slow start out of this key (0 none, 1 from rest).")


class PatchStyle(Model):
    """How a surface looks: its mesh's colour, and the wireframe of iso-lines the 2D frames draw."""

    color: str | None = Field(
        "#8899aa",
        description="Base colour of the mesh's material in glTF (.glb) and of the wireframe in the 2D frames, "
        "or none (no material, no wireframe).",
    )
    width: Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)] = Field(
        1.0, description="Stroke width of the wireframe's iso-lines in scene units."
    )
    wireframe: tuple[
        Annotated[int, Field(strict=True, ge=0, le=64)], Annotated[int, Field(strict=True, ge=0, le=64)]
    ] = Field(
        (1, 1),
        description="Iso-lines per segment drawn in u and in v in the 2D frames: [1, 1] at every joint, "
        "[0, 0] none.",
    )

    _colors = field_validator("color", mode="before")(_color)


class PatchPoint(Model):
    """The surface's point at ``(u, v)`` is the curve's point at ``at``."""

    kind: Literal["point"]
    name: str | None = Field(None, description="Name in the report; default kind + index.")
    uv: tuple[Number, Number] = Field(
        description="Where on the surface: (u, v) in [0, rows' segments] × [0, columns' segments]."
    )
    curve: str = Field(description="Curve name (3D CVs).")
    at: Param = Field(description="Where on the curve.")
    tolerance: Positive | None = Field(None, description="Tolerance in scene units.")


class PatchIso(Model):
    """The iso-line ``u = value`` (or ``v = value``) of the surface is the curve, CV for CV.

    The curve has the basis of that direction (kind, degree, CV count, closure). At a
    boundary (``u: start``, ``v: end``) it is the patch's boundary curve.
    """

    kind: Literal["iso"]
    name: str | None = Field(None, description="Name in the report; default kind + index.")
    u: Number | Literal["start", "end"] | None = Field(
        None, description="The iso-line u = this (a curve along v)."
    )
    v: Number | Literal["start", "end"] | None = Field(
        None, description="The iso-line v = this (a curve along u)."
    )
    curve: str = Field(description="Curve name (3D CVs).")
    tolerance: Positive | None = Field(None, description="Tolerance in scene units.")


PatchConstraint = Annotated[Union[PatchPoint, PatchIso], Field(discriminator="kind")]


class Patch(Model):
    """A tensor-product surface drawn at a few keys, every CV on its own trajectory (§7.5)."""

    basis: Literal["bezier", "bspline"] = Field("bezier", description="Basis in both directions.")
    degree: (
        Annotated[int, Field(strict=True, ge=1, le=12)]
        | tuple[
            Annotated[int, Field(strict=True, ge=1, le=12)], Annotated[int, Field(strict=True, ge=1, le=12)]
        ]
    ) = Field(3, description="Degree in u (rows) and v (columns): one number for both, or [du, dv].")
    closed: (
        Annotated[bool, Field(strict=True)]
        | tuple[Annotated[bool, Field(strict=True)], Annotated[bool, Field(strict=True)]]
    ) = Field(False, description="Closed (periodic) in u and in v: one value for both, or [u, v].")
    style: PatchStyle = PatchStyle()
    interpolation: InterpolationOverride = InterpolationOverride()
    keys: list[PatchKey] = Field(min_length=1)
    constraints: list[PatchConstraint] = Field(
        default_factory=list,
        description="Linear ties to curves at fixed parameters: a point, an iso-line or a boundary curve.",
    )

    @property
    def degrees(self) -> tuple[int, int]:
        """``(du, dv)``."""
        return (self.degree, self.degree) if isinstance(self.degree, int) else self.degree

    @property
    def closures(self) -> tuple[bool, bool]:
        """``(closed in u, closed in v)``."""
        return (self.closed, self.closed) if isinstance(self.closed, bool) else self.closed


class Scene(Model):
    """A scene file, format version 1."""

    model_config = ConfigDict(title="inbetween scene", json_schema_extra={"$id": "scene.schema.json"})

    inbetween: Literal[1] = Field(description="Format version.")
    description: str | None = Field(
        None, description="What the scene shows, for people reading the file; the tool ignores it."
    )
    canvas: Canvas
    timing: Timing
    interpolation: Interpolation = Interpolation()
    tolerance: Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)] | None = Field(
        None, description="Constraint tolerance in scene units; default 1e-6 × canvas diagonal."
    )
    curves: dict[Annotated[str, Field(pattern=CURVE_NAME)], Curve] = Field(min_length=1)
    constraints: list[Constraint] = Field(default_factory=list)
    surfaces: dict[Annotated[str, Field(pattern=CURVE_NAME)], Patch] = Field(
        default_factory=dict,
        description="Animated tensor-product surfaces (Bézier or B-spline patches): `inbetween surfaces` "
        "writes their meshes, areas and volumes per frame.",
    )
    #: What ``correspond: refine`` did when loading: ``{curve: (KeyChange, ...)}`` (see
    #: :func:`inbetween_cli.scene.load.refinements`); not part of the file.
    _refined: dict[str, Any] = PrivateAttr(default_factory=dict)
