"""The review overlay (render/overlay.py): what it draws for each kind of part, and how."""

from __future__ import annotations

import io
import re
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.pipeline import check, overlay_plan, plan
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.render.frame import Frame
from inbetween_cli.render.overlay import FAIL, OK, _Item, cluster_text
from inbetween_cli.render.png import to_png
from inbetween_cli.render.svg import to_svg
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene

SAMPLES = Path(__file__).resolve().parents[2] / "samples"


@lru_cache(maxsize=4)
def frames(name: str, first: int, last: int) -> dict[int, tuple[Frame, Frame]]:
    """``{number: (clean frame, review frame)}`` of frames ``first..last`` of a sample."""
    scene = read_scene(str(SAMPLES / name)).scene
    job, rig = plan(scene, first, last), compile_scene(scene)
    overlay = overlay_plan(scene, check(scene, name, job, rig=rig), job, rig)
    out = {}
    for i, frame in enumerate(FrameBuilder(scene, rig).frames(job.frames, job.times)):
        out[frame.number] = (frame, overlay.annotate(frame, i, float(job.times[i]), rig))
    return out


def verdict_glyphs(frame: Frame) -> list[str]:
    """Ticks and crosses of the parts (titled; the legend's are not)."""
    return [g.shape for g in frame.glyphs if g.shape in ("tick", "cross") and g.title]


def texts(frame: Frame) -> list[str]:
    return [label.text for label in frame.labels]


def test_violated_point_draws_the_gap_and_its_length() -> None:
    """mickey-b1 at frame 12: the nose's start is ~19 px off the head: cross, gap line, px label."""
    clean, review = frames("mickey-b1.yaml", 12, 12)[12]
    assert verdict_glyphs(review) == ["cross"]
    (label,) = [t for t in texts(review) if t.startswith("nose-on-head: ") and " px" in t]
    gap = float(re.search(r"([0-9.]+) px", label)[1])  # type: ignore[index]
    assert 10 < gap < 40
    lines = [p for p in review.overlay if p.id == "gap"]
    assert len(lines) == 1 and lines[0].style.stroke == FAIL
    assert np.isclose(np.linalg.norm(lines[0].points[1] - lines[0].points[0]), gap, atol=0.06)
    svg = to_svg(review)
    assert re.search(r"<text [^>]*>nose-on-head: [0-9.]+ px, [0-9.]+°</text>", svg)
    assert clean.overlay == () and clean.glyphs == () and clean.labels == ()


def test_moving_parameter_is_marked_with_its_value() -> None:
    """b1's head parameter moves (1.5 → 0.9 → 1.2): a diamond at head(u) and ``u=…``."""
    review = frames("mickey-b1.yaml", 12, 12)[12][1]
    diamonds = [g for g in review.glyphs if g.shape == "diamond" and g.title]
    assert diamonds and all(g.title.startswith("moving: head at") for g in diamonds)
    (label,) = [t for t in texts(review) if "u=" in t]
    u = float(label.split("u=")[1])
    assert 0.9 <= u <= 1.5
    gap = [p for p in review.overlay if p.id == "gap"][0]
    assert np.allclose([diamonds[0].x, diamonds[0].y], gap.points[1])  # b's end of the gap


def test_tangent_draws_both_directions_and_the_angle() -> None:
    review = frames("mickey-b1.yaml", 12, 12)[12][1]
    arrows = [g for g in review.glyphs if g.shape == "arrow" and g.title]
    assert sorted(g.title.split(" ")[0] for g in arrows) == ["a′", "b′"]
    assert len({(g.x, g.y) for g in arrows}) == 1  # both from a's point
    (label,) = [t for t in texts(review) if t.startswith("nose-on-head: ") and "°" in t]
    shown = float(re.search(r"([0-9.]+)°", label)[1])  # type: ignore[index]
    between = abs(arrows[0].angle - arrows[1].angle) % (2 * np.pi)
    assert np.isclose(shown, np.degrees(min(between, 2 * np.pi - between)), atol=0.06)


