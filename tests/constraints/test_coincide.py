"""``coincide`` (issue 13, §7.3): a stretch of one curve lies on a stretch of another, point by point.

At fixed ranges it is a linear map of the CVs: whole segments of one degree are equal
Bézier CVs (in order, or reversed), other ranges are equal polynomials between joints.
So with conformal tracks the theorem guarantees it like any linear part; without, it
is measured along the range.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetween_cli.cli import main
from inbetween_cli.constraints.check import Checker, ConstraintResult
from inbetween_cli.constraints.kinds import CoincidePart
from inbetween_cli.constraints.kinds.coincide import SAMPLES
from inbetween_cli.constraints.parts import expand
from inbetween_cli.errors import SceneError
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

from . import _scenes as S

#: Round-off level of a guaranteed coincidence, in px (CVs of a few hundred px).
EXACT = 1e-9
HEAD = S.HEAD
CUBIC = CurveBasis("bezier", 3, 4, False)


def coincide(a: tuple[Any, Any], b: tuple[Any, Any], na: str = "nose", nb: str = "head") -> dict[str, Any]:
    """A scene ``coincide`` constraint: ``na`` from ``a[0]`` to ``a[1]`` on ``nb`` from ``b[0]`` to ``b[1]``."""
    return {
        "kind": "coincide",
        "name": "nose-on-head",
        "a": {"curve": na, "from": a[0], "to": a[1]},
        "b": {"curve": nb, "from": b[0], "to": b[1]},
    }


def heads() -> dict[float, np.ndarray]:
    """The head circle turned about its centre and squashed in y, differently at each key."""
    out = {}
    for (t, angle), squash in zip(S.ROTATIONS.items(), (1.0, 0.8, 1.15), strict=True):
        c = S.circle_cvs()
        c[:, 1] = S.CENTRE[1] + squash * (c[:, 1] - S.CENTRE[1])
        out[t] = S.rotate(c, angle)
    return out


def bulb(start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Three CVs from ``end`` out and back to ``start`` (the rest of a nose, not constrained)."""
    out = start + (end - start) * 0.5 + np.array([35.0, 30.0])
    return np.array([end + [30.0, 10.0], out, start])


def sub_segment(cvs: np.ndarray, basis: CurveBasis, u0: float, u1: float) -> np.ndarray:
    """The 4 Bézier CVs of the cubic ``c(u0 + λ (u1 − u0))``, ``λ`` in [0, 1] (one segment of ``basis``)."""
    lam = np.linspace(0.0, 1.0, 4)
    points = basis.at(u0 + lam * (u1 - u0)) @ cvs
    return np.linalg.solve(CUBIC.at(lam), points)


def check(data: dict[str, Any], every: int = 1, samples: int = 1) -> ConstraintResult:
    scene = S.validated(data)
    rig = compile_scene(scene)
    frames = np.arange(0, 49, every)
    (result,) = Checker(rig, frames, frames.astype(float), samples=samples).check_many(expand(scene))
    return result


def part_and_checker(data: dict[str, Any]) -> tuple[CoincidePart, Checker]:
    scene = S.validated(data)
    rig = compile_scene(scene)
    frames = np.arange(0, 49)
    part = expand(scene)[0].parts[0]
    assert isinstance(part, CoincidePart)
    return part, Checker(rig, frames, frames.astype(float), samples=0)


def whole_scene(
    reverse: bool = False, nose_params: dict[float, dict[str, float]] | None = None
) -> dict[str, Any]:
    """The nose's first segment is head segment 1 (head CVs 3..6), in order or reversed."""
    hs = heads()
    noses = {}
    for t, h in hs.items():
        seg = h[3:7][::-1] if reverse else h[3:7]
        noses[t] = np.concatenate([seg, bulb(seg[0], seg[-1])])
    curves = {
        "head": {"closed": True, "keys": S.keys(hs)},
        "nose": {"keys": S.keys(noses, nose_params)},
    }
    b = (2, 1) if reverse else (1, 2)
    return S.scene(curves, [coincide((0, 1), b)])


