"""Detection: every frame (and samples between) measured, for the constraints the
theorem covers and those it does not (docs/theory.md)."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from inbetween_cli import pipeline
from inbetween_cli.cli import main
from inbetween_cli.constraints.check import Checker, sample_times
from inbetween_cli.constraints.parts import expand
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.shapes import signed_area
from inbetween_cli.timeline import compile_scene, drawing_times, frame_numbers

from ._scenes import ATTACH, CENTRE, circle_cvs, keys, mickey, result, results, rotate, scene, validated

KEY_TIMES = (0, 24, 48)


def strictly_between_keys(t: float) -> bool:
    return 0 < t < 48 and t not in KEY_TIMES


# --- Fig. 1.2: Mickey ------------------------------------------------------------------


def test_mickey_attach_is_guaranteed_to_round_off() -> None:
    r = result(mickey([ATTACH]))
    assert r.verdict == "guaranteed"
    point, tangent = r.parts
    assert (point.kind, tangent.kind) == ("point", "derivative")
    for part in r.parts:
        assert part.verdict == "guaranteed"
        assert part.max_residual < 1e-9
        assert part.frame_residuals.shape == (49,)  # guaranteed parts are measured too
        assert np.all(part.frame_residuals < 1e-9)
    # the nose's start really travels with the head: the overlay positions are head(1.5)
    assert point.positions is not None and point.positions.shape == (49, 2)
    travel = np.linalg.norm(point.positions - point.positions[0], axis=1)
    assert travel.max() > 50  # 35° about the centre, 110 units out: a 66-unit chord


def test_area_of_the_rotating_head_is_violated_between_keys() -> None:
    attach, area = results(mickey([ATTACH, {"kind": "area", "curve": "head", "name": "head-area"}]))
    assert attach.verdict == "guaranteed"
    assert area.verdict == "violated"
    (part,) = area.parts
    assert part.max_residual > part.tolerance
    assert part.max_residual > 0.05  # rotating a circle's CVs linearly shrinks it visibly
    assert part.worst_key_residual < 1e-12  # every key is a rotation: same area
    assert strictly_between_keys(part.worst_frame)
    assert strictly_between_keys(part.worst_t)
    # the worst frame is the output frame with the largest residual; the worst time is a sample
    assert part.frame_residual == part.frame_residuals.max()
    assert part.worst_frame == int(part.frame_numbers[np.argmax(part.frame_residuals)])
    assert part.between_t == part.worst_t
    assert part.frame_residuals[0] < 1e-12 and part.frame_residuals[24] < 1e-12


def test_given_area_value_is_used() -> None:
    head = circle_cvs()
    true_area = abs(float(signed_area(CurveBasis("bezier", 3, 12, True), head[None])[0]))
    data = mickey([{"kind": "area", "curve": "head", "value": true_area * 1.01}])
    r = result(data)
    assert r.verdict == "broken-at-keys"
    assert r.parts[0].worst_key_residual == pytest.approx(100 * 0.01 / 1.01, rel=1e-6)  # percent


# --- inclusion --------------------------------------------------------------------------


def circles(big: dict[float, np.ndarray], dot: dict[float, np.ndarray], kind: str) -> dict[str, Any]:
    return scene(
        {"big": {"closed": True, "keys": keys(big)}, "dot": {"closed": True, "keys": keys(dot)}},
        [{"kind": kind, "curve": "dot", "of": "big"}],
        method="linear",
    )


BIG = circle_cvs(CENTRE, 150)


def dot(offset: tuple[float, float]) -> np.ndarray:
    return circle_cvs(CENTRE + np.array(offset), 20)


def test_small_circle_staying_inside_is_observed() -> None:
    r = result(circles({0: BIG, 48: rotate(BIG, 120)}, {0: dot((0, 0)), 48: dot((30, 10))}, "inside"))
    assert r.verdict == "observed"  # never guaranteed: inclusion is not linear
    assert r.parts[0].max_residual == 0.0


def test_small_circle_poking_out_between_keys_is_violated() -> None:
    """Rotating the big circle's CVs by 120° shrinks it to half its radius half-way:
    a dot 100 units from the centre (radius 20) pokes out by about 45."""
    r = result(circles({0: BIG, 48: rotate(BIG, 120)}, {0: dot((100, 0)), 48: dot((100, 0))}, "inside"))
    assert r.verdict == "violated"
    (part,) = r.parts
    assert part.criteria["keys"].ok
    assert part.max_residual == pytest.approx(45, abs=2)
    assert 20 <= part.worst_frame <= 28
    assert part.unit == "px"


def test_outside_observed_and_violated() -> None:
    stays = circles({0: BIG, 48: BIG}, {0: dot((-200, 0)), 48: dot((-200, 100))}, "outside")
    assert result(stays).verdict == "observed"
    crosses = circles({0: BIG, 48: BIG}, {0: dot((-200, 0)), 48: dot((200, 0))}, "outside")
    r = result(crosses)
    assert r.verdict == "violated"
    assert r.parts[0].criteria["keys"].ok
    assert strictly_between_keys(r.parts[0].worst_frame)
    assert r.parts[0].max_residual > 100


# --- distance and angle: restricted forms ----------------------------------------------

STROKE = np.array([[0, 0], [30, 10], [60, -10], [90, 0]], dtype=float)
A = STROKE + [150, 200]
B = STROKE @ np.array([[0, 1], [-1, 0]]).T + [400, 150]  # B's tangents are A's turned by -90°
DISTANCE = {"kind": "distance", "a": {"curve": "a", "at": "end"}, "b": {"curve": "b", "at": "start"}}
ANGLE = {
    "kind": "angle",
    "a": {"curve": "a", "at": "start"},
    "b": {"curve": "b", "at": "start"},
    "degrees": 90,
}


def pair(
    a: dict[float, np.ndarray], b: dict[float, np.ndarray], constraint: dict[str, Any]
) -> dict[str, Any]:
    return scene({"a": {"keys": keys(a)}, "b": {"keys": keys(b)}}, [constraint])


MOVES = {0: np.array([0.0, 0.0]), 24: np.array([50.0, 30.0]), 48: np.array([-20.0, 60.0])}
TURNS = {0: 0.0, 24: 40.0, 48: -30.0}


def test_distance_of_a_pair_translating_together_is_guaranteed() -> None:
    data = pair({t: A + m for t, m in MOVES.items()}, {t: B + m for t, m in MOVES.items()}, DISTANCE)
    r = result(data)
    assert r.verdict == "guaranteed"
    reason = r.parts[0].criteria["linear"].reason
    assert reason.startswith("the offset between the two points is the same (-160, 50) px at every key")
    assert "weights sum to one" in reason
    detail = r.parts[0].criteria["linear"].detail or ""
    assert detail.startswith("restricted form a = b + τ with τ = (-160, 50) holds at every key")
    assert r.parts[0].max_residual < 1e-9


def test_distance_whose_offset_rotates_is_not_guaranteed() -> None:
    data = pair(
        {t: rotate(A, d) for t, d in TURNS.items()}, {t: rotate(B, d) for t, d in TURNS.items()}, DISTANCE
    )
    r = result(data)
    assert r.verdict in ("observed", "violated")
    assert r.verdict == "violated"  # the rigid pair shrinks while it turns
    part = r.parts[0]
    assert part.criteria["keys"].ok  # same length at every key
    assert not part.criteria["linear"].ok
    assert "fails at t=24" in (part.criteria["linear"].detail or "")
    assert "the offset vector between the two points changes" in part.criteria["linear"].reason


def test_distance_value_given() -> None:
    data = pair(
        {t: A + m for t, m in MOVES.items()},
        {t: B + m for t, m in MOVES.items()},
        {**DISTANCE, "value": 100.0},
    )
    r = result(data)
    assert r.verdict == "broken-at-keys"  # the real distance is |(-160, 50)| ≈ 167.6
    assert r.parts[0].worst_key_residual == pytest.approx(np.hypot(160, 50) - 100)


def test_angle_of_tangents_rotating_together_is_guaranteed() -> None:
    data = pair(
        {t: rotate(A, d) for t, d in TURNS.items()}, {t: rotate(B, d) for t, d in TURNS.items()}, ANGLE
    )
    r = result(data)
    assert r.verdict == "guaranteed"
    detail = r.parts[0].criteria["linear"].detail or ""
    assert detail.startswith("restricted form a' = σ·Rot(φ)·b' with σ=1, φ=90° from the first key holds")
    assert r.parts[0].max_residual < 1e-12
    assert r.parts[0].unit == "degrees"


def scaled(points: np.ndarray, factor: float) -> np.ndarray:
    return (points - points[0]) * factor + points[0]


def test_angle_whose_magnitude_ratio_changes_is_not_guaranteed() -> None:
    """a's tangent doubles at t=24 and halves at t=48; the angle is 90° at every key."""
    factors = {0: 1.0, 24: 2.0, 48: 0.5}
    data = pair({t: scaled(A, f) for t, f in factors.items()}, {t: B for t in factors}, ANGLE)
    r = result(data)
    assert r.verdict == "observed"  # the directions never change, so neither does the angle
    part = r.parts[0]
    assert part.criteria["keys"].ok
    detail = part.criteria["linear"].detail or ""
    assert "fails at t=24 (rotation or magnitude ratio changes; relative error 0.5)" in detail


