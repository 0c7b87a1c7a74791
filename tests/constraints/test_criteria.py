"""The four association criteria, each broken on its own (docs/theory.md).

Every scene here satisfies its constraint at every key (unless the test is about
the keys), so exactly one criterion fails; the verdict must say "not guaranteed"
and the failing criterion's reason must name the curve, the key time or the
parameter a user would fix.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from inbetween_cli.constraints import criteria as criteria_module
from inbetween_cli.constraints.check import CRITERIA, ConstraintResult, PartResult
from inbetween_cli.geom import trajectory
from inbetween_cli.snap import snap_keys

from ._scenes import ATTACH, CENTRE, circle_cvs, keys, mickey, result, results, scene, validated

MOVING = {0: 0.2, 24: 0.6, 48: 0.4}


def failing(part: PartResult) -> dict[str, str]:
    return {name: c.reason for name, c in part.criteria.items() if not c.ok}


def only_failing(r: ConstraintResult, criterion: str) -> list[str]:
    """Reasons of ``criterion`` in every part, asserting it is the only one failing."""
    reasons = []
    for part in r.parts:
        bad = failing(part)
        assert set(bad) == {criterion}, (part.label, bad)
        reasons.append(bad[criterion])
    return reasons


def details(r: ConstraintResult, criterion: str) -> list[str]:
    """The math line (``detail``) of ``criterion`` in every part."""
    return [part.criteria[criterion].detail or "" for part in r.parts]


def snapped(data: dict[str, Any]) -> dict[str, Any]:
    keys, _ = snap_keys(validated(data), shorten=False)
    for name, curve in data["curves"].items():
        for k, key in enumerate(curve["keys"]):
            key["cvs"] = keys[name][k].tolist()
    return data


def test_the_baseline_scene_is_guaranteed() -> None:
    """The scene every test below breaks in one way: all four criteria pass."""
    r = result(mickey([ATTACH]))
    assert r.verdict == "guaranteed"
    for part in r.parts:
        assert set(part.criteria) == set(CRITERIA)
        assert not failing(part)
        assert part.max_residual < 1e-9


# --- 1. linear --------------------------------------------------------------------------


def test_parameter_varying_attach_is_not_guaranteed() -> None:
    """Fig. 1.3: the nose sits at head 0.2, 0.6, 0.4 in the keys; it holds at every key only."""
    moving = {**ATTACH, "b": {"curve": "head", "at": MOVING}}
    r = result(mickey([moving], u=MOVING))
    assert r.verdict == "violated"
    reasons = only_failing(r, "linear")
    for reason in reasons:
        assert "moves between keys" in reason
        assert "head" in reason
        assert "(0.2 at t=0, 0.6 at t=24, 0.4 at t=48)" in reason
    point = r.parts[0]
    assert point.worst_key_residual < 1e-9  # true at the keys ...
    assert point.max_residual > 1.0  # ... the nose flies off in between
    assert 0 < point.worst_t < 48 and point.worst_t not in (0, 24, 48)


def test_area_is_not_linear() -> None:
    r = result(mickey([{"kind": "area", "curve": "head"}]))
    assert r.verdict == "violated"
    (reason,) = only_failing(r, "linear")
    assert reason == "head's area can change between keys: an area is not kept by interpolation"
    assert "quadratic" in details(r, "linear")[0]


@pytest.mark.parametrize("kind", ["inside", "outside"])
def test_inclusion_is_not_linear(kind: str) -> None:
    big = circle_cvs(CENTRE, 150)
    where = CENTRE if kind == "inside" else CENTRE + [0, 300]
    dot = circle_cvs(np.asarray(where), 10)
    data = scene(
        {
            "big": {"closed": True, "keys": keys({0: big, 48: big})},
            "dot": {"closed": True, "keys": keys({0: dot, 48: dot})},
        },
        [{"kind": kind, "curve": "dot", "of": "big"}],
    )
    r = result(data)
    assert r.verdict == "observed"
    (reason,) = only_failing(r, "linear")
    assert "inequality" in reason


# --- 2. keys ----------------------------------------------------------------------------


def test_constraint_false_at_one_key_is_broken_at_keys() -> None:
    data = mickey([ATTACH])
    data["curves"]["nose"]["keys"][1]["cvs"][0][0] += 3.0  # the nose's start, at t=24 only
    r = result(data)
    assert r.verdict == "broken-at-keys"
    point, tangent = r.parts
    assert point.verdict == tangent.verdict == "broken-at-keys"
    reason = only_failing(r, "keys")[0]
    assert reason.startswith("fails at the key t=24: off by 3 px, more than the tolerance 0.0008 px"), reason
    assert details(r, "keys")[0].startswith(
        "worst key t=24: residual 3 px > tolerance 0.0008 px; the theorem"
    )
    assert point.worst_key_t == 24
    assert point.worst_key_residual == pytest.approx(3.0)


def test_keys_within_tolerance_pass() -> None:
    """Tolerance is the scene's: a 1e-4 error at one key is far below 8e-4."""
    data = mickey([ATTACH])
    data["curves"]["nose"]["keys"][1]["cvs"][0][0] += 1e-4
    data["curves"]["nose"]["keys"][1]["cvs"][1][0] += 1e-4  # keep the tangent
    r = result(data)
    assert r.parts[0].criteria["keys"].ok
    assert r.parts[0].worst_key_residual == pytest.approx(1e-4, rel=1e-3)
    assert r.verdict == "guaranteed"
    # a tighter scene tolerance turns the same scene into broken-at-keys
    data["tolerance"] = 1e-5
    assert result(data).verdict == "broken-at-keys"