def test_whole_segments_are_guaranteed_on_every_frame() -> None:
    r = check(whole_scene())
    (part,) = r.parts
    assert (r.kind, part.kind, part.unit) == ("coincide", "coincide", "px")
    assert r.verdict == "guaranteed", {k: c.reason for k, c in part.criteria.items()}
    assert part.label == "coincide: nose from 0 to 1 on head from 1 to 2"
    assert "whole segments of degree 3: their Bézier CVs are equal, in order" in (
        part.criteria["linear"].detail or ""
    )
    assert part.tolerance == 8e-4  # the scene's point tolerance
    assert part.frame_residuals.shape == (49,) and np.all(part.frame_residuals < EXACT)
    assert part.max_residual < EXACT  # the samples between frames too
    assert part.positions is not None and part.positions.shape == (49, 2)  # the overlay's marker


def test_whole_segments_are_equal_cvs_in_the_linear_map() -> None:
    part, ev = part_and_checker(whole_scene())
    m = part.linear_map(ev, part.params(ev))
    assert m is not None
    (na, ra, ma), (nb, rb, mb) = m.terms
    assert (na, nb) == ("nose", "head")
    # the joint-free segment: four CV equalities, nose CV i = head CV 3 + i
    assert np.array_equal(ra, np.eye(7)[:4]) and np.array_equal(rb, np.eye(12)[3:7])
    assert np.array_equal(ma, np.eye(2)) and np.array_equal(mb, -np.eye(2))
    assert np.array_equal(m.offset, np.zeros((4, 2)))
    for k in range(3):
        x_a, x_b = ev.key_cvs["nose"][k], ev.key_cvs["head"][k]
        assert np.abs(ra @ x_a @ ma.T + rb @ x_b @ mb.T).max() < EXACT


def test_a_reversed_range_takes_the_cvs_in_reverse_order() -> None:
    r = check(whole_scene(reverse=True), every=4)
    (part,) = r.parts
    assert r.verdict == "guaranteed"
    assert "in reverse order" in (part.criteria["linear"].detail or "")
    assert np.all(part.frame_residuals < EXACT)
    p, ev = part_and_checker(whole_scene(reverse=True))
    m = p.linear_map(ev, p.params(ev))
    assert m is not None
    (_, ra, _), (_, rb, _) = m.terms
    assert np.array_equal(ra, np.eye(7)[:4]) and np.array_equal(rb, np.eye(12)[6:2:-1])


def test_a_reversed_range_against_a_forward_drawing_is_broken_at_keys() -> None:
    data = whole_scene()
    data["constraints"][0]["b"].update({"from": 2, "to": 1})
    (part,) = check(data, every=8).parts
    assert part.verdict == "broken-at-keys"
    assert part.worst_key_residual > 100.0  # the nose's start is at the other end of the stretch
    reason = part.criteria["keys"].reason
    assert "the largest gap is" in reason and "between nose at 0 and head at 2" in reason
    assert "`inbetween snap` does not move coincide constraints" in str(part.criteria["keys"].fix)


def sub_scene(u0: float, u1: float, nose_segments: int = 1) -> dict[str, Any]:
    """The nose's first ``nose_segments`` segments lie on head from ``u0`` to ``u1`` (exact subdivision)."""
    hs = heads()
    noses = {}
    for t, h in hs.items():
        cuts = np.linspace(u0, u1, nose_segments + 1)
        pieces = [sub_segment(h, HEAD, lo, hi) for lo, hi in zip(cuts[:-1], cuts[1:], strict=True)]
        cvs = np.concatenate([pieces[0]] + [p[1:] for p in pieces[1:]])
        noses[t] = np.concatenate([cvs, bulb(cvs[0], cvs[-1])])
    curves = {"head": {"closed": True, "keys": S.keys(hs)}, "nose": {"keys": S.keys(noses)}}
    return S.scene(curves, [coincide((0, nose_segments), (u0, u1))])


