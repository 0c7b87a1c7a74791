"""Pydantic v2 models of the scene file (format version 1).

Models check types and ranges field by field; rules that relate fields (CV counts,
key order, parameters inside a curve) are checked afterwards by
:func:`inbetween_cli.scene.rules.check`, which names the exact field. All models are
frozen and forbid unknown fields, suggesting the closest known name.
"""

from __future__ import annotations

import difflib
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator
from pydantic_core import PydanticCustomError

from ..geom.trajectory import ENDS, METHODS
from .colors import parse_color

Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Unit = Annotated[float, Field(strict=True, ge=-1.0, le=1.0)]
Ease = Annotated[float, Field(strict=True, ge=0.0, le=1.0)]
Method = Literal["step", "linear", "catmull-rom", "tcb", "natural", "clamped"]
Ends = Literal["natural", "zero-velocity"]
assert set(METHODS) == set(Method.__args__) and set(ENDS) == set(Ends.__args__)  # type: ignore[attr-defined]

#: Curve names become SVG ids, so they must be valid XML names without colons.
CURVE_NAME = r"^[A-Za-z_][A-Za-z0-9_.-]*$"


class Model(BaseModel):
    """Base of every scene model: frozen, no NaN/inf, unknown fields rejected."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _known_fields(cls, data: Any) -> Any:
        if isinstance(data, dict):
            allowed = sorted(cls.model_fields)
            for key in data:
                if key not in cls.model_fields:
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

    width: Annotated[int, Field(strict=True, gt=0)] = Field(description="Width in pixels.")
    height: Annotated[int, Field(strict=True, gt=0)] = Field(description="Height in pixels.")
    background: str | None = Field("#ffffff", description="Colour, or none for transparent.")

    _bg = field_validator("background", mode="before")(_color)


class Timing(Model):
    """Which frames are written, and how often a new drawing is computed."""

    fps: Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)] = Field(
        24.0, description="Frames per second (recorded in the report; key times are in frames)."
    )
    frames: tuple[int, int] = Field(description="First and last output frame, inclusive.")
    on: Annotated[int, Field(strict=True, ge=1)] = Field(
        1, description="Hold each computed drawing this many frames (2 = on twos)."
    )


class Interpolation(Model):
    """How CVs move between keys."""

    method: Method = Field("tcb", description="Trajectory method for every CV.")
    ends: Ends = Field("natural", description="End condition at the first and last key.")


class InterpolationOverride(Model):
    """A curve's override of the scene's interpolation; unset fields inherit."""

    method: Method | None = None
    ends: Ends | None = None


class Style(Model):
    """How a curve is drawn."""

    stroke: str | None = Field("#000000", description="Stroke colour, or none.")
    width: Annotated[float, Field(strict=True, ge=0, allow_inf_nan=False)] = Field(
        1.0, description="Stroke width in scene units."
    )
    fill: str | None = Field(None, description="Fill colour (closed curves), or none.")

    _colors = field_validator("stroke", "fill", mode="before")(_color)


class Key(Model):
    """A curve drawn at one key time."""

    t: Number = Field(description="Key time in frames (need not be whole).")
    cvs: list[list[Number]] = Field(description="Control vertices, [x, y] or [x, y, z].")
    tension: Unit = Field(0.0, description="Kochanek–Bartels tension τ (1: zero tangents).")
    continuity: Unit = Field(0.0, description="Kochanek–Bartels continuity χ (-1: corner).")
    bias: Unit = Field(0.0, description="Kochanek–Bartels bias β (-1 ahead, 1 behind).")
    ease_in: Ease = Field(0.0, description="Slow down into this key (0 none, 1 stop).")
    ease_out: Ease = Field(0.0, description="Slow start out of this key (0 none, 1 from rest).")


class Curve(Model):
    """A spline curve drawn at a few keys."""

    basis: Literal["bezier", "bspline", "polyline"] = "bezier"
    degree: Annotated[int, Field(strict=True, ge=1, le=12)] | None = Field(
        None, description="Segment degree; default 3 (1 for polyline)."
    )
    closed: bool = False
    knots: Literal["clamped", "uniform"] | list[Number] | None = Field(
        None,
        description="Open B-splines only: clamped (default, ends interpolate), uniform "
        "(thesis eq. 2.11b) or an explicit knot vector of n + degree + 1 values.",
    )
    style: Style = Style()
    interpolation: InterpolationOverride = InterpolationOverride()
    keys: list[Key] = Field(min_length=1)

    @property
    def spline_degree(self) -> int:
        """The degree in effect."""
        if self.degree is not None:
            return self.degree
        return 1 if self.basis == "polyline" else 3


class Scene(Model):
    """A scene file, format version 1."""

    model_config = ConfigDict(title="inbetween scene", json_schema_extra={"$id": "scene.schema.json"})

    inbetween: Literal[1] = Field(description="Format version.")
    canvas: Canvas
    timing: Timing
    interpolation: Interpolation = Interpolation()
    tolerance: Annotated[float, Field(strict=True, gt=0, allow_inf_nan=False)] | None = Field(
        None, description="Constraint tolerance in scene units; default 1e-6 × canvas diagonal."
    )
    curves: dict[Annotated[str, Field(pattern=CURVE_NAME)], Curve] = Field(min_length=1)
    constraints: list[dict[str, Any]] = Field(default_factory=list)
