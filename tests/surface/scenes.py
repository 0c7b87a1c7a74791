"""Scenes for the surface tests, written as YAML text."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from inbetween_cli.geom.basis import CurveBasis

Array = NDArray[np.float64]
KAPPA = 4.0 / 3.0 * np.tan(np.pi / 8)


def circle(radius: float, centre: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Array:
    """12 CVs of a closed cubic Bézier circle in the plane z = centre z; joint j at 90° j."""
    out = []
    for j in range(4):
        a0, a1 = np.pi / 2 * j, np.pi / 2 * (j + 1)
        p0, p1 = np.array([np.cos(a0), np.sin(a0), 0.0]), np.array([np.cos(a1), np.sin(a1), 0.0])
        t0, t1 = np.array([-np.sin(a0), np.cos(a0), 0.0]), np.array([-np.sin(a1), np.cos(a1), 0.0])
        out += [p0, p0 + KAPPA * t0, p1 - KAPPA * t1]
    return np.array(out) * radius + np.asarray(centre)


def row(cvs: Array) -> str:
    return "[" + ", ".join("[" + ", ".join(repr(float(v)) for v in p) + "]" for p in cvs) + "]"


def curve(name: str, keys: list[tuple[float, Array]], extra: str = "") -> str:
    lines = [f"  {name}:", "    basis: bezier"] + ([f"    {extra}"] if extra else []) + ["    keys:"]
    lines += [f"      - {{t: {t!r}, cvs: {row(c)}}}" for t, c in keys]
    return "\n".join(lines) + "\n"


def scene(tmp: Path, curves: str, constraints: str = "[]", method: str = "tcb", name: str = "s.yaml") -> Path:
    text = (
        "inbetween: 1\ncanvas: {width: 640, height: 480}\ntiming: {fps: 24, frames: [0, 48]}\n"
        f"interpolation: {{method: {method}}}\ncurves:\n{curves}constraints: {constraints}\n"
    )
    path = tmp / name
    path.write_text(text, encoding="utf-8")
    return path


def cylinder(tmp: Path) -> Path:
    """A radius-2 circle at z = 0 (t = 0) and z = 10 (t = 24): a cylinder, linear in t."""
    return scene(
        tmp,
        curve("tube", [(0.0, circle(2.0)), (24.0, circle(2.0, (0, 0, 10)))], "closed: true"),
        method="linear",
    )


#: The tube's attachment parameter (mid-segment: a general point, not a CV) and the plate's.
TUBE_AT, PLATE_AT = 1.5, 1.0


def tube_and_plate(tmp: Path) -> Path:
    """A bending tube and a plate tangent to it along u = 1.5, attached (point and tangent).

    Three keys, TCB with the same parameters on both curves (conformal), 3D CVs; the
    plate's middle joint is the tube's point at 1.5, its neighbours along the tube's
    tangent there (scale 1): the attach holds in every key.
    """
    basis = CurveBasis("bezier", 3, 12, closed=True)
    tubes, plates = [], []
    for t, (dx, dy, r) in zip(
        (0.0, 20.0, 48.0), ((0, 0, 1.0), (0.7, -0.3, 1.4), (1.9, 0.4, 0.8)), strict=True
    ):
        cvs = circle(r, (dx, dy, t / 4))
        p = basis.at([TUBE_AT]) @ cvs
        d = basis.at([TUBE_AT], order=1) @ cvs
        # a flat plate along the tube's tangent: its joint CV (row 3) is the tube's point,
        # 3 (row 4 - row 3) = 3 (row 3 - row 2) = d its tangent
        plate = np.concatenate([p - 2 * d, p - d, p - d / 3, p, p + d / 3, p + d, p + 2 * d])
        tubes.append((t, cvs))
        plates.append((t, plate))
    curves = curve("tube", tubes, "closed: true") + curve("plate", plates)
    con = (
        "\n  - {name: seam, kind: attach, a: {curve: tube, at: 1.5}, b: {curve: plate, at: 1.0}, scale: 1}\n"
    )
    return scene(tmp, curves, con)