def test_a_range_inside_a_segment_is_a_linear_map_by_exact_subdivision() -> None:
    """Not whole segments: r(λ) = s(1.2 + 0.5 λ) is still an equality of cubics in λ, linear in the CVs."""
    r = check(sub_scene(1.2, 1.7), every=4)
    (part,) = r.parts
    assert "not whole segments of one degree" in (part.criteria["linear"].detail or "")
    assert "equal where they agree at 4 points" in (part.criteria["linear"].detail or "")
    assert r.verdict == "guaranteed", {k: c.reason for k, c in part.criteria.items()}
    assert part.worst_key_residual < EXACT and np.all(part.frame_residuals < EXACT)


def smooth_head_scene() -> dict[str, Any]:
    """A closed head whose segments 0..2 are one cubic ``C`` cut in three; the nose's 2 segments on head 0.5..2.5.

    The nose's joint (λ = 1/2) and the head's (λ = 1/4, 3/4) differ: each side is one
    polynomial on each of the four pieces between them, and equal there.
    """
    rng = np.random.default_rng(7)
    heads, noses = {}, {}
    for t in (0, 24, 48):
        c = rng.uniform(100, 500, (4, 2))
        thirds = [sub_segment(c, CUBIC, i / 3, (i + 1) / 3) for i in range(3)]
        back = rng.uniform(100, 500, (2, 2))
        heads[t] = np.concatenate([thirds[0], thirds[1][1:], thirds[2][1:], back])[:12]
        halves = [sub_segment(c, CUBIC, 1 / 6, 1 / 2), sub_segment(c, CUBIC, 1 / 2, 5 / 6)]
        stretch = np.concatenate([halves[0], halves[1][1:]])
        noses[t] = np.concatenate([stretch, bulb(stretch[0], stretch[-1])])
    curves = {"head": {"closed": True, "keys": S.keys(heads)}, "nose": {"keys": S.keys(noses)}}
    return S.scene(curves, [coincide((0, 2), (0.5, 2.5))])


def test_ranges_of_different_extent_across_joints() -> None:
    """Two nose segments on two head segments' worth, the joints in different places."""
    (part,) = check(smooth_head_scene(), every=4).parts
    assert part.verdict == "guaranteed", {k: c.reason for k, c in part.criteria.items()}
    assert part.max_residual < EXACT
    p, ev = part_and_checker(smooth_head_scene())
    params = p.params(ev)
    assert params.lam.shape == (4 * SAMPLES,)  # λ pieces [0, 1/4], [1/4, 1/2], [1/2, 3/4], [3/4, 1]
    m = p.linear_map(ev, params)
    assert m is not None
    (_, ra, _), (_, rb, _) = m.terms
    assert ra.shape[0] == rb.shape[0] == m.offset.shape[0] == 4 * 4 - 3  # 4 points per piece, joints once
    x_a, x_b = ev.key_cvs["nose"], ev.key_cvs["head"]
    for k in range(3):
        assert np.abs(ra @ x_a[k] - rb @ x_b[k]).max() < EXACT
    moved = x_a[0].copy()
    moved[1] += 1.0  # a CV of the stretch: the map sees it
    assert np.abs(ra @ moved - rb @ x_b[0]).max() > 0.1


def test_a_misdrawn_range_is_measured_along_it() -> None:
    """Off by a slide along the head: the gap is measured in px along the whole stretch."""
    data = sub_scene(1.2, 1.7)
    data["constraints"][0]["b"].update({"from": 1.25, "to": 1.75})
    (part,) = check(data, every=8).parts
    assert part.verdict == "broken-at-keys"
    # the stretch slid by 0.05 of a quarter circle of radius 110: about 8.6 px at most
    assert 5.0 < part.worst_key_residual < 12.0


