"""``inbetween fix`` and the fixes the report gives: each failure kind's advice, and the edits that apply it."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main
from inbetween_cli.constraints.snapping import shortest
from inbetween_cli.report import Series, frame_ranges

ROOT = Path(__file__).resolve().parent.parent
SAMPLES = ROOT / "samples"
SCHEMA = json.loads((ROOT / "schemas" / "report.schema.json").read_text())


def run(*args: str) -> tuple[int, str]:
    res = CliRunner().invoke(main, list(args))
    return res.exit_code, res.output


def report(path: Path) -> dict:
    code, out = run("validate", "--json", str(path))
    doc = json.loads(out)
    rep = doc["files"][0]["report"]
    jsonschema.validate(rep, SCHEMA)
    return rep


def fixes(rep: dict, constraint: str) -> dict[str, set[str]]:
    c = next(c for c in rep["constraints"] if c["name"] == constraint)
    out: dict[str, set[str]] = {}
    for p in c["parts"]:
        for name, crit in p["criteria"].items():
            assert (crit["fix"] is None) == crit["ok"], (name, crit)
            if not crit["ok"]:
                out.setdefault(name, set()).add(crit["fix"])
    return out


def test_fix_strings_on_the_samples() -> None:
    assert fixes(report(SAMPLES / "tcb-mismatch.yaml"), "tail-on-body") == {
        "conformity": {"set tension 0 on tail's key at t=24, or 0.2 on body's"}
    }
    assert fixes(report(SAMPLES / "clamped.yaml"), "boat-on-sea") == {
        "unique": {"use tcb or catmull-rom: clamped is not linear in the data"}
    }
    assert fixes(report(SAMPLES / "mickey-b1.yaml"), "nose-on-head") == {
        "linear": {"attach at a fixed parameter"}
    }
    assert fixes(report(SAMPLES / "mickey.yaml"), "head-area") == {
        "linear": {"cannot be guaranteed by the theorem: it is quadratic in the CVs; it is only measured"}
    }


def without_body_key(tmp_path: Path) -> Path:
    """tcb-mismatch without the body's key at t=24 and without the tail's tension."""
    out, body = [], False
    for line in (SAMPLES / "tcb-mismatch.yaml").read_text().splitlines(keepends=True):
        if line.startswith("  ") and not line.startswith("   "):
            body = line.startswith("  body:")
        if body and "{t: 24" in line:
            continue
        out.append(line.replace(", tension: 0.2", ""))
    path = tmp_path / "missing.yaml"
    path.write_text("".join(out))
    return path


def test_missing_key_fix_and_insert(tmp_path: Path) -> None:
    scene = without_body_key(tmp_path)
    got = fixes(report(scene), "tail-on-body")
    assert got["conformity"] == {
        "add a key to body at t=24 (`inbetween fix` inserts body's own drawing there)"
    }
    fixed = tmp_path / "fixed.yaml"
    code, out = run("fix", str(scene), "-o", str(fixed))
    assert code == 0, out
    assert "body t=24 key: (none) → inserted with body's own CVs at t=24" in out
    assert "its motion between keys changes" in out
    assert "1 guaranteed" in out
    assert run("validate", str(fixed))[0] == 0


def test_broken_keys_fix_names_what_snap_moves(tmp_path: Path) -> None:
    text = (SAMPLES / "tcb-mismatch.yaml").read_text().replace(", tension: 0.2", "")
    text = text.replace("[[227.754424, 374.47256]", "[[227.754424, 374.83256]")
    scene = tmp_path / "broken.yaml"
    scene.write_text(text)
    rep = report(scene)
    got = fixes(rep, "tail-on-body")
    assert got["keys"] == {"run `inbetween snap` (moves tail's CVs 0, 1 by up to 0.36 px at t=0)"}
    code, out = run("validate", str(scene))
    assert code == 1
    assert "        fix: run `inbetween snap` (moves tail's CVs 0, 1 by up to 0.36 px at t=0)" in out
    fixed = tmp_path / "fixed.yaml"
    code, out = run("fix", str(scene), "-o", str(fixed))
    assert code == 0, out
    assert "tail t=0 cvs[0]: [227.754424, 374.83256] → [227.754424, 374.47256] (snap)" in out


def test_fix_tcb_mismatch_changes_only_the_printed_number(tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    code, out = run("fix", str(SAMPLES / "tcb-mismatch.yaml"), "-o", str(fixed))
    assert code == 0, out
    assert "tail t=24 tension: 0.2 → 0 (tail-on-body: edits tail, the dependent (a) side)" in out
    before = (SAMPLES / "tcb-mismatch.yaml").read_text().splitlines()
    after = fixed.read_text().splitlines()
    changed = [(a, b) for a, b in zip(before, after, strict=True) if a != b]
    assert len(changed) == 1
    a, b = changed[0]
    assert a.replace("tension: 0.2}", "tension: 0}") == b
    assert run("validate", str(fixed))[0] == 0


def test_fix_clamped_switches_to_tcb(tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    code, out = run("fix", str(SAMPLES / "clamped.yaml"), "-o", str(fixed))
    assert code == 0, out
    assert "scene interpolation.method: clamped → tcb" in out
    assert "interpolation: {method: tcb, ends: natural}" in fixed.read_text()


def test_dry_run_writes_nothing_and_in_place_overwrites(tmp_path: Path) -> None:
    scene = tmp_path / "s.yaml"
    scene.write_text((SAMPLES / "tcb-mismatch.yaml").read_text())
    before = scene.read_bytes()
    code, out = run("fix", str(scene), "--dry-run")
    assert code == 0 and "would write" in out
    assert scene.read_bytes() == before
    assert list(tmp_path.iterdir()) == [scene]
    code, out = run("fix", str(scene), "--in-place")
    assert code == 0, out
    assert "tension: 0}" in scene.read_text()
    code, out = run("fix", str(scene), "--in-place")
    assert code == 0 and "no edits" in out  # a fixed scene needs nothing


def test_fix_refuses_to_overwrite(tmp_path: Path) -> None:
    out = tmp_path / "o.yaml"
    out.write_text("x")
    code, text = run("fix", str(SAMPLES / "tcb-mismatch.yaml"), "-o", str(out))
    assert code == 2 and "--force" in text
    code, text = run("fix", str(SAMPLES / "tcb-mismatch.yaml"), "-o", str(out), "--force")
    assert code == 0


def with_ear(tension_ear: str, extra: str) -> str:
    """tcb-mismatch with the ear's key at t=24 given a tension, the tail attached to it too, and ``extra``."""
    text = (SAMPLES / "tcb-mismatch.yaml").read_text()
    ear = "      - {t: 24, cvs: [[419.979, 263.979]"
    lines = []
    for line in text.splitlines(keepends=True):
        if line.startswith(ear):
            line = line.rstrip("\n").rstrip("}") + f", tension: {tension_ear}}}\n"
        lines.append(line)
    attach = "  - {name: tail-on-ear, kind: attach, a: {curve: tail, at: start}, b: {curve: ear, at: 0}}\n"
    return "".join(lines) + attach + extra


