"""The theorem one dimension up: a tie between a surface and a curve true in the keys is true on every frame.

Hypothesis draws random patches (Bézier or B-spline, degrees 1-3, open or closed),
random key times, methods and per-key TCB and ease, random surface keys, and a tie
(a point ``S(u, v) = c(p)``, or an iso-line ``u = u_0`` / ``v = v_0`` that is the
curve) made true in every key; the checker's four criteria then hold and the
residual stays at round-off on every frame, measured by evaluating both sides
independently of the tie's linear map.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.trajectory import Track
from inbetween_cli.scene.load import read_scene
from inbetween_cli.scene.model import Curve, Patch, PatchIso, PatchPoint
from inbetween_cli.surface import frames
from inbetween_cli.surface.animated import PatchRig
from inbetween_cli.surface.patch import PatchBasis
from inbetween_cli.surface.ties import check_tie
from inbetween_cli.timeline import CurveRig

sys.path.insert(0, str(Path(__file__).parent))
import patches  # noqa: E402

METHODS = ("linear", "catmull-rom", "tcb", "natural")


@st.composite
def direction(draw: st.DrawFn) -> CurveBasis:
    kind = draw(st.sampled_from(("bezier", "bspline")))
    d = draw(st.integers(1, 3))
    segments = draw(st.integers(1, 3))
    closed = draw(st.booleans())
    if kind == "bezier":
        if closed:
            return CurveBasis("bezier", d, d * max(segments, 2 if d == 1 else 1), True)
        return CurveBasis("bezier", d, d * segments + 1)
    if closed:
        return CurveBasis("bspline", d, max(d + 1, segments + 1), True)
    return CurveBasis("bspline", d, d + segments)


@st.composite
def track(draw: st.DrawFn, method: str | None = None, least: int = 2) -> Track:
    k = draw(st.integers(least, 4))
    steps = draw(st.lists(st.floats(1.0, 20.0), min_size=k - 1, max_size=k - 1))
    times = tuple(float(v) for v in np.cumsum([0.0, *steps]))
    unit = st.floats(-1.0, 1.0)
    params = {
        name: tuple(
            draw(
                st.lists(
                    unit if name in ("tension", "continuity", "bias") else st.floats(0, 1),
                    min_size=k,
                    max_size=k,
                )
            )
        )
        for name in ("tension", "continuity", "bias", "ease_in", "ease_out")
    }
    return Track(
        times=times,
        method=method or draw(st.sampled_from(METHODS)),
        ends=draw(st.sampled_from(("natural", "zero-velocity"))),
        **params,
    )


def curve_rig(name: str, basis: CurveBasis, tr: Track, keys: np.ndarray) -> CurveRig:
    return CurveRig(name, basis, tr, keys, Curve.model_construct(keys=[]))


@st.composite
def tied(
    draw: st.DrawFn, method: str | None = None, least: int = 2
) -> tuple[PatchRig, CurveRig, PatchPoint | PatchIso, float]:
    """A surface, a curve and a tie true in every key, on one track; and the scale of the data."""
    basis = PatchBasis(draw(direction()), draw(direction()))
    tr = draw(track(method, least))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    k, (r, c) = len(tr.times), basis.shape
    scale = 100.0
    keys = rng.standard_normal((k, r, c, 3)) * scale
    flat = keys.reshape(k, r * c, 3)
    kind = draw(st.sampled_from(("point", "iso-u", "iso-v")))
    tie: PatchPoint | PatchIso
    if kind == "point":
        u = draw(st.floats(0.0, float(basis.u.segments)))
        v = draw(st.floats(0.0, float(basis.v.segments)))
        cb = CurveBasis("bezier", 3, 7)
        p = draw(st.floats(0.0, 2.0))
        ckeys = rng.standard_normal((k, 7, 3)) * scale
        on_surface = np.einsum("s,ksd->kd", basis.point_rows(np.array([u]), np.array([v]))[0], flat)
        on_curve = np.einsum("n,knd->kd", cb.at(np.array([p]))[0], ckeys)
        ckeys += (on_surface - on_curve)[:, None, :]  # a translation moves the curve's point by itself
        tie = PatchPoint(kind="point", uv=(u, v), curve="c", at=p)
    elif kind == "iso-u":
        u0 = draw(st.floats(0.0, float(basis.u.segments)))
        cb = basis.v
        ckeys = np.einsum("ps,ksd->kpd", basis.iso_u(u0), flat)
        tie = PatchIso(kind="iso", u=u0, curve="c")
    else:
        v0 = draw(st.floats(0.0, float(basis.v.segments)))
        cb = basis.u
        row = basis.v.at(np.array([v0]))[0]
        ckeys = np.einsum("rc,c,krcd->krd", np.ones((r, c)), row, keys)
        tie = PatchIso(kind="iso", v=v0, curve="c")
    rig = PatchRig("s", basis, tr, keys, Patch.model_construct(keys=[]))
    return rig, curve_rig("c", cb, tr, ckeys), tie, scale


def independent_residual(rig: PatchRig, curve: CurveRig, tie: PatchPoint | PatchIso, t: np.ndarray) -> float:
    """Both sides evaluated from the bases, not from the tie's map: the largest distance."""
    grids, cvs = rig.cvs(t), curve.cvs(t)
    worst = 0.0
    for grid, c in zip(grids, cvs, strict=True):
        if isinstance(tie, PatchPoint):
            a = rig.basis.evaluate(grid, np.array([tie.uv[0]]), np.array([tie.uv[1]]))[0, 0]
            b = curve.basis.at(np.array([float(tie.at)]))[0] @ c  # type: ignore[arg-type]
            worst = max(worst, float(np.linalg.norm(a - b)))
        else:
            # the curve's points at a few parameters against the surface's iso-line there
            s = np.linspace(0.0, curve.basis.segments, 7)
            b = curve.basis.at(s) @ c
            if tie.u is not None:
                a = rig.basis.evaluate(grid, np.array([float(tie.u)]), s)[0]
            else:
                a = rig.basis.evaluate(grid, s, np.array([float(tie.v)]))[:, 0]  # type: ignore[arg-type]
            worst = max(worst, float(np.max(np.linalg.norm(a - b, axis=1))))
    return worst


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tied())
def test_a_tie_true_in_the_keys_is_true_on_every_frame(case: tuple) -> None:
    rig, curve, tie, scale = case
    t = np.linspace(rig.track.times[0] - 2.0, rig.track.times[-1] + 2.0, 41)
    result = check_tie(0, rig, curve, tie, t, 1e-6 * scale)
    assert all(c.ok for c in result.criteria.values()), result.criteria
    assert result.verdict == "guaranteed"
    assert result.max_residual <= 1e-9 * scale
    assert independent_residual(rig, curve, tie, t) <= 1e-9 * scale


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tied(method="tcb", least=3), st.floats(0.2, 0.9))
def test_different_weights_lose_the_guarantee(case: tuple, tension: float) -> None:
    rig, curve, tie, scale = case
    tr = curve.track
    params = list(tr.param("tension"))
    params[1] = params[1] - tension if params[1] > 0 else params[1] + tension  # an inner key's tangents
    other = Track(
        tr.times, tr.method, tr.ends, tuple(params), tr.continuity, tr.bias, tr.ease_in, tr.ease_out
    )
    moved = curve_rig("c", curve.basis, other, curve.keys)
    t = np.linspace(rig.track.times[0], rig.track.times[-1], 41)
    result = check_tie(0, rig, moved, tie, t, 1e-6 * scale)
    assert result.criteria["keys"].ok and result.criteria["linear"].ok
    assert not result.criteria["conformity"].ok
    assert result.verdict in ("observed", "violated")


