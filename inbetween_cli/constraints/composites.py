"""Scene constraints made of several parts (docs/theory.md; Hardock 1989, §4).

============== ==========================================================
attach         point + tangent (eq. 4.5, Mickey's nose)
fillet         joiner start: point + tangent on ``a``; joiner end: point +
               tangent on ``b``; optional angle between ``a`` and ``b``
t-junction     point (``b``, the branch, on ``a``, the stem); optional angle
intersection   point; optional crossing angle
two-point-loop curve start on ``on`` at ``at[0]``, curve end at ``at[1]``;
               optional angles at both ends
join           joiner start on ``a``, joiner end on ``b``; optional angles
============== ==========================================================

Each part's ``a`` side is the side ``inbetween snap`` moves. A scene tolerance
applies to the parts measured in scene units (points); tangents and angles keep
their own defaults.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .kinds import AnglePart, DerivativePart, Part, PointPart, expands

if TYPE_CHECKING:
    from .parts import Builder

POINT = PointPart.unit


@expands("attach")
def attach(b: Builder, c: Any) -> list[Part[Any]]:
    """``a = b`` and ``a' = σ b'``."""
    a, other = b.where(c.a), b.where(c.b)
    return [
        PointPart.between(b, a, other, c.tolerance),
        DerivativePart.between(b, a, other, 1, c.scale, c.tolerance, POINT),
    ]


@expands("fillet")
def fillet(b: Builder, c: Any) -> list[Part[Any]]:
    """The joiner's start on ``a`` and its end on ``b``, each with its tangent; optional angle."""
    a, other = b.where(c.a), b.where(c.b)
    start, end = b.end(c.joiner, "start"), b.end(c.joiner, "end")
    tol = c.tolerance
    parts: list[Part[Any]] = [
        PointPart.between(b, start, a, tol),
        DerivativePart.between(b, start, a, 1, None, tol, POINT),
        PointPart.between(b, end, other, tol),
        DerivativePart.between(b, end, other, 1, None, tol, POINT),
    ]
    if c.degrees is not None:
        parts.append(AnglePart.between(b, a, other, c.degrees, tol, POINT))
    return parts


@expands("t-junction", "intersection")
def crossing(b: Builder, c: Any) -> list[Part[Any]]:
    """A point (a t-junction's branch ``b`` moves onto the stem ``a``); optional angle."""
    a, other = b.where(c.a), b.where(c.b)
    if c.kind == "t-junction":  # the branch (b) is the side that moves onto the stem
        a, other = other, a
    parts: list[Part[Any]] = [PointPart.between(b, a, other, c.tolerance)]
    if c.degrees is not None:
        parts.append(AnglePart.between(b, a, other, c.degrees, c.tolerance, POINT))
    return parts


@expands("two-point-loop")
def two_point_loop(b: Builder, c: Any) -> list[Part[Any]]:
    """The curve's start and end on ``on`` at ``at[0]`` and ``at[1]``; optional angles."""
    start, end = b.end(c.curve, "start"), b.end(c.curve, "end")
    p0, p1 = b.on(c.on, c.at[0]), b.on(c.on, c.at[1])
    tol = c.tolerance
    parts: list[Part[Any]] = [PointPart.between(b, start, p0, tol), PointPart.between(b, end, p1, tol)]
    if c.degrees is not None:
        parts += [
            AnglePart.between(b, start, p0, c.degrees, tol, POINT),
            AnglePart.between(b, end, p1, c.degrees, tol, POINT),
        ]
    return parts


@expands("join")
def join(b: Builder, c: Any) -> list[Part[Any]]:
    """The joiner's start on ``a`` and its end on ``b``; optional angles."""
    a, other = b.where(c.a), b.where(c.b)
    start, end = b.end(c.joiner, "start"), b.end(c.joiner, "end")
    tol = c.tolerance
    parts: list[Part[Any]] = [PointPart.between(b, start, a, tol), PointPart.between(b, end, other, tol)]
    if c.degrees is not None:
        parts += [
            AnglePart.between(b, start, a, c.degrees, tol, POINT),
            AnglePart.between(b, end, other, c.degrees, tol, POINT),
        ]
    return parts