def test_different_weights_are_measured_not_guaranteed() -> None:
    """The nose's key at t=24 has its own tension: not conformal, so measured between the keys."""
    r = check(whole_scene(nose_params={24: {"tension": 0.6}}), every=2)
    (part,) = r.parts
    assert part.criteria["linear"].ok and part.criteria["keys"].ok
    assert not part.criteria["conformity"].ok
    assert r.verdict == "violated"
    assert part.max_residual > 0.5


def test_b_splines_whole_spans() -> None:
    """Uniform cubic B-splines: r's 5 CVs are s's first 5, so r on [0, 2] is s on [0, 2], span by span."""
    rng = np.random.default_rng(3)
    base = {t: rng.uniform(100, 500, (7, 2)) for t in (0, 24, 48)}
    curves = {
        "s": {"basis": "bspline", "knots": "uniform", "keys": S.keys(base)},
        "r": {"basis": "bspline", "knots": "uniform", "keys": S.keys({t: c[:5] for t, c in base.items()})},
    }
    data = S.scene(curves, [coincide((0, 2), (0, 2), "r", "s")])
    r = check(data, every=4)
    (part,) = r.parts
    assert r.verdict == "guaranteed"
    assert "whole segments of degree 3" in (part.criteria["linear"].detail or "")
    assert part.max_residual < EXACT
    p, ev = part_and_checker(data)
    m = p.linear_map(ev, p.params(ev))
    assert m is not None
    (_, ra, _), (_, rb, _) = m.terms
    assert ra.shape == (7, 5) and rb.shape == (7, 7)  # 2 spans × 4 Bézier CVs, the joint once
    assert np.abs(ra @ ev.key_cvs["r"][1] - rb @ ev.key_cvs["s"][1]).max() < EXACT


# --- the scene file --------------------------------------------------------------------

BASE = """\
inbetween: 1
canvas: {width: 640, height: 480}
timing:
  frames: [0, 24]
curves:
  head:
    closed: true
    keys:
      - {t: 0, cvs: [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [5, 0], [6, 0], [7, 0], [8, 0], [9, 0], [10, 0], [11, 0]]}
  nose:
    keys:
      - {t: 0, cvs: [[0, 0], [1, 1], [2, 2], [3, 3]]}
constraints:
"""


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        (
            "  - {kind: coincide, a: {curve: nose, from: 0, to: 1}, b: {curve: head, from: 2, to: 5}}",
            "scene.yaml:14:86: constraints[0].b.to: parameter 5 is outside the curve's range [0, 4]",
        ),
        (
            "  - {kind: coincide, a: {curve: nose, from: -0.5, to: 1}, b: {curve: head, from: 2, to: 3}}",
            "scene.yaml:14:45: constraints[0].a.from: parameter -0.5 is outside the curve's range [0, 1]",
        ),
        (
            "  - {kind: coincide, a: {curve: nose, from: end, to: 1}, b: {curve: head, from: 2, to: 3}}",
            "scene.yaml:14:54: constraints[0].a.to: an empty range: from and to are both parameter 1; "
            "give two different parameters",
        ),
        (
            "  - {kind: coincide, a: {curve: nose, from: 0, to: 1}, b: {curve: head, from: {segment: 4, u: 0}, to: 3}}",
            "scene.yaml:14:79: constraints[0].b.from: segment 4 does not exist: the curve has segments 0..3",
        ),
        (
            "  - {kind: coincide, a: {curve: noze, from: 0, to: 1}, b: {curve: head, from: 2, to: 3}}",
            "scene.yaml:14:33: constraints[0].a.curve: unknown curve 'noze'; did you mean 'nose'?",
        ),
        (
            "  - {kind: coincide, a: {curve: nose, form: 0, to: 1}, b: {curve: head, from: 2, to: 3}}",
            "scene.yaml:14:39: constraints[0].a.form: unknown field 'form'; did you mean 'from'?",
        ),
        (
            "  - {kind: coincide, a: {curve: nose, from: middle, to: 1}, b: {curve: head, from: 2, to: 3}}",
            "scene.yaml:14:45: constraints[0].a.from: expected a parameter in [0, segments], start, end or "
            "{segment: i, u: s}, got 'middle'",
        ),
        (
            "  - {kind: coincide, a: {curve: nose, from: 0, to: 1}, b: {curve: head, at: 2}}",
            "scene.yaml:14:73: constraints[0].b.at: unknown field 'at'; expected one of curve, from, to",
        ),
    ],
)
def test_invalid_ranges_are_located(tmp_path: Path, line: str, expected: str) -> None:
    path = tmp_path / "scene.yaml"
    path.write_text(BASE + line + "\n")
    res = CliRunner().invoke(main, ["validate", str(path)])
    assert res.exit_code == 2, res.output
    assert res.stdout == "" and "Traceback" not in res.stderr
    with pytest.raises(SceneError) as err:
        read_scene(path)
    got = [str(p).replace(str(path), "scene.yaml") for p in err.value.problems]
    assert got == [expected]
    assert res.stderr.replace(str(path), "scene.yaml").splitlines() == got