# --- in a scene -----------------------------------------------------------------------------


def test_the_pod_ties_are_guaranteed_and_a_tie_off_the_keys_is_broken(tmp_path: Path) -> None:
    ties = (
        "[{kind: iso, u: start, curve: pole, name: bottom}, {kind: point, uv: [0, 1.5], curve: pole, at: 2},"
        " {kind: iso, u: 0.5, curve: ring, name: off}]"
    )
    result = frames.build(read_scene(patches.pod_scene(tmp_path, ties)), ".obj", samples=2)
    verdicts = {r.name: r.verdict for r in result.ties}
    assert verdicts == {"bottom": "guaranteed", "pod-point-1": "guaranteed", "off": "broken-at-keys"}
    off = result.ties[2]
    assert "off by" in off.criteria["keys"].reason and off.criteria["keys"].fix


def test_a_curve_on_its_own_track_is_measured_not_guaranteed(tmp_path: Path) -> None:
    path = patches.pod_scene(
        tmp_path, "[{kind: iso, u: start, curve: pole}]", "interpolation: {method: step}"
    )
    (tie,) = frames.build(read_scene(path), ".obj", samples=2).ties
    assert not tie.criteria["conformity"].ok
    assert tie.criteria["conformity"].fix
    # held (step) against TCB: between the keys the pole curve lags the surface's pole
    assert tie.verdict == "violated" and tie.max_residual > 1.0