def test_the_b_side_is_edited_when_the_a_side_is_taken(tmp_path: Path) -> None:
    """tail-on-body sets the tail's tension to the body's 0; tail-on-ear then edits the ear, and says why."""
    scene = tmp_path / "b-side.yaml"
    scene.write_text(with_ear("0.5", ""))
    code, out = run("fix", str(scene), "--dry-run")
    assert (
        "ear t=24 tension: 0.5 → 0 (tail-on-ear: edits ear, the b side: tail's values are fixed by tail-on-body)"
        in out
    )


def test_conflicting_tensions_are_not_edited(tmp_path: Path) -> None:
    """As above, but the ear's tension is held by ear-on-eye (the eye has 0.5 too): a conflict."""
    text = with_ear(
        "0.5", "  - {name: ear-on-eye, kind: point, a: {curve: ear, at: 0}, b: {curve: eye, at: 0}}\n"
    )
    eye = "      - {t: 24, cvs: [[445.172, 301.172]"
    text = "".join(
        line.rstrip("\n").rstrip("}") + ", tension: 0.5}\n" if line.startswith(eye) else line
        for line in text.splitlines(keepends=True)
    )
    scene = tmp_path / "conflict.yaml"
    scene.write_text(text)
    code, out = run("fix", str(scene), "--dry-run")
    assert (
        "not edited: tail-on-body, tail-on-ear: tail-on-body and tail-on-ear want different tension on tail or ear"
        in out
    )
    assert "tension: 0.2 →" not in out and "tension: 0.5 →" not in out