def test_a_valid_range_reads_start_end_and_segments(tmp_path: Path) -> None:
    path = tmp_path / "scene.yaml"
    line = "  - {kind: coincide, a: {curve: nose, from: end, to: start}, b: {curve: head, from: {segment: 2, u: 0.5}, to: 1.5}}"
    path.write_text(BASE + line + "\n")
    scene = read_scene(path).scene
    (part,) = expand(scene)[0].parts
    assert isinstance(part, CoincidePart)
    assert (part.a.lo, part.a.hi, part.b.lo, part.b.hi) == (1.0, 0.0, 2.5, 1.5)
    assert part.label == "coincide: nose from end to start on head from segment 2 u=0.5 to 1.5"


# --- the theorem: true at the keys, true on every frame ---------------------------------


@st.composite
def coincident_scenes(draw: st.DrawFn) -> dict[str, Any]:
    """Random keys of a head (closed, 3 segments) and a nose whose first segments lie on a stretch of it.

    The stretch is whole segments (the nose copies the head's CVs), a range inside one
    segment, or one across a joint that the nose's joint falls on (the nose is then the
    exact subdivision of the head); maybe reversed. The TCB values are random but the
    same for both curves, so their weights are equal.
    """
    times = sorted(draw(st.sets(st.integers(0, 48), min_size=2, max_size=4)))
    coords = st.floats(50.0, 550.0, allow_nan=False, allow_infinity=False)
    unit = st.floats(-0.9, 0.9, allow_nan=False)
    head_basis = CurveBasis("bezier", 3, 9, True)
    mode = draw(st.sampled_from(["whole", "inside", "across"]))
    if mode == "whole":
        first = draw(st.integers(0, 2))
        segments = draw(st.integers(1, 3 - first))
        u0, u1 = float(first), float(first + segments)
    elif mode == "inside":
        seg = draw(st.integers(0, 2))
        a = draw(st.floats(0.0, 0.9))
        b = draw(st.floats(a + 0.05, 1.0))
        u0, u1, segments = seg + a, seg + b, draw(st.integers(1, 2))
    else:
        seg = draw(st.integers(0, 1))
        a = draw(st.floats(0.05, 0.95))
        u0, u1, segments = seg + a, seg + 2 - a, 2  # the nose's joint on the head's
    if draw(st.booleans()):
        u0, u1 = u1, u0
    heads, noses, params = {}, {}, {}
    for t in times:
        h = np.array(draw(st.lists(st.tuples(coords, coords), min_size=9, max_size=9)))
        cuts = np.linspace(u0, u1, segments + 1)
        spans = list(zip(cuts[:-1], cuts[1:], strict=True))
        if mode == "whole":  # the head's own CVs, not a fit of them
            pieces = []
            for lo, hi in spans:
                seg = int(min(lo, hi))
                cvs = head_basis.bezier_pieces[4 * seg : 4 * seg + 4] @ h
                pieces.append(cvs if hi > lo else cvs[::-1])
        else:
            pieces = [sub_segment(h, head_basis, lo, hi) for lo, hi in spans]
        stretch = np.concatenate([pieces[0]] + [p[1:] for p in pieces[1:]])
        heads[t] = h
        noses[t] = np.concatenate([stretch, bulb(stretch[0], stretch[-1])])
        params[t] = {"tension": draw(unit), "continuity": draw(unit), "bias": draw(unit)}
    curves = {
        "head": {"closed": True, "keys": S.keys(heads, params)},
        "nose": {"keys": S.keys(noses, params)},
    }
    method = draw(st.sampled_from(["tcb", "catmull-rom", "linear"]))
    return S.scene(curves, [coincide((0, segments), (u0, u1))], method=method)