# --- 3. conformity ----------------------------------------------------------------------


def test_tension_difference_breaks_conformity() -> None:
    r = result(mickey([ATTACH], nose_params={24: {"tension": 0.2}}))
    assert r.verdict == "violated"
    for reason in only_failing(r, "conformity"):
        assert reason.startswith("nose and head have different tension at t=24 (0.2 vs 0)"), reason


@pytest.mark.parametrize(
    ("field", "value", "shown"),
    [
        ("tension", -0.5, "tension"),
        ("continuity", 0.3, "continuity"),
        ("bias", 0.7, "bias"),
        ("ease_in", 0.5, "ease-in"),
        ("ease_out", 0.25, "ease-out"),
    ],
)
def test_every_per_key_parameter_is_compared(field: str, value: float, shown: str) -> None:
    r = result(mickey([ATTACH], head_params={24: {field: value}}))
    assert r.verdict in ("observed", "violated")
    for reason in only_failing(r, "conformity"):
        assert f"nose and head have different {shown} at t=24 (0 vs {value:g})" in reason


def test_extra_key_breaks_conformity() -> None:
    """The head has a key at t=12 the nose lacks; snap makes the attachment hold there too."""
    reverse = {"kind": "attach", "a": {"curve": "head", "at": 1.5}, "b": {"curve": "nose", "at": "start"}}
    data = mickey([reverse], rotations={0: 0.0, 12: 10.0, 24: 35.0, 48: -25.0})
    data["curves"]["nose"]["keys"].pop(1)  # nose keys: 0, 24, 48
    r = result(snapped(data))
    assert r.verdict == "violated"
    for reason in only_failing(r, "conformity"):
        assert reason.startswith("head has a key at t=12 that nose lacks"), reason
    # the keys criterion looked at t=12 too (a key of one of the curves), where snap made it hold
    assert r.parts[0].worst_key_residual < 1e-9


UNEVEN = {0: 0.0, 10: 35.0, 48: -25.0}


@pytest.mark.parametrize("method", ["linear", "natural", "step"])
def test_method_difference_breaks_conformity(method: str) -> None:
    data = mickey([ATTACH], rotations=UNEVEN)
    data["curves"]["nose"]["interpolation"] = {"method": method}
    r = result(data)
    assert r.verdict in ("observed", "violated")
    for reason in only_failing(r, "conformity"):
        assert reason.startswith(f"nose uses {method}, head uses tcb"), reason


@pytest.mark.parametrize(
    ("method", "rotations"),
    [("catmull-rom", UNEVEN), ("natural", {0: 0.0, 24: 35.0, 48: -25.0})],
)
def test_conformity_is_judged_by_weights_not_names(method: str, rotations: dict[float, float]) -> None:
    """Extension C: catmull-rom is tcb with zero parameters; with three evenly spaced keys
    the natural spline is too. Different names, same weights: conformal, guaranteed."""
    data = mickey([ATTACH], rotations=rotations)
    data["curves"]["nose"]["interpolation"] = {"method": method}
    r = result(data)
    assert r.verdict == "guaranteed"
    assert (
        r.parts[0]
        .criteria["conformity"]
        .reason.startswith("nose and head interpolate their CVs with the same weights")
    )


def test_nonlinear_method_on_one_curve_breaks_conformity_and_linearity() -> None:
    data = mickey([ATTACH])
    data["curves"]["nose"]["interpolation"] = {"method": "clamped"}
    r = result(data)
    assert r.verdict == "violated"
    for part in r.parts:
        bad = failing(part)
        assert set(bad) == {"conformity", "unique"}
        assert bad["conformity"].startswith("nose uses clamped, head uses tcb")
        assert bad["unique"].startswith("nose uses clamped: its in-betweens are not a fixed mix of the keys")
        assert (part.criteria["unique"].detail or "").startswith("superposition on random data fails")