def test_shortest_number() -> None:
    assert repr(shortest(457.6169359002455, 1e-3)) == "457.617"
    assert repr(shortest(227.75442399999997, 1e-9)) == "227.754424"
    assert shortest(1.5, 0.0) == 1.5


def test_report_fields(tmp_path: Path) -> None:
    rep = report(SAMPLES / "mickey-b1.yaml")
    (c,) = rep["constraints"]
    assert c["unit"] == "px" and c["headline"].startswith("point:")  # not the tangent's ratio
    assert c["max_residual"] > 19
    for p in c["parts"]:
        assert p["series"]["frames"] == list(range(0, 49))
        assert len(p["series"]["residual"]) == 49
        i = p["series"]["frames"].index(p["worst_frame"])
        assert p["series"]["residual"][i] == p["frame_residual"] == max(p["series"]["residual"])
    assert rep["canvas"] == [640, 480]
    tol = rep["constraints"][0]["parts"][0]["tolerance"]
    assert repr(tol) == "0.0008"
    area = report(SAMPLES / "mickey.yaml")["constraints"][1]["parts"][0]
    assert area["unit"] == "% of A₀" and area["note"].startswith("A₀ = ")
    md = tmp_path / "out"
    code, _ = run("render", str(SAMPLES / "mickey-b1.yaml"), "-o", str(md), "--format", "svg", "-q")
    text = (md / "report.md").read_text()
    assert "over tolerance: frames 1–" in text
    assert "    - fix: attach at a fixed parameter" in text


def test_frame_ranges() -> None:
    s = Series(frames=[8, 9, 10, 11, 12, 20], residual=[0.0, 1.0, 3.0, 2.0, 0.0, 5.0])
    assert frame_ranges(s, 0.5, "px") == ["frames 9–11, worst 10: 3 px", "frame 20: 5 px"]


@pytest.mark.parametrize("residual", [0.03])
def test_not_visible(residual: float) -> None:
    from inbetween_cli.report import verdict_text

    assert (
        verdict_text("violated", False, residual, "px", (640, 480))
        == "violated, not visible at 640×480: 0.03 px"
    )
    assert verdict_text("violated", True, 3.0, "px", (640, 480)) == "violated"


# --- inserting keys into scenes of every layout -----------------------------------------------

#: hand lacks arm's key at t=4 and has its own tension at t=8: `fix` inserts a key into hand
#: (hand's own CVs there), sets its tension to arm's 0, then snaps the new key onto arm's end.
HAND_ON_ARM = """\
inbetween: 1
canvas: {width: 64, height: 48}
timing: {frames: [0, 8]}
curves:
  arm:
    keys:
      - {t: 0, cvs: [[4, 40], [10, 30], [20, 24], [30, 20]]}
      - {t: 4, cvs: [[4, 40], [12, 28], [22, 22], [32, 16]]}
      - {t: 8, cvs: [[4, 40], [10, 28], [20, 20], [30, 14]]}
  hand:
HAND
constraints:
  - {name: hand-on-arm, kind: point, a: {curve: hand, at: start}, b: {curve: arm, at: end}}
"""
K0 = "{t: 0, cvs: [[30, 20], [40, 18], [50, 18], [60, 20]]}"
K8 = "{t: 8, cvs: [[30, 14], [40, 10], [50, 10], [60, 12]], tension: 0.5}"
#: the key `fix` inserts (hand's own CVs at t=4; snap then moves CV 0 onto arm's end)
K4 = "{t: 4, cvs: [[32.0, 16.0], [40, 14], [50, 14], [60, 16]]}"

LAYOUTS = {
    "flow-one-line": f"    keys: [{K0}, {K8}]",
    "flow-lines": f"    keys: [\n      {K0},\n      {K8},\n    ]",
    "flow-lines-comments": f"    keys: [\n      # first\n      {K0},\n      # last\n      {K8}\n    ]",
    "inline-comments": f"    keys:\n      # the first drawing\n      - {K0}  # start\n"
    f"      # the last drawing: more tension\n      - {K8}  # end\n    # after the keys",
    "block-comments": "    keys:\n      # the first drawing\n      - t: 0\n        cvs: [[30, 20], [40, 18], [50, 18], [60, 20]]\n"
    "      # the last drawing\n      - t: 8  # end\n        cvs:\n          - [30, 14]\n          - [40, 10]\n"
    "          - [50, 10]\n          - [60, 12]\n        tension: 0.5",
}


