"""Scene builders shared by the constraint tests.

Geometry is drawn with the samples' shapes (``tools/samples/shapes.py``, on the product's
own spatial basis), so a scene built here satisfies its constraints at the keys up to
round-off; the tests then look at what the checker says about the inbetweens.
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from inbetween_cli.constraints.check import ConstraintResult
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.pipeline import check, plan
from inbetween_cli.scene.model import Scene
from tools.samples import shapes

CENTRE = np.array([270.0, 250.0])
RADIUS = 110.0
#: Key time → rotation of the whole drawing about CENTRE, in degrees.
ROTATIONS = {0: 0.0, 24: 35.0, 48: -25.0}
#: nose'(start) = SIGMA · head'(û).
SIGMA = 0.5
HEAD = CurveBasis("bezier", 3, 12, True)
NOSE = CurveBasis("bezier", 3, 7, False)
#: The nose bulb in the attachment frame (tangent, outward normal); CVs 0 and 1 are
#: overwritten by the attachment.
NOSE_LOCAL = np.array([[0, 0], [0, 0], [40, 60], [5, 70], [-30, 60], [-46, 30], [-20, 5]], dtype=float)


def circle_cvs(centre: np.ndarray = CENTRE, radius: float = RADIUS) -> np.ndarray:
    """12 CVs of a closed cubic Bézier circle (four 90° arcs, joints on the diagonals)."""
    return shapes.oval(centre, radius, radius)


def rotate(points: np.ndarray, degrees: float, centre: np.ndarray = CENTRE) -> np.ndarray:
    """Rotate points about ``centre`` (default :data:`CENTRE`)."""
    return shapes.rotate(points, degrees, centre)


def at(basis: CurveBasis, cvs: np.ndarray, u: float, order: int = 0) -> np.ndarray:
    """Point (or derivative) of a curve at global parameter ``u``."""
    return (basis.at(np.array([u]), order) @ cvs)[0]


def nose_on(head: np.ndarray, u: float, sigma: float = SIGMA) -> np.ndarray:
    """Nose CVs attached to ``head`` at ``u``: nose(0) = head(u), nose'(0) = σ head'(u)."""
    return shapes.attached(head, u, NOSE_LOCAL, sigma)


def keys(cvs_by_time: dict[float, np.ndarray], params: dict[float, dict[str, float]] | None = None) -> list:
    """Scene ``keys`` entries."""
    params = params or {}
    return [{"t": t, "cvs": np.asarray(c).tolist(), **params.get(t, {})} for t, c in cvs_by_time.items()]


def scene(
    curves: dict[str, Any],
    constraints: list[dict[str, Any]] | None = None,
    frames: tuple[int, int] = (0, 48),
    method: str = "tcb",
    **extra: Any,
) -> dict[str, Any]:
    """A scene dict (640 × 480 canvas: default point tolerance 8e-4)."""
    out: dict[str, Any] = {
        "inbetween": 1,
        "canvas": {"width": 640, "height": 480},
        "timing": {"frames": list(frames)},
        "interpolation": {"method": method},
        "curves": curves,
        "constraints": constraints or [],
    }
    out.update(extra)
    return out


def mickey(
    constraints: list[dict[str, Any]] | None = None,
    rotations: dict[float, float] | None = None,
    u: float | dict[float, float] = 1.5,
    method: str = "tcb",
    head_params: dict[float, dict[str, float]] | None = None,
    nose_params: dict[float, dict[str, float]] | None = None,
    **extra: Any,
) -> dict[str, Any]:
    """Head (closed cubic Bézier circle) and nose attached at ``u`` (or ``{t: u}``).

    Each key is the first rotated about the head's centre, so a fixed attachment holds
    at every key; a ``{t: u}`` mapping attaches the nose at a different parameter in
    each key (thesis Fig. 1.3).
    """
    rotations = rotations or ROTATIONS
    heads = {t: rotate(circle_cvs(), a) for t, a in rotations.items()}
    noses = {t: nose_on(h, u[t] if isinstance(u, dict) else u) for t, h in heads.items()}
    curves = {
        "head": {"closed": True, "keys": keys(heads, head_params)},
        "nose": {"keys": keys(noses, nose_params)},
    }
    return scene(curves, constraints, method=method, **extra)


ATTACH = {
    "kind": "attach",
    "name": "nose-on-head",
    "a": {"curve": "nose", "at": "start"},
    "b": {"curve": "head", "at": 1.5},
}


def validated(data: dict[str, Any]) -> Scene:
    """``Scene.model_validate`` plus the cross-field rules, failing loudly."""
    from inbetween_cli.scene import rules

    s = Scene.model_validate(data)
    problems = rules.check(s)
    assert not problems, problems
    return s


def results(data: dict[str, Any], samples: int = 3) -> list[ConstraintResult]:
    """Checker results of a scene dict over its whole frame range."""
    s = validated(data)
    return check(s, "test", plan(s), samples).results


def result(data: dict[str, Any], samples: int = 3) -> ConstraintResult:
    """The result of a scene's only constraint."""
    (only,) = results(data, samples)
    return only


def with_constraints(data: dict[str, Any], constraints: list[dict[str, Any]]) -> dict[str, Any]:
    """A copy of ``data`` with other constraints."""
    out = copy.deepcopy(data)
    out["constraints"] = constraints
    return out