def test_end_condition_difference_breaks_conformity() -> None:
    data = mickey([ATTACH])
    data["curves"]["nose"]["interpolation"] = {"ends": "zero-velocity"}
    r = result(data)
    for reason in only_failing(r, "conformity"):
        assert reason.startswith("nose has zero-velocity ends, head has natural ends"), reason


# --- 4. unique and linear in the data ---------------------------------------------------


def test_clamped_on_both_curves_is_conformal_but_not_linear() -> None:
    r = result(mickey([ATTACH], method="clamped"))
    assert r.verdict == "violated"  # the nonlinear tangents do pull the nose off the head
    for reason, detail in zip(only_failing(r, "unique"), details(r, "unique"), strict=True):
        assert "superposition" in detail
        assert reason.startswith("nose uses clamped")
    for part in r.parts:
        assert part.criteria["conformity"].ok


def test_natural_with_keys_extremely_close_is_ill_conditioned() -> None:
    """Real path, no patching: keys 1e-12 frames apart make the natural system singular."""
    r = result(mickey([ATTACH], rotations={0: 0.0, 1e-12: 35.0, 2e-12: -25.0}, method="natural"))
    assert r.verdict == "observed"  # every frame after 2e-12 holds the last key exactly
    for reason, detail in zip(only_failing(r, "unique"), details(r, "unique"), strict=True):
        assert reason == "nose uses natural: its keys are too close in time for one well-defined spline"
        assert detail.startswith("the global system is ill-conditioned (condition number")
        assert "> 1e+10)" in detail


def test_natural_with_ordinary_keys_reports_its_condition_number() -> None:
    r = result(mickey([ATTACH], method="natural"))
    assert r.verdict == "guaranteed"
    assert "unique, condition number" in (r.parts[0].criteria["unique"].detail or "")


def test_condition_threshold_is_what_decides(monkeypatch: pytest.MonkeyPatch) -> None:
    """Lowering MAX_CONDITION below the ordinary natural system's (≈ 100) fails it; tcb (1) passes."""
    cond = trajectory.condition_number(trajectory.Track((0.0, 24.0, 48.0), "natural"))
    assert 10 < cond < 1000
    monkeypatch.setattr(criteria_module, "MAX_CONDITION", 10.0)
    r = result(mickey([ATTACH], method="natural"))
    assert r.verdict == "observed"
    only_failing(r, "unique")
    for detail in details(r, "unique"):
        assert f"(condition number {cond:.3g} > 10)" in detail
    assert result(mickey([ATTACH], method="tcb")).verdict == "guaranteed"


# --- affine constraints (extension A) ---------------------------------------------------

TCB = {24: {"tension": 0.3, "continuity": -0.6, "bias": 0.4}, 48: {"tension": -0.2, "bias": -0.5}}


def translated_scene() -> dict[str, Any]:
    point = {
        "kind": "point",
        "a": {"curve": "nose", "at": "end"},
        "b": {"curve": "head", "at": 1.5},
        "transform": {"translate": [5.0, -7.0]},
    }
    return snapped(mickey([point], head_params=TCB, nose_params=TCB))


def test_translate_is_guaranteed_because_weights_sum_to_one() -> None:
    r = result(translated_scene())
    assert r.verdict == "guaranteed"
    (part,) = r.parts
    assert "affine" in (part.criteria["linear"].detail or "")
    assert "weights sum to one" in part.criteria["linear"].reason
    assert part.max_residual < 1e-9


def test_sum_to_one_is_checked_not_assumed(monkeypatch: pytest.MonkeyPatch) -> None:
    """A linear method whose weights do not sum to one between keys keeps A x = 0 but not A x = b."""
    real = trajectory.weights

    def bumped(track: trajectory.Track, t: np.ndarray) -> np.ndarray:
        w = real(track, t).copy()
        times = np.asarray(track.times)
        seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2)
        s = np.clip((np.asarray(t) - times[seg]) / (times[seg + 1] - times[seg]), 0, 1)
        w[:, 0] += 0.1 * np.sin(np.pi * s) ** 2  # zero at every key: keys are untouched
        return w

    data = translated_scene()
    plain = {"kind": "point", "a": {"curve": "nose", "at": "start"}, "b": {"curve": "head", "at": 1.5}}
    data["constraints"].append(plain)
    monkeypatch.setattr(trajectory, "weights", bumped)
    affine, linear = results(data)
    assert affine.verdict == "violated"
    (reason,) = only_failing(affine, "linear")
    assert "do not sum to one (off by 0.1)" in reason
    assert linear.verdict == "guaranteed"  # A x = 0 survives any weights