def test_area_tints_the_curve_and_labels_percent_of_a0() -> None:
    """mickey.yaml's head-area: 100% at the first key, something else between keys."""
    got = frames("mickey.yaml", 0, 12)
    for number, ok in ((0, True), (12, False)):
        review = got[number][1]
        (label,) = [lb for lb in review.labels if lb.text.startswith("head-area: area ")]
        percent = float(re.search(r"area ([0-9.]+)% of A₀", label.text)[1])  # type: ignore[index]
        assert (percent == 100.0) is ok and label.colour == (OK if ok else FAIL)
        (tint,) = [p for p in review.overlay if p.id == "tint area"]
        head = [p for p in review.paths if p.id == "head"][0]
        assert np.array_equal(tint.points, head.points) and tint.style.stroke[3] < 255  # type: ignore[index]
        assert tint.style.width > head.style.width
        assert "% of A₀</text>" in to_svg(review)


def test_tick_within_tolerance_cross_beyond() -> None:
    """mickey.yaml's attach holds (tick); mickey-b1's does not between keys (cross)."""
    assert verdict_glyphs(frames("mickey.yaml", 0, 12)[12][1]).count("tick") == 1  # attach
    assert "cross" in verdict_glyphs(frames("mickey.yaml", 0, 12)[12][1])  # the area
    assert verdict_glyphs(frames("mickey-b1.yaml", 12, 12)[12][1]) == ["cross"]
    tick = [g for g in frames("mickey.yaml", 0, 12)[12][1].glyphs if g.shape == "tick" and g.title][0]
    assert tick.colour == OK and OK[:3] != FAIL[:3]
    svg = to_svg(frames("mickey.yaml", 0, 12)[12][1])
    assert '<g class="glyph tick"><title>' in svg and '<g class="glyph cross"><title>' in svg


def test_legend_explains_the_glyphs() -> None:
    review = frames("mickey-b1.yaml", 12, 12)[12][1]
    shown = texts(review)
    for entry in ("within tolerance", "beyond tolerance", "gap a–b, in px", "directions a′, b′"):
        assert entry in shown
    assert "moving parameter u" in shown
    assert any(p.id == "legend" for p in review.overlay)
    assert "tinted: area, inside, outside" in texts(frames("mickey.yaml", 0, 12)[0][1])


def test_parts_at_one_point_share_one_glyph_and_one_label() -> None:
    """mickey.yaml's attach is a point and a tangent at the nose's start: one tick, one label."""
    review = frames("mickey.yaml", 0, 12)[0][1]
    titled = [g for g in review.glyphs if g.shape in ("tick", "cross") and "nose-on-head" in g.title]
    assert len(titled) == 1 and "point:" in titled[0].title and "tangent:" in titled[0].title
    labels = [t for t in texts(review) if "nose-on-head" in t]
    assert labels == ["nose-on-head: 0.0°"]


def test_cluster_text_combines_and_drops_repeats() -> None:
    items = [
        _Item(0, 0, False, "attach", "19.4 px", "point"),
        _Item(1, 1, False, "attach", "3.1°", "tangent"),
        _Item(1, 1, True, "attach", "u=1.20", "point", False),
        _Item(1, 1, True, "attach", "u=1.20", "tangent", False),
        _Item(2, 0, True, "other", "", "point"),
        _Item(2, 0, True, "third", "40.0°", "angle"),
    ]
    assert cluster_text(items) == "attach: 19.4 px, 3.1°, u=1.20; third: 40.0°"
    assert cluster_text(items[4:5]) == ""


def test_labels_do_not_overlap() -> None:
    """Estimated boxes of the part labels are apart (the legend's rows are laid out by it)."""
    from inbetween_cli.render.overlay import _overlaps, _text_box

    for _, review in frames("mickey-b1.yaml", 0, 24).values():
        boxes = [_text_box(lb.x, lb.y, lb.text, lb.size, lb.anchor) for lb in review.labels if lb.halo]
        for i, a in enumerate(boxes):
            assert not any(_overlaps(a, b) for b in boxes[i + 1 :])