def test_angle_with_changing_ratio_while_turning_is_violated() -> None:
    factors = {0: 1.0, 24: 3.0, 48: 0.5}
    a = {t: rotate(scaled(A, factors[t]), d) for t, d in TURNS.items()}
    b = {t: rotate(B, d) for t, d in TURNS.items()}
    r = result(pair(a, b, ANGLE))
    assert r.verdict == "violated"
    assert r.parts[0].criteria["keys"].ok
    assert strictly_between_keys(r.parts[0].worst_t)


def test_3d_angle_is_never_linear() -> None:
    a3 = np.c_[A, np.zeros(4)]
    b3 = np.c_[B, np.zeros(4)]
    r = result(pair({0: a3, 48: a3}, {0: b3, 48: b3}, ANGLE))
    assert r.verdict == "observed"
    assert "3D tangents" in r.parts[0].criteria["linear"].reason


# --- samples between drawings -----------------------------------------------------------


def checker(data: dict[str, Any], samples: int) -> Checker:
    s = validated(data)
    frames = frame_numbers(s.timing)
    return Checker(compile_scene(s), frames, drawing_times(s.timing, frames), samples)


@pytest.mark.parametrize("samples", [0, 1, 3, 10])
def test_samples_are_extra_times_strictly_between_drawings(samples: int) -> None:
    c = checker(mickey([ATTACH]), samples)
    assert c.extra.shape == (samples * 48,)  # 49 distinct drawings, 48 gaps
    if samples:
        assert not np.isin(c.extra, c.frame_times).any()
        gaps = np.floor(c.extra)
        assert np.all(np.bincount(gaps.astype(int)) == samples)


