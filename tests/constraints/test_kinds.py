"""Part kinds live in one module each: a made-up kind, written and registered here alone,
goes through the checker, detection, the report, snap and the overlay, and can give its own
exact bound.

The made-up kind is ``level``: ``a`` is at the height of ``b`` plus ``rise``,
``a_y = b_y + rise``, an affine map of the CVs (linear when ``rise = 0``).
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, get_args

import numpy as np
import pytest
from numpy.polynomial import Chebyshev

from inbetween_cli import pipeline, snap
from inbetween_cli.constraints import criteria
from inbetween_cli.constraints.bounds import Bound, exact_bound, extrema, residual_at, side_poly
from inbetween_cli.constraints.criteria import Criterion
from inbetween_cli.constraints.evaluate import Evaluator
from inbetween_cli.constraints.kinds import PART_KINDS, SCENE_KINDS, NoParams, PairPart, expands, register
from inbetween_cli.constraints.kinds.base import Array
from inbetween_cli.constraints.parts import Builder, ConstraintSpec, expand
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.report import to_json, to_markdown
from inbetween_cli.scene.model import Constraint, CurveRef, Scene
from inbetween_cli.timeline import Rig, compile_scene

from ._scenes import ATTACH, mickey, validated


@dataclass(frozen=True, kw_only=True)
class LevelPart(PairPart[NoParams]):
    """``a_y = b_y + rise``."""

    kind = "level"
    unit = "scene units"
    rise: float = 0.0

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        return point_tolerance

    def params(self, ev: Evaluator) -> NoParams:
        return NoParams()

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        return np.abs(ev.side(self.a, 0, idx)[:, 1] - ev.side(self.b, 0, idx)[:, 1] - self.rise)

    def linear(self, ev: Evaluator, params: NoParams) -> Criterion:
        if self.rise:
            return criteria.affine(ev, self, "a level with a rise: an affine map")
        return Criterion(True, "a level is a linear map of the CVs (made up in test_kinds)")

    def snap_target(self, plan: object, rig: Rig, t: float) -> tuple[Array, Array]:
        row, eb = self.snap_sides(rig, t)
        ea = row @ rig.curves[self.a.curve].cvs(np.array([t]))[0]
        return row, np.array([ea[0], eb[1] + self.rise])


def _level(builder: Builder, c: Any) -> list[LevelPart]:
    a, b = builder.where(c.a), builder.where(c.b)
    tol = builder.tol(LevelPart, c.tolerance, LevelPart.unit)
    return [LevelPart(label=f"level: {a.text} with {b.text}", tolerance=tol, a=a, b=b, rise=c.rise)]


@dataclass(frozen=True, kw_only=True)
class PeakLevelPart(LevelPart):
    """A level that gives its own exact bound: ``a_y − b_y − rise`` is a polynomial on each
    piece, so its absolute value is largest where it is smallest or largest."""

    kind = "peak-level"

    def bound(self, ev: Evaluator, params: NoParams, span: tuple[float, float]) -> Bound | None:
        def peaks(rig: Rig, lo: float, hi: float) -> list[float]:
            a, b = side_poly(rig, self.a, 0, lo, hi), side_poly(rig, self.b, 0, lo, hi)
            gap = np.zeros(max(a.degree, b.degree) + 1)
            gap[: a.degree + 1] += a.coef[:, 1]
            gap[: b.degree + 1] -= b.coef[:, 1]
            gap[0] -= self.rise
            return extrema(Chebyshev(gap, domain=[lo, hi]), lo, hi)

        return exact_bound(ev, self, params, span, peaks)


def _peak_level(builder: Builder, c: Any) -> list[PeakLevelPart]:
    a, b = builder.where(c.a), builder.where(c.b)
    tol = builder.tol(PeakLevelPart, c.tolerance, PeakLevelPart.unit)
    return [PeakLevelPart(label=f"peak level: {a.text} with {b.text}", tolerance=tol, a=a, b=b)]


@pytest.fixture
def level() -> Iterator[None]:
    """Register the made-up kind for one test (the registry is global)."""
    register(LevelPart)
    expands("level")(_level)
    yield
    del PART_KINDS["level"], SCENE_KINDS["level"]


@pytest.fixture
def peak_level(level: None) -> Iterator[None]:
    """Register the made-up kind with its own bound for one test, besides ``level``."""
    register(PeakLevelPart)
    expands("peak-level")(_peak_level)
    yield
    del PART_KINDS["peak-level"], SCENE_KINDS["peak-level"]


def level_constraint(a: str, b: str, rise: float = 0.0, kind: str = "level") -> SimpleNamespace:
    """A scene constraint of the made-up kind (the scene model admits only its own kinds)."""
    return SimpleNamespace(
        kind=kind,
        name=f"level-{a}-{b}".replace(" ", ""),
        a=CurveRef(curve=a.split()[0], at=a.split()[1]),
        b=CurveRef(curve=b.split()[0], at=float(b.split()[1])),
        tolerance=None,
        rise=rise,
    )


def with_levels(monkeypatch: pytest.MonkeyPatch, module: Any, *levels: SimpleNamespace) -> None:
    """Make ``module.expand`` add the made-up constraints after the scene's own."""

    def more(scene: Scene) -> tuple[ConstraintSpec, ...]:
        builder = Builder(scene)
        extra = [builder.expand(len(scene.constraints) + i, c) for i, c in enumerate(levels)]
        return expand(scene) + tuple(extra)

    monkeypatch.setattr(module, "expand", more)


