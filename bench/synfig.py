"""``make bench-synfig``: the stress scene as a Synfig file, rendered by both tools.

Writes the film case (:func:`bench.stress.stress_scene`) as a Synfig ``.sif`` file
(XML): one ``region`` layer per filled curve and one ``outline`` layer per stroked
curve, in scene order (the first layer in the file is the bottom one, as the first
curve is in our SVG), each vertex of each curve a ``bline_point`` whose position and
two tangents are ``animated`` vectors with a TCB (``auto``) waypoint per key carrying
the key's tension, continuity and bias. The view box maps one Synfig unit to one
pixel, with y flipped (Synfig's y grows upward).

A cubic Bézier segment ``P0 C1 C2 P1`` is a Synfig spline segment from ``P0`` to ``P1``
with outgoing tangent ``t2 = 3 (C1 - P0)`` at ``P0`` and incoming tangent
``t1 = 3 (P1 - C2)`` at ``P1``: the same curve. Synfig's TCB differs from ours at
the end keys (it has no "natural" ends) and interpolates tangents rather than
control points, so inbetweens are close to ours, not equal; the point here is the
work per frame (curves, vertices, waypoints, pixels), which is the same.

Then it times ``synfig FILE -t png`` over the same frames against
``inbetween --format png`` (one process and two), and prints the ratio. Without
``synfig`` on PATH it says so and exits 0.

Run: ``python -m bench.synfig [--frames N] [--quick] [--keep DIR]``.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from typing import Any

FPS = 24


def _num(v: float) -> str:
    return f"{v:.6f}".rstrip("0").rstrip(".") if v != 0 else "0"


def _time(frame: float, fps: float) -> str:
    return _num(frame / fps) + "s"


def _vector(parent: ET.Element, x: float, y: float, tag: str = "vector") -> ET.Element:
    v = ET.SubElement(parent, tag)
    ET.SubElement(v, "x").text = _num(x)
    ET.SubElement(v, "y").text = _num(y)
    return v


def _param(layer: ET.Element, name: str, kind: str | None = None, value: str | None = None) -> ET.Element:
    p = ET.SubElement(layer, "param", name=name)
    if kind is not None:
        ET.SubElement(p, kind, value=value or "0")
    return p


#: Synfig files hold linear colours and its PNG target applies this gamma.
GAMMA = 2.2


def _color(parent: ET.Element, rgba: tuple[int, int, int, int]) -> None:
    c = ET.SubElement(parent, "color")
    for tag, value in zip("rgb", rgba[:3], strict=True):
        ET.SubElement(c, tag).text = _num((value / 255) ** GAMMA)
    ET.SubElement(c, "a").text = _num(rgba[3] / 255)


def _animated(
    parent: ET.Element, keys: list[dict[str, Any]], values: list[tuple[float, float]], fps: float
) -> None:
    """An ``<animated type="vector">`` with one TCB waypoint per key."""
    anim = ET.SubElement(parent, "animated", type="vector")
    for key, (x, y) in zip(keys, values, strict=True):
        attrs = {"time": _time(key["t"], fps), "before": "auto", "after": "auto"}
        for name in ("tension", "continuity", "bias"):
            if key.get(name):
                attrs[name] = _num(float(key[name]))
        wp = ET.SubElement(anim, "waypoint", attrs)
        _vector(wp, x, y)


def _vertices(cvs: list[list[float]], closed: bool) -> list[tuple[tuple[float, float], ...]]:
    """``(point, t1, t2)`` of each spline vertex of a cubic Bézier, in Synfig units (y up)."""
    pts = [(float(x), -float(y)) for x, y, *_ in cvs]
    n = len(pts)
    count = n // 3 if closed else (n - 1) // 3 + 1
    out = []
    for i in range(count):
        p = pts[3 * i]
        if closed or i > 0:
            c2 = pts[(3 * i - 1) % n]
            t1 = (3 * (p[0] - c2[0]), 3 * (p[1] - c2[1]))
        else:
            t1 = (0.0, 0.0)
        if closed or i < count - 1:
            c1 = pts[3 * i + 1]
            t2 = (3 * (c1[0] - p[0]), 3 * (c1[1] - p[1]))
        else:
            t2 = (0.0, 0.0)
        out.append((p, t1, t2))
    return out


def _bline(param: ET.Element, curve: dict[str, Any], fps: float) -> None:
    keys = curve["keys"]
    per_key = [_vertices(k["cvs"], bool(curve.get("closed"))) for k in keys]
    bline = ET.SubElement(param, "bline", type="bline_point", loop="true" if curve.get("closed") else "false")
    for v in range(len(per_key[0])):
        comp = ET.SubElement(ET.SubElement(bline, "entry"), "composite", type="bline_point")
        _animated(ET.SubElement(comp, "point"), keys, [k[v][0] for k in per_key], fps)
        ET.SubElement(ET.SubElement(comp, "width"), "real", value="1")
        ET.SubElement(ET.SubElement(comp, "origin"), "real", value="0.5")
        ET.SubElement(ET.SubElement(comp, "split"), "bool", value="true")
        _animated(ET.SubElement(comp, "t1"), keys, [k[v][1] for k in per_key], fps)
        _animated(ET.SubElement(comp, "t2"), keys, [k[v][2] for k in per_key], fps)
        ET.SubElement(ET.SubElement(comp, "split_radius"), "bool", value="true")
        ET.SubElement(ET.SubElement(comp, "split_angle"), "bool", value="true")


#: Layer versions of Synfig 1.4/1.5.
VERSIONS = {"region": "0.1", "outline": "0.2"}


def _layer(canvas: ET.Element, kind: str, name: str, color: tuple[int, int, int, int]) -> ET.Element:
    layer = ET.SubElement(canvas, "layer", type=kind, active="true", version=VERSIONS[kind], desc=name)
    _param(layer, "z_depth", "real", "0")
    _param(layer, "amount", "real", "1")
    _param(layer, "blend_method", "integer", "0")
    _color(_param(layer, "color"), color)
    _vector(_param(layer, "origin"), 0, 0)
    _param(layer, "invert", "bool", "false")
    _param(layer, "antialias", "bool", "true")
    _param(layer, "feather", "real", "0")
    _param(layer, "blurtype", "integer", "1")
    _param(layer, "winding_style", "integer", "0")
    return layer


def _rgba(text: str | None) -> tuple[int, int, int, int] | None:
    from inbetween_cli.scene.colors import parse_color

    return None if text is None else parse_color(text)


def to_sif(scene: dict[str, Any]) -> str:
    """Synfig XML of a scene given as plain data (cubic Bézier curves, TCB), see module docs."""
    width, height = scene["canvas"]["width"], scene["canvas"]["height"]
    fps = float(scene.get("timing", {}).get("fps", FPS))
    first, last = scene["timing"]["frames"]
    background = _rgba(scene["canvas"].get("background"))
    root = ET.Element(
        "canvas",
        {
            "version": "1.0",
            "width": str(width),
            "height": str(height),
            "xres": "2834.645752",
            "yres": "2834.645752",
            "view-box": f"0 0 {width} {-height}",
            "antialias": "1",
            "fps": _num(fps),
            "begin-time": _time(first, fps),
            "end-time": _time(last, fps),
            "bgcolor": "0 0 0 0"
            if background is None
            else " ".join([_num((c / 255) ** GAMMA) for c in background[:3]] + [_num(background[3] / 255)]),
        },
    )
    ET.SubElement(root, "name").text = "inbetween stress scene"
    if background is not None:
        layer = ET.SubElement(
            root, "layer", type="SolidColor", active="true", version="0.1", desc="background"
        )
        _param(layer, "z_depth", "real", "0")
        _param(layer, "amount", "real", "1")
        _param(layer, "blend_method", "integer", "0")
        _color(_param(layer, "color"), background)
    for name, curve in scene["curves"].items():
        if curve.get("basis", "bezier") != "bezier" or curve.get("degree", 3) != 3:
            raise ValueError(f"{name}: only cubic Bézier curves are exported")
        style = curve.get("style", {})
        fill, stroke = _rgba(style.get("fill")), _rgba(style.get("stroke", "#000000"))
        if fill is not None and fill[3] and curve.get("closed"):
            _bline(_param(_layer(root, "region", f"{name} fill", fill), "bline"), curve, fps)
        width_px = float(style.get("width", 1))
        if stroke is not None and stroke[3] and width_px > 0:
            layer = _layer(root, "outline", f"{name} stroke", stroke)
            _bline(_param(layer, "bline"), curve, fps)
            _param(layer, "width", "real", _num(width_px))
            _param(layer, "expand", "real", "0")
            _param(layer, "sharp_cusps", "bool", "true")
            _param(layer, "round_tip[0]", "bool", "false")
            _param(layer, "round_tip[1]", "bool", "false")
            _param(layer, "homogeneous_width", "bool", "true")
    ET.indent(root, space=" ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _run(cmd: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.synfig", description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=12, help="frames rendered by each tool (default 12)")
    parser.add_argument("--quick", action="store_true", help="4 frames at 640×360")
    parser.add_argument("--keep", metavar="DIR", help="keep the scene, .sif and frames in DIR")
    args = parser.parse_args(argv)
    from bench.stress import stress_scene

    width, height, frames = (640, 360, 4) if args.quick else (1920, 1080, args.frames)
    scene = stress_scene(width=width, height=height)
    synfig = shutil.which("synfig")
    work = args.keep or tempfile.mkdtemp(prefix="inbetween-synfig-")
    os.makedirs(work, exist_ok=True)
    scene_path, sif_path = os.path.join(work, "stress.json"), os.path.join(work, "stress.sif")
    with open(scene_path, "w", encoding="utf-8") as fh:
        json.dump(scene, fh)
    with open(sif_path, "w", encoding="utf-8") as fh:
        fh.write(to_sif(scene))
    n_layers = sum(1 for _ in ET.parse(sif_path).getroot().iter("layer"))
    n_waypoints = sum(1 for _ in ET.parse(sif_path).getroot().iter("waypoint"))
    print(
        f"wrote {sif_path}: {n_layers} layers, {n_waypoints} TCB waypoints ({os.path.getsize(sif_path):,} bytes)"
    )
    if synfig is None:
        print(
            "bench-synfig: skipped: synfig is not installed (apt-get install synfig); the .sif file was written"
        )
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
        return 0
    last = frames - 1
    fps = float(scene["timing"]["fps"])
    inbetween = [sys.executable, "-m", "inbetween_cli"]
    syn_dir = os.path.join(work, "synfig")
    os.makedirs(syn_dir, exist_ok=True)
    cmd = [synfig, sif_path, "-t", "png", "-o", os.path.join(syn_dir, "frame.png"), "-q"]
    cmd += ["--begin-time", _time(0, fps), "--end-time", _time(last, fps)]
    t_synfig = _run(cmd)
    written = len([n for n in os.listdir(syn_dir) if n.endswith(".png")])
    ours = {}
    for jobs in (1, 2):
        out = os.path.join(work, f"ours-j{jobs}")
        ours[jobs] = _run(
            inbetween
            + [
                scene_path,
                "-o",
                out,
                "--format",
                "png",
                "--frames",
                f"0:{last}",
                "-q",
                "--jobs",
                str(jobs),
                "--force",
            ]
        )
    print(f"{frames} frames at {width}×{height}, PNG, wall time including start-up:")
    print(
        f"  synfig {written} frames: {t_synfig:8.2f} s  ({written / t_synfig:6.2f} frames/s; synfig uses every core)"
    )
    for jobs, t in ours.items():
        print(
            f"  inbetween --jobs {jobs}:  {t:8.2f} s  ({frames / t:6.2f} frames/s)  synfig/inbetween = {t_synfig / t:.2f}×"
        )
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