def allowed(review: Frame, pad: float) -> np.ndarray:
    """Where the overlay may change pixels: around its paths, glyphs and labels."""
    mask = np.zeros((review.height, review.width), dtype=bool)

    def box(x0: float, y0: float, x1: float, y1: float) -> None:
        a, b = max(int(x0 - pad), 0), max(int(y0 - pad), 0)
        mask[b : max(int(y1 + pad) + 1, 0), a : max(int(x1 + pad) + 1, 0)] = True

    for p in review.overlay:
        w = p.style.width
        (x0, y0), (x1, y1) = p.points.min(axis=0), p.points.max(axis=0)
        box(x0 - w, y0 - w, x1 + w, y1 + w)
    for g in review.glyphs:
        r = g.size + g.width
        box(g.x - r, g.y - r, g.x + r, g.y + r)
    for lb in review.labels:
        w = 0.7 * lb.size * len(lb.text)  # wider than the layout's estimate: the font's own widths
        x0 = lb.x if lb.anchor == "start" else lb.x - w
        box(x0, lb.y - 1.2 * lb.size, x0 + w, lb.y + 0.4 * lb.size)
    return mask


@pytest.mark.parametrize(("name", "number"), [("mickey-b1.yaml", 12), ("mickey.yaml", 12)])
def test_png_overlay_differs_from_the_clean_frame_only_near_the_overlay(name: str, number: int) -> None:
    clean, review = frames(name, 0, 12)[number]
    a = np.asarray(Image.open(io.BytesIO(to_png(clean))).convert("RGB"), dtype=np.int16)
    img = Image.open(io.BytesIO(to_png(review)))
    img.load()
    assert img.size == (clean.width, clean.height)
    b = np.asarray(img.convert("RGB"), dtype=np.int16)
    changed = np.abs(a - b).max(axis=2) > 0
    assert changed.any()
    assert not (changed & ~allowed(review, 3.0)).any()
    assert changed.mean() < 0.2


def test_png_labels_are_drawn() -> None:
    """The PNG's label pixels (Pillow's font) are there: the label's colour appears near it."""
    review = frames("mickey-b1.yaml", 12, 12)[12][1]
    pixels = np.asarray(Image.open(io.BytesIO(to_png(review))).convert("RGB"), dtype=np.int16)
    (label,) = [lb for lb in review.labels if " px" in lb.text and lb.halo]
    x, y = int(label.x), int(label.y)
    near = pixels[y - int(label.size) : y + 2, x : x + int(4 * label.size)]
    assert (np.abs(near - np.array(label.colour[:3])).sum(axis=2) < 60).sum() > 10


def test_overlay_frame_bytes_are_deterministic() -> None:
    frames.cache_clear()
    first = frames("mickey-b1.yaml", 12, 12)[12][1]
    frames.cache_clear()
    again = frames("mickey-b1.yaml", 12, 12)[12][1]
    assert to_svg(first) == to_svg(again) and to_png(first) == to_png(again)


def failing_samples() -> list[str]:
    return ["angle-distance-free.yaml", "clamped.yaml", "mickey-b1.yaml", "mickey.yaml", "tcb-mismatch.yaml"]


@pytest.mark.parametrize("name", failing_samples())
def test_every_failing_sample_shows_its_value(name: str) -> None:
    """At each violated part's worst frame, its constraint's label gives the value in px, % or degrees."""
    scene = read_scene(str(SAMPLES / name)).scene
    job, rig = plan(scene), compile_scene(scene)
    checked = check(scene, name, job, rig=rig)
    overlay = overlay_plan(scene, checked, job, rig)
    bad = [(c.name, p) for c in checked.results for p in c.parts if p.verdict == "violated"]
    assert bad
    for constraint, part in bad:
        i = int(np.flatnonzero(job.frames == part.worst_frame)[0])
        frame = next(FrameBuilder(scene, rig).frames(job.frames[i : i + 1], job.times[i : i + 1]))
        review = overlay.annotate(frame, i, float(job.times[i]), rig)
        shown = [lb for lb in review.labels if lb.halo and f"{constraint}: " in lb.text]
        assert shown and shown[0].colour == FAIL, (constraint, texts(review))
        assert re.search(r"[0-9] px|[0-9]% of A₀|[0-9]°", shown[0].text)
        assert "cross" in verdict_glyphs(review)