def test_samples_count_distinct_drawings_on_twos() -> None:
    data = mickey([ATTACH], timing={"frames": [0, 48], "on": 2})
    c = checker(data, 3)
    assert np.unique(c.frame_times).shape == (25,)
    assert c.extra.shape == (3 * 24,)
    assert np.array_equal(sample_times(np.array([0.0, 0.0, 2.0, 2.0]), 1), np.array([1.0]))


def test_samples_find_what_the_drawings_miss() -> None:
    """On 24s only the keys are drawn, where the area is exact; samples between see the shrink.

    Without samples the exact bound (a polynomial maximum over continuous time) sees it too.
    """
    data = mickey([{"kind": "area", "curve": "head"}], timing={"frames": [0, 48], "on": 24})
    r0 = result(data, samples=0)
    assert r0.verdict == "violated"
    assert r0.parts[0].bound is not None and r0.parts[0].bound.exact
    assert r0.parts[0].worst_key_residual < r0.parts[0].tolerance  # exact at the drawn keys
    r = result(data, samples=3)
    assert r.verdict == "violated"
    assert r.parts[0].worst_t in (12.0, 36.0)  # samples at 6, 12, 18 / 30, 36, 42
    assert r.parts[0].worst_frame in (0, 24)  # the frames that show those drawings


@pytest.mark.parametrize("samples", [0, 7])
def test_samples_option_reaches_the_checker(samples: int, monkeypatch: pytest.MonkeyPatch, tmp_path) -> None:
    seen: list[int] = []

    class Spy(Checker):
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            seen.append(self.extra.shape[0])

    monkeypatch.setattr(pipeline, "Checker", Spy)
    path = tmp_path / "mickey.yaml"
    path.write_text(yaml.safe_dump(mickey([ATTACH])))
    out = CliRunner().invoke(main, ["validate", "--samples", str(samples), "--json", str(path)])
    assert out.exit_code == 0, out.output
    assert seen == [samples * 48]
    assert json.loads(out.stdout)["files"][0]["report"]["samples"] == samples


# --- composite kinds --------------------------------------------------------------------

