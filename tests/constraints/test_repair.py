"""``--repair``: violated parts brought within tolerance on every frame, guaranteed ones kept exact.

Measured independently of the repair: every frame's residuals are computed again from the
repaired rig's CVs with a fresh checker, the keys are compared with the scene as written,
and the bytes of renders with ``--jobs`` and shards are compared with one another.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.constraints import repair as repair_module
from inbetween_cli.constraints.check import Checker
from inbetween_cli.constraints.parts import expand
from inbetween_cli.pipeline import Checked, check, plan
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import Correction, compile_scene, drawing_times, frame_numbers
from tests.conftest import invoke
from tests.constraints.test_report import schema_errors

SAMPLES = Path(__file__).resolve().parents[2] / "samples"


def repaired(name: str) -> tuple[Checked, object]:
    scene = read_scene(str(SAMPLES / name)).scene
    return check(scene, name, plan(scene, formats=()), repair=True), scene


def parts_of(checked: Checked) -> dict[str, object]:
    return {p.label: p for r in checked.results for p in r.parts}


@pytest.mark.parametrize(
    "name", ["mickey.yaml", "angle-distance-free.yaml", "tcb-mismatch.yaml", "clamped.yaml", "mickey-b1.yaml"]
)
def test_every_violated_part_is_repaired_and_every_guaranteed_one_stays_exact(name: str) -> None:
    checked, scene = repaired(name)
    before = {
        p.label: p.verdict for r in check(scene, name, plan(scene, formats=())).results for p in r.parts
    }
    assert "violated" in before.values()
    # measured again, from the repaired CVs alone: a fresh checker on every frame
    rig = checked.rig
    numbers = frame_numbers(scene.timing)
    times = drawing_times(scene.timing, numbers)
    fresh = Checker(rig, numbers, times, 0, scene_times=times).check_many(expand(scene))
    for r in fresh:
        for p in r.parts:
            if before[p.label] == "guaranteed":
                assert p.max_residual <= 1e-9 * max(1.0, p.tolerance * 1e6), p.label
            else:
                assert np.all(p.frame_residuals <= p.tolerance), (p.label, p.frame_residuals.max())
    for label, verdict in before.items():
        got = parts_of(checked)[label]
        assert got.verdict == ("repaired" if verdict == "violated" else verdict), label
        if verdict == "violated":
            assert got.repair is not None and got.repair.failed == ""
            assert got.max_residual <= got.tolerance and got.bound is not None and not got.bound.exact


def test_keys_are_never_moved() -> None:
    checked, scene = repaired("mickey.yaml")
    plain = compile_scene(scene)
    keys = sorted({t for c in plain.curves.values() for t in c.track.times})
    at = np.array(keys, dtype=np.float64)
    for name, curve in checked.rig.curves.items():
        assert np.array_equal(curve.cvs(at), plain.curves[name].cvs(at)), name
    head = checked.rig.curves["head"].correction
    assert head is not None and np.any(head.deltas)


def test_the_correction_is_the_least_one() -> None:
    """Mickey's head area: a smaller move of the CVs (shrinking the correction) breaks the area."""
    checked, scene = repaired("mickey.yaml")
    area = parts_of(checked)["area: head encloses A₀"]
    frame = area.repair.frame
    t = np.array([float(frame)])
    fix = checked.rig.curves["head"].correction
    assert fix is not None
    smaller = Correction(fix.times, fix.deltas * 0.9)
    rig = compile_scene(scene)
    from dataclasses import replace

    less = type(rig)({**rig.curves, "head": replace(rig.curves["head"], correction=smaller)})
    nose = checked.rig.curves["nose"].correction
    if nose is not None:
        less = type(rig)(
            {
                **less.curves,
                "nose": replace(rig.curves["nose"], correction=Correction(nose.times, nose.deltas * 0.9)),
            }
        )
    ev = Checker(less, np.array([frame]), t, 0)
    spec = [s for s in expand(scene) if s.kind == "area"]
    assert ev.check_many(spec)[0].parts[0].frame_residuals[0] > area.tolerance
    # and the largest move is what the report says
    moved = np.linalg.norm(fix.deltas, axis=2).max()
    assert area.repair.max_correction == pytest.approx(moved, rel=1e-12)


