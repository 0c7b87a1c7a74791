"""``contact`` (issue 13 §7.4): two curves touch wherever that is; exact closest points, not a polyline."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from inbetween_cli.constraints.check import Checker
from inbetween_cli.constraints.kinds.contact import closest
from inbetween_cli.constraints.parts import expand
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.timeline import compile_scene

from . import _scenes as S

CENTRE = np.array([320.0, 240.0])


def brute(ba: CurveBasis, ca: np.ndarray, bb: CurveBasis, cb: np.ndarray, n: int = 3000) -> float:
    pa = ba.at(np.linspace(0, ba.segments, n)) @ ca
    pb = bb.at(np.linspace(0, bb.segments, n)) @ cb
    best = np.inf
    for chunk in np.array_split(pa, 10):
        best = min(best, float(np.sqrt(np.min(np.sum((chunk[:, None] - pb[None]) ** 2, axis=2)))))
    return best


@pytest.mark.parametrize("angle", [0.0, 17.0, 133.0, 251.0])
def test_closest_points_are_exact(angle: float) -> None:
    """Newton refines past any sampling: never above a dense brute force, and within its grid's error."""
    head = S.rotate(S.circle_cvs(CENTRE, 80.0), angle, CENTRE)
    a = np.radians(angle + 10.0)
    nose = S.circle_cvs(CENTRE + 117.3 * np.array([np.cos(a), np.sin(a)]), 25.0)
    basis = CurveBasis("bezier", 3, 12, True)
    d, u, v = closest(basis, head, basis, nose)
    dense = brute(basis, head, basis, nose)
    assert d <= dense + 1e-9
    assert dense - d < 1e-3  # the dense grid's own error: O(h²)
    pa, pb = basis.at(np.array([u]))[0] @ head, basis.at(np.array([v]))[0] @ nose
    assert np.linalg.norm(pa - pb) == pytest.approx(d, abs=1e-12)
    assert d == pytest.approx(117.3 - 80.0 - 25.0, abs=0.05)  # circles up to the Bézier's 0.03 %


def turning(gap: float, tangent: bool = False) -> dict[str, Any]:
    """A snout (circle) turning about its centre, a nose circle touching it (``gap`` away) at every key."""
    rotations = {0: 0.0, 24: 40.0, 48: 80.0}
    head = {t: S.rotate(S.circle_cvs(CENTRE, 80.0), r, CENTRE) for t, r in rotations.items()}
    nose = {
        t: S.circle_cvs(
            CENTRE + (105.0 + gap) * np.array([np.cos(np.radians(r)), np.sin(np.radians(r))]), 25.0
        )
        for t, r in rotations.items()
    }
    curves = {"head": {"closed": True, "keys": S.keys(head)}, "nose": {"closed": True, "keys": S.keys(nose)}}
    c = {"kind": "contact", "a": {"curve": "nose"}, "b": {"curve": "head"}, "tangent": tangent}
    return S.scene(curves, [c])


def check(data: dict[str, Any]) -> Any:
    scene = S.validated(data)
    rig = compile_scene(scene)
    frames = np.arange(0, 49, 4)  # every 4th frame and one sample between: the closest points cost
    (result,) = Checker(rig, frames, frames.astype(float), samples=1).check_many(expand(scene))
    return result


def test_a_nose_touching_a_turning_snout() -> None:
    r = check(turning(0.0, tangent=True))
    assert [p.kind for p in r.parts] == ["contact", "contact-tangent"]
    assert [p.unit for p in r.parts] == ["px", "degrees"]
    touch, tangent = r.parts
    assert touch.max_residual < 0.05  # touching at the keys; between them the two still meet
    assert not touch.criteria["linear"].ok
    assert tangent.worst_key_residual < 1.0  # tangent at the keys (up to the Bézier circles' error)
    assert tangent.tolerance == 2.0 and tangent.criteria["keys"].ok  # so a drawn contact holds at its keys
    assert tangent.max_residual > tangent.worst_key_residual  # between keys the nose cuts in: crossings
    assert r.verdict != "guaranteed"


def test_a_gap_is_measured_in_px() -> None:
    (part,) = check(turning(10.0)).parts
    assert part.verdict == "broken-at-keys"
    assert part.worst_key_residual == pytest.approx(10.0, abs=0.05)


def test_the_scene_file_takes_contact() -> None:
    data = turning(0.0)
    data["constraints"][0]["a"] = {"curve": "nowhere"}
    with pytest.raises(Exception, match="nowhere"):
        S.validated(data)
    data["constraints"][0]["a"] = {"curve": "nose", "at": 1.0}
    with pytest.raises(Exception, match="at"):
        S.validated(data)
