"""Exact bounds over continuous time (constraints/bounds.py, issue 13 §7.2).

Each exact bound is at least the residual at 10⁵ times of the scene (fewer in the
property test and the other methods, to keep the suite quick), and its value
is that of a local refinement around its time ``t*`` (a search on a
tiny window of the part's own residual, on nested grids) to 1e-9 relative (1e-10 absolute for
residuals at round-off level).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetween_cli.constraints.bounds import Bound, part_bound
from inbetween_cli.constraints.detect import detect
from inbetween_cli.constraints.evaluate import Evaluator
from inbetween_cli.constraints.kinds import Part
from inbetween_cli.constraints.parts import expand
from inbetween_cli.scene.load import load_scene
from inbetween_cli.timeline import Rig, compile_scene

from . import _scenes as S

SPAN = (0.0, 48.0)
DENSE = 100_000


def residual(rig: Rig, part: Part[Any], params: Any, times: np.ndarray) -> np.ndarray:
    """The part's own residual at ``times`` (the sampler's function)."""
    ev = Evaluator(rig, np.arange(times.shape[0]), np.asarray(times, dtype=np.float64), samples=0)
    return detect(ev, [part], [params])[0].frame_residuals


def refine(rig: Rig, part: Part[Any], params: Any, t: float, width: float = 1e-3) -> float:
    """The largest residual near ``t``: grids of 801 times on ever smaller windows around the best."""
    best_t, best = t, -np.inf
    for _ in range(4):
        lo, hi = max(SPAN[0], best_t - width), min(SPAN[1], best_t + width)
        grid = np.linspace(lo, hi, 801)
        r = residual(rig, part, params, grid)
        i = int(np.argmax(r))
        if r[i] > best:
            best_t, best = float(grid[i]), float(r[i])
        width = 2 * (hi - lo) / 800
    return best


def bounds_of(data: dict[str, Any]) -> list[tuple[Part[Any], Any, Bound | None, Rig]]:
    scene = S.validated(data)
    rig = compile_scene(scene)
    ev = Evaluator(rig, np.arange(49), np.arange(49.0), samples=0)
    out = []
    for spec in expand(scene):
        for part in spec.parts:
            params = part.params(ev)
            out.append((part, params, part_bound(ev, part, params, SPAN), rig))
    return out


def assert_exact(part: Part[Any], params: Any, bound: Bound | None, rig: Rig, dense: int = DENSE) -> None:
    assert bound is not None and bound.exact, part.label
    assert SPAN[0] <= bound.t <= SPAN[1]
    sampled = residual(rig, part, params, np.linspace(*SPAN, dense)).max()
    # exact up to the round-off of evaluating the residual itself (~1e-16 relative)
    assert bound.value >= sampled * (1 - 1e-12) - 1e-12, (part.label, bound, sampled)
    near = refine(rig, part, params, bound.t)
    assert abs(bound.value - near) <= 1e-9 * abs(near) + 1e-10, (part.label, bound, near)


CONSTRAINTS = [
    S.ATTACH,
    {"kind": "area", "curve": "head"},
    {"kind": "distance", "a": {"curve": "nose", "at": "end"}, "b": {"curve": "head", "at": 0.3}},
    {
        "kind": "point",
        "a": {"curve": "nose", "at": "end"},
        "b": {"curve": "head", "at": {0: 0.5, 24: 2.7, 48: 1.2}},
    },
    {"kind": "tangent", "a": {"curve": "nose", "at": 2}, "b": {"curve": "head", "at": {0: 0.2, 48: 3.6}}},
]


@pytest.mark.parametrize("method", ["step", "linear", "catmull-rom", "tcb", "natural"])
def test_exact_bounds_on_mickey(method: str) -> None:
    data = S.mickey(
        CONSTRAINTS,
        method=method,
        u={0: 1.5, 24: 1.9, 48: 1.2},
        head_params={24: {"ease_in": 0.7, "ease_out": 0.3, "tension": 0.4}},
        nose_params={0: {"bias": 0.5}, 48: {"continuity": -0.3}},
    )
    found = bounds_of(data)
    assert len(found) == 6  # attach: point and tangent
    for part, params, bound, rig in found:
        assert_exact(part, params, bound, rig, DENSE if method == "tcb" else 20_001)


def test_a_peak_between_samples_is_found() -> None:
    """A distance that holds at every frame and sample but not in between (sampled once per frame)."""
    data = S.mickey(
        [{"kind": "distance", "a": {"curve": "nose", "at": "end"}, "b": {"curve": "head", "at": 0.3}}],
        rotations={0: 0.0, 24: 35.0, 48: -25.0},
    )
    ((part, params, bound, rig),) = bounds_of(data)
    assert bound is not None
    at_frames = residual(rig, part, params, np.arange(49.0)).max()
    assert bound.value > at_frames  # the largest gap is between frames
    assert bound.t != round(bound.t)


def test_angle_and_clamped_have_no_exact_bound() -> None:
    angle = {
        "kind": "angle",
        "a": {"curve": "nose", "at": 2},
        "b": {"curve": "head", "at": 1.0},
        "degrees": 30,
    }
    ((_, _, bound, _),) = bounds_of(S.mickey([angle]))
    assert bound is None
    for _, _, bound, _ in bounds_of(S.mickey(CONSTRAINTS, method="clamped")):
        assert bound is None


def test_one_time_span() -> None:
    data = S.mickey([CONSTRAINTS[2]])
    scene = S.validated(data)
    rig = compile_scene(scene)
    ev = Evaluator(rig, np.arange(49), np.arange(49.0), samples=0)
    (part,) = expand(scene)[0].parts
    params = part.params(ev)
    bound = part_bound(ev, part, params, (10.0, 10.0))
    assert bound == Bound(float(residual(rig, part, params, np.array([10.0]))[0]), 10.0, True)


unit = st.floats(-1.0, 1.0, allow_nan=False)
ease = st.floats(0.0, 1.0, allow_nan=False)


@st.composite
def key_params(draw: st.DrawFn, times: list[float]) -> dict[float, dict[str, float]]:
    out = {}
    for t in times:
        p = {name: draw(unit) for name in ("tension", "continuity", "bias")}
        if draw(st.booleans()):
            p.update(ease_in=draw(ease), ease_out=draw(ease))
        out[t] = p
    return out


@st.composite
def scenes(draw: st.DrawFn) -> dict[str, Any]:
    middle = draw(st.floats(4.0, 44.0, allow_nan=False))
    times = [0.0, round(middle, 3), 48.0]
    rotations = {t: draw(st.floats(-60.0, 60.0, allow_nan=False)) for t in times}
    u: float | dict[float, float] = draw(st.floats(0.0, 4.0, allow_nan=False))
    if draw(st.booleans()):
        u = {t: draw(st.floats(0.0, 4.0, allow_nan=False)) for t in times}
    constraints = [
        S.ATTACH,
        {"kind": "area", "curve": "head"},
        {
            "kind": "distance",
            "a": {"curve": "nose", "at": "end"},
            "b": {"curve": "head", "at": draw(st.floats(0.0, 4.0, allow_nan=False))},
        },
    ]
    return S.mickey(
        constraints,
        rotations=rotations,
        u=u,
        method=draw(st.sampled_from(["step", "linear", "catmull-rom", "tcb", "natural"])),
        head_params=draw(key_params(times)),
        nose_params=draw(key_params(times)),
    )


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_bounds_property(data: dict[str, Any]) -> None:
    for part, params, bound, rig in bounds_of(data):
        assert_exact(part, params, bound, rig, dense=4_801)


def test_cyclic_tracks_have_exact_bounds_across_the_wrap(tmp_path: Path) -> None:
    """A cyclic track's key times repeat every period: the pieces are cut there too (two cycles)."""
    text = Path("samples/lantern-cycle.yaml").read_text()
    text = text.replace("frames: [0, 23]", "frames: [0, 48]")
    text = text.replace("ends: cyclic}", "ends: cyclic, period: 24}")
    text = text[: text.index("constraints:")] + (
        "constraints:\n"
        "  - {kind: area, curve: lantern}\n"
        "  - {kind: distance, a: {curve: tassel, at: end}, b: {curve: cord, at: end}}\n"
        "  - {kind: point, a: {curve: tassel, at: end}, b: {curve: lantern, at: {0: 0.5, 40: 3.5}}}\n"
    )
    path = tmp_path / "cycle.yaml"
    path.write_text(text)
    scene = load_scene(path)
    rig = compile_scene(scene)
    assert rig.curves["lantern"].track.cyclic
    ev = Evaluator(rig, np.arange(49), np.arange(49.0), samples=0)
    parts = [p for spec in expand(scene) for p in spec.parts]
    assert len(parts) == 3
    for part in parts:
        params = part.params(ev)
        assert_exact(part, params, part_bound(ev, part, params, SPAN), rig, 20_001)