def test_corrections_are_piecewise_linear_in_time_between_frames() -> None:
    checked, _ = repaired("tcb-mismatch.yaml")
    fix = next(c.correction for c in checked.rig.curves.values() if c.correction is not None)
    mid = (fix.times[3] + fix.times[4]) / 2
    assert np.allclose(fix.at(np.array([mid]))[0], (fix.deltas[3] + fix.deltas[4]) / 2, rtol=0, atol=1e-12)
    assert np.array_equal(fix.at(fix.times[5:6])[0], fix.deltas[5])
    assert not np.any(fix.at(np.array([fix.times[0] - 1, fix.times[-1] + 1])))


def test_corrections_grow_from_zero_and_are_smooth_away_from_joints() -> None:
    """No popping: with fixed parameters, a frame's correction differs from the mean of its
    neighbours' by a small part of the largest change between neighbouring frames."""
    checked, scene = repaired("tcb-mismatch.yaml")
    keys = {t for c in checked.rig.curves.values() for t in c.track.times}
    for curve in checked.rig.curves.values():
        fix = curve.correction
        if fix is None:
            continue
        d = fix.deltas.reshape(fix.times.shape[0], -1)
        step = np.abs(np.diff(d, axis=0)).max()
        inner = [i for i in range(1, d.shape[0] - 1) if fix.times[i] not in keys]
        bend = max(np.abs(d[i + 1] - 2 * d[i] + d[i - 1]).max() for i in inner)
        assert bend <= 0.2 * step, curve.name
        first = np.abs(d[1]).max()
        assert first <= 1.5 * np.abs(d[2] - d[1]).max() + 1e-9  # from zero at the key, not a jump


def test_two_parts_on_shared_curves_are_solved_together() -> None:
    checked, _ = repaired("angle-distance-free.yaml")
    got = {p.kind: p for p in parts_of(checked).values()}
    assert got["distance"].verdict == "repaired" and got["angle"].verdict == "repaired"


