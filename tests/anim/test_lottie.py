"""Lottie writer: the Lottie specification's JSON schema (lottie-specs), layers, keys, fr, ip/op."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from inbetween_cli.anim import FILE_NAMES, open_writer
from inbetween_cli.anim.lottie import LottieWriter, bezier, number
from inbetween_cli.render.frame import Frame, FramePath, PathStyle
from tests.anim.frames import BLACK, circle, frame, frames

jsonschema = pytest.importorskip("jsonschema")
lottie_specs = pytest.importorskip("lottie_specs", reason="the Lottie schema comes from lottie-specs")


def validator():
    schema = lottie_specs.load_specs()
    return jsonschema.Draft202012Validator(schema)


def write(path, fs, fps=24.0, durations=None):
    w = LottieWriter(str(path), width=fs[0].width, height=fs[0].height, fps=fps)
    for i, f in enumerate(fs):
        w.add(f, 1 if durations is None else durations[i])
    w.close()
    return path


def load(path):
    doc = json.loads(path.read_text())
    errors = [f"{list(e.absolute_path)}: {e.message[:200]}" for e in validator().iter_errors(doc)]
    assert not errors, errors
    return doc


def keys(layer, slot=0):
    return layer["shapes"][0]["it"][slot]["ks"]["k"]


def test_valid_layers_keys_and_frame_range(tmp_path):
    fs = frames(30, on=2, first=1)  # a scene of frames 1..30 on twos
    doc = load(write(tmp_path / "a.json", fs[::2], durations=[2] * 15))
    assert doc["fr"] == 24 and doc["ip"] == 1 and doc["op"] == 31
    assert (doc["w"], doc["h"]) == (64, 48)
    assert [layer["nm"] for layer in doc["layers"]] == ["line", "ball", "background"]  # top first
    assert [layer["ty"] for layer in doc["layers"]] == [4, 4, 1]
    ball = doc["layers"][1]
    ks = keys(ball)
    assert [k["t"] for k in ks] == list(range(1, 31, 2))  # one hold key per drawing
    assert all(k["h"] == 1 for k in ks)
    # the line changes only every 7 frames' worth of t % 7: repeated drawings add no key
    assert 1 < len(keys(doc["layers"][0])) <= 15
    it = ball["shapes"][0]["it"]
    assert [i["ty"] for i in it] == ["sh", "st", "fl", "tr"]
    stroke, fill = it[1], it[2]
    assert stroke["w"]["k"] == 2 and stroke["o"]["k"] == 100 and stroke["c"]["k"] == [0, 0, 0, 1]
    assert fill["c"]["k"] == pytest.approx([220 / 255, 30 / 255, 40 / 255, 1], abs=1e-6)
    assert doc["layers"][2]["sc"] == "#ffffff"


def test_held_drawings_as_durations_same_file_as_repeats(tmp_path):
    fs = frames(30, on=2)
    a = write(tmp_path / "a.json", fs)
    b = write(tmp_path / "b.json", fs[::2], durations=[2] * 15)
    assert a.read_bytes() == b.read_bytes()


def test_shape_is_the_frames_curve():
    pts = circle(10, 20, 5)
    shape = json.loads(bezier(pts, "cubic", True))
    assert shape["c"] is True and len(shape["v"]) == 4  # the duplicate closing point is dropped
    v, i, o = (np.array(shape[k]) for k in ("v", "i", "o"))
    assert np.allclose(v, pts[0:12:3], atol=1e-3)
    assert np.allclose(v + o, pts[1:12:3], atol=1e-3)  # out tangents relative to the vertex
    assert np.allclose(v[1:] + i[1:], pts[2:9:3], atol=1e-3)
    assert np.allclose(v[0] + i[0], pts[11], atol=1e-3)  # the closing segment's in tangent
    line = json.loads(bezier(np.array([[0.0, 0.0], [1.5, 2.25]]), "line", False))
    assert line == {"c": False, "v": [[0, 0], [1.5, 2.25]], "i": [[0, 0], [0, 0]], "o": [[0, 0], [0, 0]]}


def test_gaps_are_subpaths_and_fractional_fps(tmp_path):
    pts = np.array([[0.0, 0], [1, 1], [2, 1], [3, 0], [10, 0], [11, 1], [12, 1], [13, 0]])
    style = PathStyle(BLACK, 1.0, None)
    fs = [Frame(n, 32, 32, None, (FramePath("gap", "cubic", pts + n, False, style, (4,)),)) for n in range(3)]
    doc = load(write(tmp_path / "a.json", fs, fps=24000 / 1001))
    assert doc["fr"] == pytest.approx(23.976024)
    assert len(doc["layers"]) == 1  # a transparent canvas: no background layer
    it = doc["layers"][0]["shapes"][0]["it"]
    assert [i["ty"] for i in it] == ["sh", "sh", "st", "tr"]
    assert [len(i["ks"]["k"]) for i in it[:2]] == [3, 3]


def test_schema_is_not_vacuous(tmp_path):
    doc = load(write(tmp_path / "a.json", frames(2)))
    del doc["fr"]
    assert not validator().is_valid(doc)


def test_numbers():
    assert [number(x) for x in (12.5, -0.0001, 3.0, 1 / 3, -2.5)] == ["12.5", "0", "3", "0.333", "-2.5"]


def test_deterministic_and_atomic(tmp_path):
    fs = frames(12)
    a = write(tmp_path / "a.json", fs).read_bytes()
    assert a == write(tmp_path / "b.json", fs).read_bytes()
    folder = tmp_path / "out"
    folder.mkdir()
    w = open_writer("lottie", str(folder), width=64, height=48, fps=24)
    w.add(frame(0))
    w.abort()
    assert os.listdir(folder) == []
    w = open_writer("lottie", str(folder), width=64, height=48, fps=24)
    w.add(frame(0))
    w.close()
    assert os.listdir(folder) == [FILE_NAMES["lottie"]]


def test_unknown_curve_is_refused(tmp_path):
    w = LottieWriter(str(tmp_path / "a.json"), width=64, height=48, fps=24)
    w.add(frame(0))
    f = frame(1)
    renamed = Frame(
        1, 64, 48, f.background, (FramePath("new", "line", f.paths[1].points, False, f.paths[1].style),)
    )
    with pytest.raises(ValueError, match="'new' is not in the first frame"):
        w.add(renamed)
    w.abort()
