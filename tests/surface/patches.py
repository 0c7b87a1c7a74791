"""Scenes with animated surfaces (``surfaces:``) for the tests, as YAML text."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scenes import circle  # tests/surface is on sys.path (see the test modules)

Array = NDArray[np.float64]


def pod_grid(radius: float, half: float, shift: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Array:
    """A closed pod: 4 rows (cubic in u, pole to pole) of a 12-CV closed cubic circle (v); (4, 12, 3)."""
    rows = [circle(0.0, (0, 0, -half)), circle(radius, (0, 0, -half)), circle(radius, (0, 0, half))]
    rows.append(circle(0.0, (0, 0, half)))
    return np.array(rows) + np.asarray(shift)


def octahedron(size: float) -> Array:
    """Degree 1 in both: pole, a 4-CV square ring, pole: the octahedron of vertices ±size on each axis."""
    ring = [[size, 0, 0], [0, size, 0], [-size, 0, 0], [0, -size, 0]]
    return np.array([[[0, 0, -size]] * 4, ring, [[0, 0, size]] * 4], dtype=np.float64)


def flow(value: Any) -> str:
    """YAML flow text of numbers and lists (JSON is YAML)."""
    return json.dumps(value)


def pod_scene(tmp: Path, ties: str = "[]", pole_extra: str = "", name: str = "pod.yaml") -> Path:
    """A pod surface (two keys, TCB, tension 0.3 at t=24) and two closed cubic curves along v.

    ``pole`` is the pod's CV row 0 in both keys (all its CVs at the bottom pole): the
    boundary ``u = start`` of the patch, and every point ``S(0, v)``. ``ring`` is row 1,
    which is no iso-line of the patch (a tie of ``ring`` to ``u = 0.5`` fails at the keys).
    ``pole_extra`` is one more line of the pole curve (e.g. its interpolation).
    """
    k0, k1 = pod_grid(50.0, 40.0), pod_grid(30.0, 80.0, (5.0, 0.0, 10.0))
    text = f"""inbetween: 1
canvas: {{width: 640, height: 480}}
timing: {{fps: 24, frames: [0, 24]}}
curves:
  ring:
    closed: true
    keys:
      - {{t: 0, cvs: {flow(k0[1].tolist())}}}
      - {{t: 24, tension: 0.3, cvs: {flow(k1[1].tolist())}}}
  pole:
    closed: true
    {pole_extra}
    keys:
      - {{t: 0, cvs: {flow(k0[0].tolist())}}}
      - {{t: 24, tension: 0.3, cvs: {flow(k1[0].tolist())}}}
surfaces:
  pod:
    closed: [false, true]
    keys:
      - {{t: 0, cvs: {flow(k0.tolist())}}}
      - {{t: 24, tension: 0.3, cvs: {flow(k1.tolist())}}}
    constraints: {ties}
"""
    path = tmp / name
    path.write_text(text, encoding="utf-8")
    return path


def surface_scene(tmp: Path, surface: str, curves: str = "", name: str = "s.yaml") -> Path:
    """A scene with one 3D line curve (``line``) plus ``curves`` and the ``surfaces`` text given."""
    text = (
        "inbetween: 1\ncanvas: {width: 640, height: 480}\ntiming: {fps: 24, frames: [0, 24]}\n"
        "curves:\n  line:\n    basis: polyline\n    keys:\n      - {t: 0, cvs: [[0, 0, 0], [1, 0, 0]]}\n"
        f"{curves}surfaces:\n{surface}"
    )
    path = tmp / name
    path.write_text(text, encoding="utf-8")
    return path