def test_a_part_the_solver_cannot_bring_within_tolerance_stays_violated_and_says_why(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(repair_module, "MAX_STEPS", 1)
    monkeypatch.setattr(repair_module, "HALVINGS", 1)
    checked, _ = repaired("angle-distance-free.yaml")
    bad = [p for p in parts_of(checked).values() if p.verdict == "violated"]
    assert bad
    for p in bad:
        assert p.repair is not None
        assert "the least change found in 1 Gauss–Newton steps leaves it at" in p.repair.failed
        assert p.repair.failed.startswith("at frame ")


def test_nothing_to_repair_changes_nothing() -> None:
    scene = read_scene(str(SAMPLES / "angle-distance.yaml")).scene
    job = plan(scene, formats=())
    plain, fixed = check(scene, "s", job), check(scene, "s", job, repair=True)
    assert not fixed.rig.corrected
    assert [r.verdict for r in plain.results] == [r.verdict for r in fixed.results]


def test_cli_repair_report_and_exit_status(tmp_path: Path) -> None:
    out = tmp_path / "frames"
    result = invoke(str(SAMPLES / "mickey.yaml"), "-o", str(out), "--format", "svg", "--repair", "-q")
    assert result.exit_code == 0, result.output
    data = json.loads((out / "report.json").read_text())
    assert schema_errors(data) == []
    assert data["summary"]["repaired"] == 1 and data["summary"]["violated"] == 0
    area = next(c for c in data["constraints"] if c["kind"] == "area")
    assert area["verdict"] == "repaired"
    fix = area["parts"][0]["repair"]
    assert fix["max_correction"] > 1 and fix["residual_after"] <= area["tolerance"] and fix["failed"] is None
    # the move at every frame of the series: zero at the keys, the largest at the frame named
    moves = dict(zip(area["parts"][0]["series"]["frames"], fix["moves"], strict=True))
    assert len(moves) == 49 and moves[0] == moves[24] == moves[48] == 0.0
    assert max(moves.values()) == fix["max_correction"] == moves[fix["frame"]]
    assert "- repair: moved CVs by up to" in (out / "report.md").read_text()
    # without --repair the same scene is violated (exit 1); --strict refuses a repaired one
    assert (
        invoke(str(SAMPLES / "mickey.yaml"), "-o", str(tmp_path / "plain"), "--format", "svg", "-q").exit_code
        == 1
    )
    assert invoke("validate", str(SAMPLES / "mickey.yaml"), "--repair", "--strict", "-q").exit_code == 1
    shown = invoke("validate", str(SAMPLES / "mickey.yaml"), "--repair")
    assert (
        shown.exit_code == 0 and "1 repaired" in shown.output and "repair: moved CVs by up to" in shown.output
    )


def test_repaired_frames_are_the_same_bytes_with_jobs_and_shards(tmp_path: Path) -> None:
    scene = str(SAMPLES / "tcb-mismatch.yaml")
    common = ["--format", "svg", "--repair", "-q"]
    one, two, shard = tmp_path / "one", tmp_path / "two", tmp_path / "shard"
    assert invoke(scene, "-o", str(one), "--jobs", "1", *common).exit_code == 0
    assert invoke(scene, "-o", str(two), "--jobs", "2", *common).exit_code == 0
    assert invoke(scene, "-o", str(shard), "--shard", "2/3", *common).exit_code == 0
    frames = sorted(p.name for p in one.glob("frame_*.svg"))
    assert frames and all((one / f).read_bytes() == (two / f).read_bytes() for f in frames)
    shard_frames = sorted(p.name for p in shard.glob("frame_*.svg"))
    assert shard_frames and all((one / f).read_bytes() == (shard / f).read_bytes() for f in shard_frames)
    plain = tmp_path / "plain"
    invoke(scene, "-o", str(plain), "--format", "svg", "-q")
    assert any((one / f).read_bytes() != (plain / f).read_bytes() for f in frames)  # repair drew something


def test_report_merge_keeps_repaired(tmp_path: Path) -> None:
    scene = str(SAMPLES / "tcb-mismatch.yaml")
    out = tmp_path / "shards"
    for k in (1, 2):
        assert (
            invoke(scene, "-o", str(out), "--format", "svg", "--repair", "--shard", f"{k}/2", "-q").exit_code
            == 0
        )
    result = invoke("report", "merge", str(out), "-o", str(tmp_path / "merged"))
    assert result.exit_code == 0, result.output
    whole = tmp_path / "whole"
    invoke(scene, "-o", str(whole), "--format", "svg", "--repair", "-q")
    merged = json.loads((tmp_path / "merged" / "report.json").read_text())
    one = json.loads((whole / "report.json").read_text())
    assert merged["summary"] == one["summary"]
    assert [p["repair"] for c in merged["constraints"] for p in c["parts"]] == [
        p["repair"] for c in one["constraints"] for p in c["parts"]
    ]


def test_resume_redraws_frames_made_without_repair(tmp_path: Path) -> None:
    scene, out = str(SAMPLES / "tcb-mismatch.yaml"), tmp_path / "frames"
    invoke(scene, "-o", str(out), "--format", "svg", "-q")
    plain = (out / "frame_0010.svg").read_bytes()
    assert invoke(scene, "-o", str(out), "--format", "svg", "--repair", "--resume", "-q").exit_code == 0
    assert (out / "frame_0010.svg").read_bytes() != plain  # drawn again, from the repaired CVs
    fresh = tmp_path / "fresh"
    invoke(scene, "-o", str(fresh), "--format", "svg", "--repair", "-q")
    assert (out / "frame_0010.svg").read_bytes() == (fresh / "frame_0010.svg").read_bytes()
    # a key's frame, which repair does not move, is the same bytes either way
    assert (out / "frame_0000.svg").read_bytes() == (fresh / "frame_0000.svg").read_bytes()


def test_a_curve_drawn_the_same_at_every_key_is_held_still() -> None:
    """The pendulum's ceiling is keyed three times, always the same: repair moves the bob and rod only."""
    checked, scene = repaired("angle-distance-free.yaml")
    assert checked.rig.curves["ceiling"].correction is None
    assert checked.rig.curves["bob"].correction is not None
    assert all(p.verdict in ("guaranteed", "repaired") for p in parts_of(checked).values())