def test_made_up_kind_goes_through_check_detection_and_report(
    level: None, monkeypatch: pytest.MonkeyPatch
) -> None:
    s = validated(mickey([ATTACH]))
    # nose's start is on head at 1.5 at every key: the same point, so the same height
    with_levels(
        monkeypatch,
        pipeline,
        level_constraint("nose start", "head 1.5"),
        level_constraint("nose end", "head 0"),
    )
    checked = pipeline.check(s, "test", pipeline.plan(s))
    attach, same, other = checked.results
    assert attach.verdict == "guaranteed"
    (part,) = same.parts
    assert (same.kind, part.kind, part.unit) == ("level", "level", "scene units")
    assert same.verdict == "guaranteed", {k: c.reason for k, c in part.criteria.items()}
    assert part.criteria["linear"].reason == "a level is a linear map of the CVs (made up in test_kinds)"
    assert "nose and head interpolate their CVs with the same weights" in part.criteria["conformity"].reason
    assert part.frame_residuals.shape == (49,) and np.all(part.frame_residuals < 1e-9)
    assert part.positions is not None and part.positions.shape == (49, 2)  # the overlay's marker
    (far,) = other.parts
    assert other.verdict == "broken-at-keys"
    assert far.worst_key_residual > 1.0
    assert far.criteria["keys"].reason.startswith("fails at the key t=")

    report = json.loads(to_json(checked.report))
    assert [c["kind"] for c in report["constraints"]] == ["attach", "level", "level"]
    assert report["constraints"][1]["parts"][0]["label"] == "level: nose at start with head at 1.5"
    assert report["summary"]["guaranteed"] == 2 and report["summary"]["broken-at-keys"] == 1
    assert "- **level: nose at end with head at 0**: broken-at-keys" in to_markdown(checked.report)


def test_made_up_affine_kind_asks_the_weights(level: None, monkeypatch: pytest.MonkeyPatch) -> None:
    """A kind can lean on the shared criteria: an affine map needs weights that sum to one."""
    data = mickey([ATTACH])
    for key in data["curves"]["nose"]["keys"]:
        key["cvs"] = (np.array(key["cvs"]) + [0.0, 7.0]).tolist()  # nose 7 px lower: a rise of 7
    s = validated(data)
    with_levels(monkeypatch, pipeline, level_constraint("nose start", "head 1.5", rise=7.0))
    r = pipeline.check(s, "test", pipeline.plan(s)).results[-1]
    assert r.verdict == "guaranteed"
    linear = r.parts[0].criteria["linear"]
    assert "kept by interpolation, since every frame's weights sum to one" in linear.reason
    assert "Σ_λ α_λ(t) = 1 on every frame" in (linear.detail or "")


def test_snap_asks_the_made_up_kind(level: None, monkeypatch: pytest.MonkeyPatch) -> None:
    data = mickey([ATTACH])
    s = validated(data)
    lift = level_constraint("nose end", "head 0")
    with_levels(monkeypatch, snap, lift)
    keys, moves = snap.snap_keys(s, shorten=False)
    assert moves and {m.curve for m in moves} == {"nose"}
    before = np.array([k.cvs for k in s.curves["nose"].keys])
    assert np.array_equal(keys["nose"][..., 0], before[..., 0])  # only heights moved
    for name, curve in data["curves"].items():
        for k, key in enumerate(curve["keys"]):
            key["cvs"] = keys[name][k].tolist()
    moved = validated(data)
    with_levels(monkeypatch, pipeline, lift)
    attach, r = pipeline.check(moved, "test", pipeline.plan(moved)).results
    assert r.parts[0].criteria["keys"].ok and r.parts[0].worst_key_residual < 1e-9
    assert attach.verdict == "guaranteed"  # the nose's start did not move


