"""The inbetweening theorem (docs/theory.md; Hardock 1989, §5.6) as a property test.

Random pairs of curves (any basis), random shared key times and per-key TCB/ease
parameters, a random method that is linear in the data, and a random linear
constraint made true at every key by ``snap_keys``. The theorem says the constraint
then holds on every frame: the checker must say ``guaranteed`` and detection must
measure nothing but round-off.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from inbetween_cli.constraints.check import Checker
from inbetween_cli.constraints.kinds import DerivativePart
from inbetween_cli.constraints.parts import expand
from inbetween_cli.scene.model import Curve
from inbetween_cli.scene.rules import curve_basis
from inbetween_cli.snap import snap_keys
from inbetween_cli.timeline import compile_scene, drawing_times, frame_numbers

from ._scenes import results, scene, validated

#: The linear constraint kinds; "transform" is a point constraint with a transform
#: (scale/rotate/translate, or a homogeneous matrix): affine, kept because every
#: linear method's weights sum to one (extension A). "derivative" is of order 2, on
#: curves of degree ≥ 2.
KINDS = ("point", "tangent", "derivative", "transform", "attach")
LINEAR_METHODS = ("linear", "catmull-rom", "tcb", "natural", "step")
#: Floating-point level, with a wide margin. CVs are at most ~600 units from the
#: origin, so one rounding is ~1e-13; a frame is a sum of ≤ 5 weighted keys of ≤ 16
#: CVs, each through a basis row of O(1) coefficients, so accumulated round-off stays
#: near 1e-12 scene units (≈1e-13 relative for derivatives). 1e-9 is three orders
#: above that and five orders below the default tolerance (8e-4 on this canvas), so
#: a real failure of the theorem (residuals of whole scene units) cannot pass.
POINT_EPS = 1e-9
RELATIVE_EPS = 1e-9

unit = st.floats(-1.0, 1.0, allow_nan=False)


@st.composite
def curve_shape(draw: st.DrawFn, min_degree: int = 1) -> dict[str, Any]:
    """Basis fields of a random curve and its CV count."""
    bases = ["bezier", "bezier", "bspline"] + (["polyline"] if min_degree == 1 else [])
    basis = draw(st.sampled_from(bases))
    closed = draw(st.booleans())
    if basis == "bezier":
        degree = draw(st.integers(min_degree, 4))
        segments = draw(st.integers(2 if (closed and degree == 1) else 1, 3))
        count = degree * segments + (0 if closed else 1)
    elif basis == "bspline":
        degree = draw(st.integers(min_degree, 4))
        count = draw(st.integers(degree + 1, degree + 4))
    else:
        degree = 1
        count = draw(st.integers(3 if closed else 2, 6))
    out: dict[str, Any] = {"basis": basis, "closed": closed, "count": count}
    if basis != "polyline":
        out["degree"] = degree
    return out


def cvs(draw: st.DrawFn, count: int, dim: int, closed: bool) -> list[list[float]]:
    """CVs around a circle (an open curve spans 300°), each jittered independently.

    The circle keeps derivatives away from zero (a zero tangent makes a relative
    residual a ratio of round-offs); the jitter makes every key and curve different.
    """
    span = 2 * np.pi if closed else np.radians(300)
    step = span / (count if closed else count - 1)
    jitter = st.floats(-40.0, 40.0, allow_nan=False)
    out = []
    for i in range(count):
        x = 320 + 150 * np.cos(i * step) + draw(jitter)
        y = 240 + 150 * np.sin(i * step) + draw(jitter)
        out.append([float(x), float(y)] + ([draw(st.floats(-100.0, 100.0))] if dim == 3 else []))
    return out


def segments_of(shape: dict[str, Any], dim: int) -> int:
    fields = {k: v for k, v in shape.items() if k != "count"}
    model = Curve.model_validate({**fields, "keys": [{"t": 0.0, "cvs": [[0.0] * dim] * shape["count"]}]})
    return curve_basis(model).segments


def param(draw: st.DrawFn, segments: int) -> Any:
    choice = draw(st.integers(0, 3))
    if choice == 0:
        return draw(st.floats(0.0, float(segments), allow_nan=False))
    if choice == 1:
        return draw(st.sampled_from(["start", "end"]))
    return {"segment": draw(st.integers(0, segments - 1)), "u": draw(st.floats(0.0, 1.0, allow_nan=False))}


@st.composite
def linear_scenes(draw: st.DrawFn, kind: str) -> dict[str, Any]:
    """Curves ``r`` and ``s`` and one constraint of ``kind`` (``a`` on ``r``)."""
    dim = draw(st.sampled_from([2, 2, 3]))
    min_degree = 2 if kind == "derivative" else 1
    shapes = {"r": draw(curve_shape(min_degree)), "s": draw(curve_shape(min_degree))}
    n_keys = draw(st.integers(3, 5))
    first = draw(st.integers(0, 8)) / 2
    gaps = [draw(st.integers(2, 22)) / 2 for _ in range(n_keys - 1)]
    times = list(np.cumsum([first, *gaps]).tolist())
    per_key = []
    use_ease = draw(st.booleans())
    for _ in times:
        p = {"tension": draw(unit), "continuity": draw(unit), "bias": draw(unit)}
        if use_ease:
            p["ease_in"] = draw(st.floats(0.0, 1.0))
            p["ease_out"] = draw(st.floats(0.0, 1.0))
        per_key.append(p)
    curves = {}
    for name, shape in shapes.items():
        fields = {k: v for k, v in shape.items() if k != "count"}
        keys = [
            {"t": t, "cvs": cvs(draw, shape["count"], dim, shape["closed"]), **p}
            for t, p in zip(times, per_key, strict=True)
        ]
        curves[name] = {**fields, "keys": keys}
    a = {"curve": "r", "at": param(draw, segments_of(shapes["r"], dim))}
    b = {"curve": "s", "at": param(draw, segments_of(shapes["s"], dim))}
    scale = draw(st.one_of(st.none(), st.floats(0.25, 2.0)))
    if kind == "point":
        constraint: dict[str, Any] = {"kind": "point", "a": a, "b": b}
    elif kind == "transform":
        if draw(st.booleans()):
            transform: dict[str, Any] = {
                "scale": draw(st.floats(0.5, 2.0)),
                "rotate": draw(st.floats(-180.0, 180.0)),
                "translate": [draw(st.floats(-50.0, 50.0)) for _ in range(dim)],
            }
        else:
            lin = [[draw(st.floats(-1.5, 1.5)) for _ in range(dim)] for _ in range(dim)]
            matrix = [[*row, draw(st.floats(-50.0, 50.0))] for row in lin]
            transform = {"matrix": [*matrix, [0.0] * dim + [1.0]]}
        constraint = {"kind": "point", "a": a, "b": b, "transform": transform}
    elif kind == "tangent":
        constraint = {"kind": "tangent", "a": a, "b": b, "scale": scale}
    elif kind == "derivative":
        constraint = {"kind": "derivative", "order": 2, "a": a, "b": b, "scale": scale}
    else:
        constraint = {"kind": "attach", "a": a, "b": b, "scale": scale}
    method = draw(st.sampled_from(LINEAR_METHODS))
    ends = draw(st.sampled_from(["natural", "zero-velocity"]))
    data = scene(curves, [constraint], method=method)
    data["interpolation"]["ends"] = ends
    return data


def snapped(data: dict[str, Any]) -> dict[str, Any]:
    """``data`` with its keys moved so the constraint holds at every key.

    An inferred tangent scale σ near zero would make snap flatten ``a'`` to nothing,
    and a relative residual of two vanishing vectors is a ratio of round-offs (see
    ``Checker.scale_floor``); such draws are discarded.
    """
    s = validated(data)
    rig = compile_scene(s)
    checker = Checker(rig, frame_numbers(s.timing), drawing_times(s.timing, frame_numbers(s.timing)), 0)
    for part in expand(s)[0].parts:
        if isinstance(part, DerivativePart):
            assume(abs(part.sigma(checker)) > 1e-2)
    keys, _ = snap_keys(s, shorten=False)
    for name, curve in data["curves"].items():
        for k, key in enumerate(curve["keys"]):
            key["cvs"] = keys[name][k].tolist()
    return data


@pytest.mark.parametrize("kind", KINDS)
@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_linear_constraint_true_at_keys_holds_on_every_frame(kind: str, data: st.DataObject) -> None:
    drawn = snapped(data.draw(linear_scenes(kind)))
    (res,) = results(drawn, samples=2)
    for part in res.parts:
        failed = {k: c.reason for k, c in part.criteria.items() if not c.ok}
        assert part.verdict == "guaranteed", (part.label, failed)
        assert not failed
        # at the keys too: snap made them exact
        eps = POINT_EPS if part.unit == "px" else RELATIVE_EPS
        assert part.worst_key_residual < eps, part.label
        assert part.max_residual < eps, (part.label, part.max_residual)
        assert np.all(part.frame_residuals < eps)
    assert res.verdict == "guaranteed"
