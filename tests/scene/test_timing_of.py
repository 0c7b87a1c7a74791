"""``timing_of``: a curve that takes another's timing, and ``ends: cyclic`` in the scene file."""

from __future__ import annotations

import numpy as np
import pytest

from inbetween_cli.errors import SceneError
from inbetween_cli.pipeline import check, plan
from inbetween_cli.scene.load import read_scene
from inbetween_cli.snap import rewrite, snap_keys
from inbetween_cli.timeline import compile_scene

HEAD = """\
inbetween: 1
canvas: {width: 100, height: 100}
timing: {frames: [0, 23]}
interpolation: {method: tcb}
curves:
  head:
    basis: polyline
    interpolation: {ends: zero-velocity}
    keys:
      - {t: 0, cvs: [[0, 0], [10, 0]], tension: 0.3}
      - {t: 8, cvs: [[5, 5], [15, 5]], bias: -0.2}
      - {t: 16, cvs: [[0, 9], [10, 9]], ease_in: 0.5}
"""
NOSE = """\
  nose:
    basis: polyline
    timing_of: head
    keys:
      - cvs: [[10, 0], [12, 0]]
      - cvs: [[15, 5], [17, 5]]
      - cvs: [[10, 9], [12, 9]]
"""
ATTACH = """\
constraints:
  - kind: attach
    a: {curve: nose, at: start}
    b: {curve: head, at: end}
"""