LINE = np.array([[0, 0], [30, 10], [60, -10], [90, 0]], dtype=float)


def composite(constraint: dict[str, Any]) -> list[tuple[str, str, str, int]]:
    data = scene(
        {
            "a": {"keys": keys({0: LINE + [100, 100]})},
            "b": {"keys": keys({0: LINE + [300, 100]})},
            "j": {"keys": keys({0: LINE + [200, 100]})},
            "ring": {"closed": True, "keys": keys({0: circle_cvs()})},
        },
        [constraint],
    )
    (spec,) = expand(validated(data))
    return [(p.kind, p.a.text, p.b.text, p.order) for p in spec.parts]  # type: ignore[union-attr]


AE = {"curve": "a", "at": "end"}
BS = {"curve": "b", "at": "start"}


def test_attach_is_point_and_tangent() -> None:
    assert composite({"kind": "attach", "a": AE, "b": BS}) == [
        ("point", "a at end", "b at start", 0),
        ("derivative", "a at end", "b at start", 1),
    ]


@pytest.mark.parametrize("degrees", [None, 30])
def test_fillet_parts(degrees: float | None) -> None:
    parts = composite({"kind": "fillet", "joiner": "j", "a": AE, "b": BS, "degrees": degrees})
    assert parts[:4] == [
        ("point", "j at start", "a at end", 0),
        ("derivative", "j at start", "a at end", 1),
        ("point", "j at end", "b at start", 0),
        ("derivative", "j at end", "b at start", 1),
    ]
    assert parts[4:] == ([] if degrees is None else [("angle", "a at end", "b at start", 1)])


@pytest.mark.parametrize("kind", ["t-junction", "intersection"])
@pytest.mark.parametrize("degrees", [None, 90])
def test_t_junction_and_intersection_parts(kind: str, degrees: float | None) -> None:
    a = {"curve": "a", "at": 0.5}
    parts = composite({"kind": kind, "a": a, "b": BS, "degrees": degrees})
    # a t-junction's branch (b) is the side snap moves onto the stem, so it is the part's a side
    first, second = ("b at start", "a at 0.5") if kind == "t-junction" else ("a at 0.5", "b at start")
    expected = [("point", first, second, 0)]
    if degrees is not None:
        expected.append(("angle", first, second, 1))
    assert parts == expected


@pytest.mark.parametrize("degrees", [None, 80])
def test_two_point_loop_parts(degrees: float | None) -> None:
    at = [0.5, {"segment": 2, "u": 0.25}]
    parts = composite({"kind": "two-point-loop", "curve": "j", "on": "ring", "at": at, "degrees": degrees})
    expected = [
        ("point", "j at start", "ring at 0.5", 0),
        ("point", "j at end", "ring at segment 2 u=0.25", 0),
    ]
    if degrees is not None:
        expected += [
            ("angle", "j at start", "ring at 0.5", 1),
            ("angle", "j at end", "ring at segment 2 u=0.25", 1),
        ]
    assert parts == expected


@pytest.mark.parametrize("degrees", [None, 10])
def test_join_parts(degrees: float | None) -> None:
    parts = composite({"kind": "join", "joiner": "j", "a": AE, "b": BS, "degrees": degrees})
    expected = [("point", "j at start", "a at end", 0), ("point", "j at end", "b at start", 0)]
    if degrees is not None:
        expected += [("angle", "j at start", "a at end", 1), ("angle", "j at end", "b at start", 1)]
    assert parts == expected


def test_composite_verdict_is_the_worst_part() -> None:
    """A fillet whose joiner meets a, but not b, at the keys: broken-at-keys overall."""
    a_keys = {0: LINE + [100, 100], 48: LINE + [100, 140]}
    b_keys = {0: LINE + [300, 100], 48: LINE + [300, 100]}
    j_keys = {t: np.array([pts[-1], pts[-1] + [30, 0], [300, 90], [300, 100]]) for t, pts in a_keys.items()}
    j_keys[48][3] += [0, 5]  # the end leaves b at t=48
    data = scene(
        {"a": {"keys": keys(a_keys)}, "b": {"keys": keys(b_keys)}, "j": {"keys": keys(j_keys)}},
        [{"kind": "join", "joiner": "j", "a": AE, "b": BS}],
    )
    r = result(data)
    assert [p.verdict for p in r.parts] == ["guaranteed", "broken-at-keys"]
    assert r.verdict == "broken-at-keys"
    assert r.worst is r.parts[1]