@settings(max_examples=30, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(data=coincident_scenes())
def test_coincidence_at_the_keys_holds_on_every_frame(data: dict[str, Any]) -> None:
    r = check(data, every=3)
    (part,) = r.parts
    failed = {k: c.reason for k, c in part.criteria.items() if not c.ok}
    assert r.verdict == "guaranteed", failed
    scale = 1e-9 * 550
    assert part.worst_key_residual < scale
    assert part.max_residual < scale and np.all(part.frame_residuals < scale)


def test_curves_of_different_degree() -> None:
    """A polyline's segment on a straight cubic whose CVs are evenly spaced: equal cubics in λ (one is linear)."""
    ends = {
        0: ([100.0, 100.0], [400.0, 160.0]),
        24: ([120.0, 300.0], [380.0, 120.0]),
        48: ([90.0, 200.0], [500.0, 220.0]),
    }
    curves = {
        "rail": {"keys": S.keys({t: np.linspace(p, q, 4) for t, (p, q) in ends.items()})},
        "bar": {
            "basis": "polyline",
            "keys": S.keys({t: np.array([p, q, [0.0, 0.0]]) for t, (p, q) in ends.items()}),
        },
    }
    r = check(S.scene(curves, [coincide((0, 1), (0, 1), "bar", "rail")]), every=4)
    (part,) = r.parts
    assert "not whole segments of one degree" in (part.criteria["linear"].detail or "")
    assert "agree at 4 points" in (part.criteria["linear"].detail or "")
    assert r.verdict == "guaranteed" and part.max_residual < EXACT


def test_the_overlay_labels_the_middle_of_the_stretch() -> None:
    """The sample's overlay: the nose tinted, and its tick at nose(0.5), the middle of the stretch."""
    from inbetween_cli.pipeline import check as check_scene
    from inbetween_cli.pipeline import overlay_plan, plan
    from inbetween_cli.render.build import FrameBuilder

    path = Path(__file__).resolve().parents[2] / "samples" / "coincide.yaml"
    scene = read_scene(path).scene
    job, rig = plan(scene, 0, 24), compile_scene(scene)
    overlay = overlay_plan(scene, check_scene(scene, str(path), job, rig=rig), job, rig)
    frames = list(FrameBuilder(scene, rig).frames(job.frames, job.times))
    for frame in (0, 11, 24):
        review = overlay.annotate(frames[frame], frame, float(job.times[frame]), rig)
        label = "coincide: nose from 0 to 1 on snout from 1 to 2"
        (tick,) = [g for g in review.glyphs if g.shape in ("tick", "cross") and label in g.title]
        assert tick.shape == "tick"
        nose = rig.cvs(np.array([float(job.times[frame])]))["nose"][0]
        expected = rig.curves["nose"].basis.at(np.array([0.5])) @ nose
        assert np.allclose([tick.x, tick.y], expected[0], atol=1e-9)
        assert any(p.id == "tint coincide" for p in review.overlay)