def edit(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1, f"{old!r} occurs {text.count(old)} times"
    return text.replace(old, new)


def problems(text: str) -> list[str]:
    with pytest.raises(SceneError) as info:
        read_scene("scene.yaml", text)
    return [str(p) for p in info.value.problems]


def test_a_curve_takes_the_key_times_parameters_and_interpolation_of_another():
    scene = read_scene("scene.yaml", HEAD + NOSE).scene
    head, nose = scene.curves["head"], scene.curves["nose"]
    assert [k.t for k in nose.keys] == [0, 8, 16]
    assert [(k.tension, k.bias, k.ease_in) for k in nose.keys] == [(0.3, 0, 0), (0, -0.2, 0), (0, 0, 0.5)]
    assert nose.interpolation == head.interpolation and nose.timing_of == "head"
    assert [k.cvs for k in nose.keys] == [[[10, 0], [12, 0]], [[15, 5], [17, 5]], [[10, 9], [12, 9]]]
    rig = compile_scene(scene)
    assert rig.curves["nose"].track == rig.curves["head"].track
    assert [g.names for g in rig.groups] == [("head", "nose")]  # one product for both
    assert rig.timing_source("nose") == "head" and rig.timing_source("head") is None


def test_chains_take_the_timing_of_their_last_curve():
    tip = NOSE.replace("nose:", "tip:").replace("timing_of: head", "timing_of: nose")
    rig = compile_scene(read_scene("scene.yaml", HEAD + NOSE + tip).scene)
    assert rig.curves["tip"].track == rig.curves["head"].track
    assert rig.timing_source("tip") == "head"


def test_the_checker_says_conformity_holds_by_construction():
    scene = read_scene("scene.yaml", HEAD + NOSE + ATTACH).scene
    result = check(scene, "scene.yaml", plan(scene, formats=())).results[0]
    assert result.verdict == "guaranteed"
    reason = result.parts[0].criteria["conformity"].reason
    assert reason.startswith("nose takes its timing from head (timing_of), so nose and head")
    assert "same weights by construction" in reason


def test_unknown_curve_is_located_and_names_the_known_ones():
    text = edit(HEAD + NOSE, "timing_of: head", "timing_of: haed")
    assert problems(text) == [
        "scene.yaml:15:16: curves.nose.timing_of: unknown curve 'haed'; did you mean 'head'? curves are head"
    ]


def test_cycles_are_located_once():
    text = edit(HEAD + NOSE, "    interpolation: {ends: zero-velocity}\n", "    timing_of: nose\n")
    text = text.replace("{t: 0, cvs: [[0, 0], [10, 0]], tension: 0.3}", "{cvs: [[0, 0], [10, 0]]}")
    text = text.replace("{t: 8, cvs: [[5, 5], [15, 5]], bias: -0.2}", "{cvs: [[5, 5], [15, 5]]}")
    text = text.replace("{t: 16, cvs: [[0, 9], [10, 9]], ease_in: 0.5}", "{cvs: [[0, 9], [10, 9]]}")
    assert problems(text) == [
        "scene.yaml:8:16: curves.head.timing_of: timing_of goes round in a cycle (head → nose → head): "
        "one curve must have its own timing"
    ]


def test_a_curve_cannot_take_its_own_timing():
    text = edit(HEAD + NOSE, "timing_of: head", "timing_of: nose")
    assert problems(text) == [
        "scene.yaml:15:16: curves.nose.timing_of: timing_of goes round in a cycle (nose → nose): "
        "one curve must have its own timing"
    ]


def test_key_counts_that_differ_are_located():
    text = edit(HEAD + NOSE, "      - cvs: [[10, 9], [12, 9]]\n", "")
    assert problems(text) == [
        "scene.yaml:17:7: curves.nose.keys: nose has 2 keys but head, whose timing it takes, has 3: "
        "give nose one key per key of head, in the same order (cvs only)"
    ]


def test_timing_fields_and_interpolation_on_the_taking_curve_are_located():
    text = edit(HEAD + NOSE, "- cvs: [[15, 5], [17, 5]]", "- {t: 8, cvs: [[15, 5], [17, 5]], tension: 0.1}")
    text = edit(text, "    timing_of: head\n", "    timing_of: head\n    interpolation: {method: linear}\n")
    assert problems(text) == [
        "scene.yaml:16:20: curves.nose.interpolation: nose takes its interpolation (method, ends, period) "
        "from head (timing_of); remove it here",
        "scene.yaml:19:13: curves.nose.keys[1].t: nose takes its key times, tension, continuity, bias and "
        "ease from head (timing_of): its keys give cvs (and style) only; remove t",
        "scene.yaml:19:50: curves.nose.keys[1].tension: nose takes its key times, tension, continuity, bias "
        "and ease from head (timing_of): its keys give cvs (and style) only; remove tension",
    ]


def test_a_key_without_t_on_a_curve_without_timing_of_is_located():
    text = edit(HEAD, "{t: 8, cvs: [[5, 5], [15, 5]], bias: -0.2}", "{cvs: [[5, 5], [15, 5]]}")
    assert problems(text) == ["scene.yaml:11:9: curves.head.keys[1].t: required field is missing"]


def test_problems_of_the_other_curve_are_reported_there_only():
    text = edit(HEAD + NOSE, "{t: 8, cvs", "{t: -8, cvs")
    assert problems(text) == [
        "scene.yaml:11:13: curves.head.keys[1].t: key times must increase: t=-8 comes before the previous key's t=0"
    ]
    text = edit(HEAD + NOSE, "tension: 0.3}", "tension: 3}")
    assert problems(text) == [
        "scene.yaml:10:49: curves.head.keys[0].tension: expected a number at most 1.0, got 3"
    ]


def test_snap_moves_the_cvs_and_keeps_the_keys_without_times():
    text = HEAD + edit(NOSE, "[[10, 0], [12, 0]]", "[[10.25, 0], [12.25, 0]]") + ATTACH
    loaded = read_scene("scene.yaml", text)
    keys, moves = snap_keys(loaded.scene)
    assert [(m.curve, m.t) for m in moves] == [("nose", 0.0)]
    out = rewrite(text, loaded.source, loaded.scene, keys)
    assert out != text and out.startswith(HEAD)  # only the nose's numbers changed
    assert "t:" not in out[len(HEAD) : out.index("constraints:")]
    again = read_scene("scene.yaml", out).scene
    scene = check(again, "scene.yaml", plan(again, formats=()))
    assert scene.results[0].verdict == "guaranteed"


# --- ends: cyclic ----------------------------------------------------------------------------

CYCLE = """\
inbetween: 1
canvas: {width: 100, height: 100}
timing: {frames: [0, 23]}
interpolation: {method: tcb, ends: cyclic}
curves:
  head:
    basis: polyline
    keys:
      - {t: 0, cvs: [[0, 0], [10, 0]], tension: 0.3}
      - {t: 8, cvs: [[5, 5], [15, 5]]}
      - {t: 16, cvs: [[0, 9], [10, 9]]}
"""


def test_the_default_period_is_the_frame_range_and_frame_last_plus_one_is_frame_first():
    scene = read_scene("scene.yaml", CYCLE + NOSE + ATTACH).scene
    rig = compile_scene(scene)
    assert rig.curves["head"].track.period == 24.0 and rig.curves["nose"].track.period == 24.0
    first, after = rig.cvs(np.array([0.0])), rig.cvs(np.array([24.0]))
    for name in ("head", "nose"):
        np.testing.assert_array_equal(after[name], first[name])
    # velocity across the loop point, by finite differences of the CVs
    h = 1e-4
    v = rig.cvs(np.array([24.0 - 2 * h, 24.0 - h, 24.0, 24.0 + h, 24.0 + 2 * h]))["head"]
    left = (3 * v[2] - 4 * v[1] + v[0]) / (2 * h)
    right = (-3 * v[2] + 4 * v[3] - v[4]) / (2 * h)
    np.testing.assert_allclose(left, right, rtol=0, atol=1e-5)
    result = check(scene, "scene.yaml", plan(scene, formats=())).results[0]
    assert result.verdict == "guaranteed"


def test_a_given_period_is_used():
    text = edit(CYCLE, "ends: cyclic}", "ends: cyclic, period: 30}")
    assert compile_scene(read_scene("scene.yaml", text).scene).curves["head"].track.period == 30.0


def test_keys_beyond_one_cycle_are_located():
    text = edit(CYCLE, "{t: 16, cvs", "{t: 24, cvs")
    assert problems(text) == [
        "scene.yaml:11:13: curves.head.keys[2].t: head loops (ends: cyclic) every 24 frames (timing.frames "
        "0..23, the default period), so its keys must lie within one cycle, before t=24, where its first key "
        "(t=0) comes round again; this key is at t=24: remove it if it repeats the first drawing, or set a "
        "longer interpolation.period"
    ]


def test_a_period_without_cyclic_ends_is_located():
    text = edit(HEAD, "{ends: zero-velocity}", "{ends: zero-velocity, period: 12}")
    assert problems(text) == [
        "scene.yaml:8:50: curves.head.interpolation.period: a period applies to ends: cyclic only; head has "
        "zero-velocity ends"
    ]
    text = edit(HEAD, "{method: tcb}", "{method: tcb, period: 12}")
    assert problems(text) == [
        "scene.yaml:4:38: interpolation.period: a period applies to ends: cyclic only, and no curve that "
        "takes the scene's period has cyclic ends"
    ]


def test_a_cyclic_curve_attached_to_an_open_one_is_not_conformal():
    text = edit(HEAD, "{ends: zero-velocity}", "{ends: cyclic}") + NOSE.replace(
        "    timing_of: head\n", "    interpolation: {ends: natural}\n"
    )
    text = text.replace("- cvs: [[10, 0]", "- t: 0\n        cvs: [[10, 0]")
    text = text.replace("- cvs: [[15, 5]", "- t: 8\n        bias: -0.2\n        cvs: [[15, 5]")
    text = text.replace("- cvs: [[10, 9]", "- t: 16\n        ease_in: 0.5\n        cvs: [[10, 9]")
    text = text.replace("[[0, 0], [10, 0]], tension: 0.3}", "[[0, 0], [10, 0]]}")
    scene = read_scene("scene.yaml", text + ATTACH).scene
    result = check(scene, "scene.yaml", plan(scene, formats=())).results[0]
    conformity = result.parts[0].criteria["conformity"]
    assert not conformity.ok
    assert "nose has natural ends, head has cyclic ends" in conformity.reason