def fixed_text(
    tmp_path: Path, text: str, name: str = "scene.yaml", tension: str = "hand t=8 tension: 0.5 → 0"
) -> str:
    """``inbetween fix`` on ``text``: exit 0, the fixed scene validates with exit 0; its text, bytes as written."""
    scene, out = tmp_path / name, tmp_path / ("fixed-" + name)
    scene.write_bytes(text.encode())
    code, printed = run("fix", str(scene), "-o", str(out))
    assert code == 0, printed
    assert "hand t=4 key: (none) → inserted with hand's own CVs at t=4" in printed
    assert tension in printed
    assert run("validate", str(out))[0] == 0
    return out.read_bytes().decode()


def changed_lines(before: str, after: str) -> tuple[list[str], list[str]]:
    """Lines only in ``before``, lines only in ``after`` (in order)."""
    import difflib

    diff = list(difflib.ndiff(before.splitlines(), after.splitlines()))
    return [d[2:] for d in diff if d.startswith("- ")], [d[2:] for d in diff if d.startswith("+ ")]


@pytest.mark.parametrize("layout", list(LAYOUTS))
def test_fix_inserts_a_key_in_the_layout_of_its_neighbours(tmp_path: Path, layout: str) -> None:
    text = HAND_ON_ARM.replace("HAND", LAYOUTS[layout])
    after = fixed_text(tmp_path, text)
    gone, added = changed_lines(text, after)
    # only the tension and the new key: every comment and every other line is kept
    assert all("0.5" in g for g in gone), gone
    assert all("0.5" not in a for a in added), added
    if layout == "flow-one-line":
        assert added == [f"    keys: [{K0}, {K4}, {K8.replace('0.5', '0')}]"]
        return
    lines = after.splitlines()
    new = next(i for i, line in enumerate(lines) if "t: 4" in line and "[32.0, 16.0]" in line)
    assert lines[new].strip() in (K4, K4 + ",", "- " + K4), lines[new]  # a line of its own
    assert lines[new].startswith("      ") and not lines[new].startswith(
        "       "
    )  # as indented as the others
    # the comments that lead the t=8 key still lead it: the new key goes above them
    assert "t: 8" in lines[new + 1] or lines[new + 1].strip().startswith("#"), lines[new : new + 3]
    assert "t: 0" in lines[new - 1] or "[30, 20]" in lines[new - 1], lines[new - 2 : new + 1]


def test_fix_keeps_crlf_line_endings(tmp_path: Path) -> None:
    text = HAND_ON_ARM.replace("HAND", LAYOUTS["block-comments"]).replace("\n", "\r\n")
    after = fixed_text(tmp_path, text)
    assert after.count("\n") == after.count("\r\n") == text.count("\r\n") + 1  # one line more, no bare LF
    assert "\r\n      - {t: 4, cvs: [[32.0, 16.0]" in after


def test_fix_keeps_a_json_scene_json(tmp_path: Path) -> None:
    import yaml

    data = yaml.safe_load(HAND_ON_ARM.replace("HAND", LAYOUTS["flow-one-line"]))
    text = json.dumps(data, indent=2) + "\n"
    after = fixed_text(tmp_path, text, "scene.json")
    fixed = json.loads(after)  # still JSON
    hand = fixed["curves"]["hand"]["keys"]
    assert [k["t"] for k in hand] == [0, 4, 8]
    assert hand[1] == {"t": 4, "cvs": [[32, 16], [40, 14], [50, 14], [60, 16]]} and hand[2]["tension"] == 0
    gone, added = changed_lines(text, after)
    assert gone == ['          "tension": 0.5']
    assert added == [
        '        {"t": 4, "cvs": [[32.0, 16.0], [40, 14], [50, 14], [60, 16]]},',
        '          "tension": 0',
    ]