def test_made_up_kind_gives_its_own_exact_bound(peak_level: None, monkeypatch: pytest.MonkeyPatch) -> None:
    """The checker asks the kind (Part.bound): its exact bound is in the report; without one, sampled."""
    s = validated(mickey([ATTACH]))
    # nose's end is not at head's height at 0: not guaranteed, so the bound is asked of the kind
    plain_c = level_constraint("nose end", "head 0")
    peak_c = level_constraint("nose end", "head 0", kind="peak-level")
    with_levels(monkeypatch, pipeline, plain_c, peak_c)
    checked = pipeline.check(s, "test", pipeline.plan(s))
    _, plain, peak = checked.results
    assert plain.parts[0].bound is not None and not plain.parts[0].bound.exact  # no bound of its own
    (part,) = peak.parts
    assert part.bound is not None and part.bound.exact
    assert part.bound.value >= part.max_residual  # at least every sampled residual

    # the value is the kind's own: its residual's maximum over continuous time
    (made,) = Builder(s).expand(2, peak_c).parts
    rig = compile_scene(s)
    ev = Evaluator(rig, np.arange(49), np.arange(49.0), samples=0)
    assert made.bound(ev, NoParams(), (0.0, 48.0)) == part.bound
    sampled = residual_at(rig, made, NoParams(), np.linspace(0.0, 48.0, 20_001)).max()
    assert sampled <= part.bound.value <= sampled * (1 + 1e-6)

    report = json.loads(to_json(checked.report))
    shown = report["constraints"][2]["parts"][0]["bound"]
    assert (shown["value"], shown["t"], shown["exact"]) == (
        float(f"{part.bound.value:.12g}"),
        part.bound.t,
        True,
    )
    assert report["constraints"][1]["parts"][0]["bound"]["exact"] is False


@dataclass(frozen=True, kw_only=True)
class TurnPart(LevelPart):
    """A level drawn as both directions (the kind picks its overlay glyph)."""

    kind = "turn"
    glyph = "directions"


def test_the_overlay_draws_what_the_kind_says(level: None, monkeypatch: pytest.MonkeyPatch) -> None:
    """A made-up pair kind draws both ends (PairPart's glyph); one that says ``directions``, arrows."""
    register(TurnPart)
    expands("turn")(lambda builder, c: [TurnPart(**vars(_level(builder, c)[0]))])  # a level, turned
    try:
        s = validated(mickey([ATTACH]))
        with_levels(monkeypatch, pipeline, level_constraint("nose end", "head 0"))
        job, rig = pipeline.plan(s, 12, 12), compile_scene(s)
        (frame,) = FrameBuilder(s, rig).frames(job.frames, job.times)
        review = pipeline.overlay_plan(s, pipeline.check(s, "test", job, rig=rig), job, rig)
        ends = review.annotate(frame, 0, float(job.times[0]), rig)
        assert [g.shape for g in ends.glyphs if g.title == "b: head at 0"] == ["circle"]
        assert not [g for g in ends.glyphs if g.shape == "arrow" and "nose at end" in g.title]

        with_levels(monkeypatch, pipeline, level_constraint("nose end", "head 0", kind="turn"))
        review = pipeline.overlay_plan(s, pipeline.check(s, "test", job, rig=rig), job, rig)
        turned = review.annotate(frame, 0, float(job.times[0]), rig)
        arrows = [g.title for g in turned.glyphs if g.shape == "arrow" and g.title]
        assert "a′ direction: nose at end" in arrows and "b′ direction: head at 0" in arrows
        assert not [g for g in turned.glyphs if g.title == "b: head at 0"]
    finally:
        del PART_KINDS["turn"], SCENE_KINDS["turn"]


def test_a_kind_name_is_taken_once(level: None) -> None:
    @dataclass(frozen=True, kw_only=True)
    class Other(LevelPart):
        kind = "level"

    with pytest.raises(ValueError, match="part kind 'level' is already LevelPart"):
        register(Other)
    with pytest.raises(ValueError, match="'level' already expands"):
        expands("level")(lambda b, c: [])


def test_every_scene_kind_has_an_expansion() -> None:
    kinds = {get_args(m.model_fields["kind"].annotation)[0] for m in get_args(get_args(Constraint)[0])}
    assert kinds <= set(SCENE_KINDS)
    assert {"point", "derivative", "angle", "distance", "area", "inside", "outside"} <= set(PART_KINDS)
