"""``above`` / ``below`` (issue 13 §7.3): a ball over a floor, measured as vertical penetration depth."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from inbetween_cli.constraints.check import Checker
from inbetween_cli.constraints.kinds.side import vertical_depth
from inbetween_cli.constraints.parts import expand
from inbetween_cli.timeline import compile_scene

from . import _scenes as S

RADIUS = 40.0


def bouncing(lowest: float, floor: list[list[float]], kind: str = "above", **c: Any) -> dict[str, Any]:
    """A ball falling from y=100 to its lowest centre ``lowest`` at t=24 and back; a polyline floor."""
    ball = {t: S.circle_cvs(np.array([320.0, y]), RADIUS) for t, y in ((0, 100.0), (24, lowest), (48, 100.0))}
    curves = {
        "ball": {"closed": True, "keys": S.keys(ball)},
        "floor": {"basis": "polyline", "keys": [{"t": 0, "cvs": floor}]},
    }
    return S.scene(curves, [{"kind": kind, "curve": "ball", "of": "floor", **c}], method="linear")


def check(data: dict[str, Any]) -> Any:
    scene = S.validated(data)
    rig = compile_scene(scene)
    frames = np.arange(49)
    (result,) = Checker(rig, frames, frames.astype(float), samples=3).check_many(expand(scene))
    return result


FLAT = [[0.0, 400.0], [640.0, 400.0]]


def test_a_ball_above_the_floor_holds() -> None:
    r = check(bouncing(350.0, FLAT))
    (part,) = r.parts
    assert part.kind == "above" and part.unit == "px"
    assert r.verdict == "observed" and part.max_residual == 0.0
    assert not part.criteria["linear"].ok and "inequality" in part.criteria["linear"].reason


def test_a_ball_sinking_into_the_floor_is_measured_in_px() -> None:
    r = check(bouncing(370.0, FLAT))  # the bottom reaches 410 at t=24: 10 px into the floor
    (part,) = r.parts
    assert r.verdict == "broken-at-keys"  # the key at t=24 itself sinks
    assert part.max_residual == pytest.approx(10.0, abs=0.05)
    assert part.worst_frame == 24


def test_below_is_the_other_side() -> None:
    # the ball's top is at y=60 at t=0: a ceiling at 40 holds, one at 80 is 20 px into the ball
    assert check(bouncing(350.0, [[0.0, 40.0], [640.0, 40.0]], "below")).parts[0].max_residual == 0.0
    deep = check(bouncing(350.0, [[0.0, 80.0], [640.0, 80.0]], "below")).parts[0].max_residual
    assert deep == pytest.approx(20.0, abs=0.05)


def test_outside_the_floors_x_span_nothing_is_measured() -> None:
    # a ledge under the left half of the canvas only; the ball falls at x=320±40, right of it
    assert check(bouncing(370.0, [[0.0, 400.0], [200.0, 400.0]])).parts[0].max_residual == 0.0
    # a ledge up to x=300: the ball's left part (x from 280) sinks in, less deep than at its bottom
    depth = check(bouncing(370.0, [[0.0, 400.0], [300.0, 400.0]])).parts[0].max_residual
    assert 0.0 < depth < 10.0


def test_a_sloped_open_floor_is_followed() -> None:
    # a slope y = 380 + 3x/32 under a ball of centre (320, 370): p.y − floor(p.x) on the circle is
    # 40 sin θ − 3.75 cos θ − 40, at most 40 (√(1 + (3.75/40)²) − 1) (just left of the bottom)
    depth = check(bouncing(370.0, [[0.0, 380.0], [640.0, 440.0]])).parts[0].max_residual
    assert depth == pytest.approx(40 * (np.hypot(1, 3.75 / 40) - 1), abs=0.01)


def test_vertical_depth() -> None:
    floor = np.array([[0.0, 10.0], [10.0, 10.0], [10.0, 0.0], [20.0, 0.0]])  # a step up at x=10
    pts = np.array([[5.0, 12.0], [15.0, 3.0], [30.0, 100.0], [10.0, 4.0]])
    # above: (5, 12) is 2 below; (15, 3) is 3 below; x=30 outside; (10, 4) under the step's top 0
    assert vertical_depth(pts, floor, True) == 4.0
    assert vertical_depth(pts[:2], floor, True) == 3.0
    assert vertical_depth(np.array([[5.0, 8.0]]), floor, True) == 0.0
    assert vertical_depth(np.array([[5.0, 8.0]]), floor, False) == 2.0


def test_the_scene_file_takes_above_and_below() -> None:
    from inbetween_cli.scene.model import CONSTRAINT_KINDS

    assert {"above", "below"} <= set(CONSTRAINT_KINDS)
    data = bouncing(350.0, FLAT)
    data["constraints"][0]["of"] = "nowhere"
    with pytest.raises(Exception, match="nowhere"):
        S.validated(data)