def test_fix_inserts_into_the_curves_that_take_the_timing(tmp_path: Path) -> None:
    """finger takes hand's timing: the key inserted into hand is inserted into finger too (cvs only)."""
    finger = "  finger:\n    basis: polyline\n    timing_of: hand\n    keys:\n      - cvs: [[60, 20], [62, 22]]\n      - cvs: [[60, 12], [62, 14]]\n"
    text = HAND_ON_ARM.replace("HAND", LAYOUTS["flow-one-line"]).replace(
        "constraints:", finger + "constraints:"
    )
    scene, out = tmp_path / "scene.yaml", tmp_path / "fixed.yaml"
    scene.write_text(text)
    code, printed = run("fix", str(scene), "-o", str(out))
    assert code == 0, printed
    assert (
        "finger t=4 key: (none) → inserted with finger's own CVs at t=4 (hand-on-arm: finger takes hand's timing (timing_of)"
        in printed
    )
    assert (
        "      - cvs: [[60, 20], [62, 22]]\n      - {cvs: [[60, 16], [62, 18]]}\n      - cvs: [[60, 12]"
        in out.read_text()
    )
    assert run("validate", str(out))[0] == 0


def test_fix_edits_the_timing_a_curve_takes(tmp_path: Path) -> None:
    """hand takes wrist's timing (no t, no tension of its own): the edits go to wrist's keys, hand gets cvs only."""
    hand = (
        "    basis: polyline\n    keys:\n      - {t: 0, cvs: [[60, 20], [62, 22]]}\n"
        "      - {t: 8, cvs: [[60, 12], [62, 14]], tension: 0.5}\n"
        "  hand:\n    timing_of: wrist\n    keys:\n      - cvs: [[30, 20], [40, 18], [50, 18], [60, 20]]\n"
        "      - cvs: [[30, 14], [40, 10], [50, 10], [60, 12]]"
    )
    text = HAND_ON_ARM.replace("  hand:\nHAND", "  wrist:\n" + hand)
    scene, out = tmp_path / "scene.yaml", tmp_path / "fixed.yaml"
    scene.write_text(text)
    code, printed = run("fix", str(scene), "-o", str(out))
    assert code == 0, printed
    assert (
        "wrist t=8 tension: 0.5 → 0 (hand-on-arm: edits wrist, whose timing hand takes (timing_of), the dependent (a) side)"
        in printed
    )
    assert "wrist t=4 key: (none) → inserted with wrist's own CVs at t=4" in printed
    after = out.read_text()
    assert (
        "      - {t: 4, cvs: [[60, 16], [62, 18]]}\n      - {t: 8, cvs: [[60, 12], [62, 14]], tension: 0}\n"
        in after
    )
    assert (
        "[60, 20]]\n      - {cvs: [[32.0, 16.0], [40, 14], [50, 14], [60, 16]]}\n      - cvs: [[30, 14]"
        in after
    )
    assert run("validate", str(out))[0] == 0


def test_fix_adds_a_field_in_the_layout_of_the_key(tmp_path: Path) -> None:
    """arm has tension 0.5 at t=8 and hand none: `fix` adds the field to hand's key, as the key writes its fields."""
    import yaml

    text = HAND_ON_ARM.replace("HAND", LAYOUTS["flow-one-line"].replace(", tension: 0.5}", "}")).replace(
        "[30, 14]]}\n  hand", "[30, 14]], tension: 0.5}\n  hand"
    )
    # a flow mapping in one line: after its last field
    flow = fixed_text(tmp_path, text, "flow.yaml", tension="hand t=8 tension: 0 → 0.5")
    assert f"{K8.replace(', tension: 0.5', '')[:-1]}, tension: 0.5}}]" in flow
    # JSON, a field a line: on a line of its own, after a comma
    as_json = json.dumps(yaml.safe_load(text), indent=2) + "\n"
    after = fixed_text(tmp_path, as_json, "scene.json", tension="hand t=8 tension: 0 → 0.5")
    json.loads(after)
    hand = after[after.index('"hand"') :]
    assert '          ],\n          "tension": 0.5\n        }' in hand
    # a block mapping in a CRLF file: a line of its own, ending in CRLF
    block = LAYOUTS["block-comments"].replace("\n        tension: 0.5", "")
    crlf = HAND_ON_ARM.replace("HAND", block).replace(
        "[30, 14]]}\n  hand", "[30, 14]], tension: 0.5}\n  hand"
    )
    after = fixed_text(tmp_path, crlf.replace("\n", "\r\n"), "crlf.yaml", tension="hand t=8 tension: 0 → 0.5")
    assert "          - [60, 12]\r\n        tension: 0.5\r\n" in after
    assert after.count("\n") == after.count("\r\n")
