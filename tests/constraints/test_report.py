"""report.json / report.md, exit codes, ``validate --json`` and the overlay."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import jsonschema
import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from inbetween_cli.cli import main
from inbetween_cli.report import Report, summary_line

from ._scenes import ATTACH, CENTRE, HEAD, ROTATIONS, at, circle_cvs, keys, mickey, rotate

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "schemas" / "report.schema.json"

AREA = {"kind": "area", "curve": "head", "name": "head-area"}
INSIDE = {"kind": "inside", "curve": "eye", "of": "head", "name": "eye-in-head"}


def with_eye(data: dict[str, Any]) -> dict[str, Any]:
    """Add a small circle near the head's centre, turning with it: inside, never guaranteed."""
    eye = circle_cvs(CENTRE + [20, -10], 12)
    data["curves"]["eye"] = {"closed": True, "keys": keys({t: rotate(eye, a) for t, a in ROTATIONS.items()})}
    return data


def broken() -> dict[str, Any]:
    data = mickey([ATTACH])
    data["curves"]["nose"]["keys"][1]["cvs"][0][0] += 3.0
    return data


SCENES = {
    "guaranteed": lambda: mickey([ATTACH]),
    "observed": lambda: with_eye(mickey([ATTACH, INSIDE])),
    "violated": lambda: with_eye(mickey([ATTACH, INSIDE, AREA])),
    "broken-at-keys": broken,
}


def write(tmp_path: Path, data: dict[str, Any], name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def run(*args: str) -> Any:
    return CliRunner().invoke(main, list(args))


def schema_errors(instance: Any) -> list[str]:
    """Problems of ``instance`` against schemas/report.schema.json (jsonschema is a dev dependency)."""
    schema = json.loads(SCHEMA.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    return [e.message for e in jsonschema.Draft202012Validator(schema).iter_errors(instance)]


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Any]:
    tmp = tmp_path_factory.mktemp("render")
    scene = write(tmp, SCENES["violated"]())
    out = tmp / "frames"
    res = run("render", str(scene), "-o", str(out), "--format", "svg", "--overlay")
    return scene, out, res


def test_render_writes_frames_and_reports(rendered: tuple[Path, Path, Any]) -> None:
    _, out, res = rendered
    assert res.exit_code == 1, res.output  # one constraint is violated
    names = {p.name for p in out.iterdir()}
    assert {f"frame_{i:04d}.svg" for i in range(49)} | {"report.json", "report.md"} <= names
    assert not any(n.endswith(".png") for n in names)
    assert {p.name for p in (out / "overlay").iterdir()} == {f"frame_{i:04d}.svg" for i in range(49)}
    assert "wrote 100 files for 49 frames" in res.output  # 49 frames, 49 review frames, 2 reports


def test_report_json_matches_the_schema(rendered: tuple[Path, Path, Any]) -> None:
    _, out, _ = rendered
    text = (out / "report.json").read_text()
    report = Report.model_validate_json(text)
    data = json.loads(text)
    assert schema_errors(data) == []
    # the validation is real: a wrong verdict and a missing field are caught
    data["constraints"][0]["verdict"] = "fine"
    del data["summary"]["broken-at-keys"]
    assert len(schema_errors(data)) == 2
    assert report.summary.model_dump(by_alias=True) == {
        "total": 3,
        "guaranteed": 1,
        "observed": 1,
        "repaired": 0,
        "violated": 1,
        "broken-at-keys": 0,
    }
    assert [c.name for c in report.constraints] == ["nose-on-head", "eye-in-head", "head-area"]
    assert [c.verdict for c in report.constraints] == ["guaranteed", "observed", "violated"]
    assert report.frames == (0, 48) and report.samples == 3
    attach = report.constraints[0]
    assert [p.kind for p in attach.parts] == ["point", "derivative"]
    assert all(set(p.criteria) == {"linear", "keys", "conformity", "unique"} for p in attach.parts)
    area = report.constraints[2]
    assert area.max_residual == area.parts[0].max_residual > area.tolerance
    assert area.unit == "% of A₀"
    assert 0 < area.worst_frame < 48 and area.worst_frame != 24
    assert text.endswith("}\n")


def test_report_md_has_summary_and_every_constraint(rendered: tuple[Path, Path, Any]) -> None:
    _, out, _ = rendered
    md = (out / "report.md").read_text()
    report = Report.model_validate_json((out / "report.json").read_text())
    line = summary_line(report.summary)
    assert line == "3 constraints: 1 guaranteed, 1 observed, 1 violated, 0 broken-at-keys"
    assert f"**{line}**" in md
    for c in report.constraints:
        assert f"## {c.name} ({c.kind}): {c.verdict}" in md
        assert f"| {c.name} | {c.kind} | {c.verdict} |" in md
    assert "pass conformity: nose and head interpolate their CVs with the same weights" in md
    # a failing criterion: the plain reason, the math on a line of its own, then the fix
    lines = md.splitlines()
    i = lines.index(
        "  - FAIL linear: head's area can change between keys: an area is not kept by interpolation"
    )
    assert (
        lines[i + 1]
        == '    - an area is quadratic in the CVs, not a linear map (docs/theory.md, "What is not a linear map")'
    )
    assert lines[i + 2].startswith("    - fix: cannot be guaranteed by the theorem")


def test_validate_json_equals_the_rendered_report(rendered: tuple[Path, Path, Any]) -> None:
    scene, out, _ = rendered
    res = run("validate", "--json", str(scene))
    assert res.exit_code == 1
    assert json.loads(res.stdout)["files"][0]["report"] == json.loads((out / "report.json").read_text())


def test_validate_json_lists_several_scenes(tmp_path: Path) -> None:
    a = write(tmp_path, SCENES["guaranteed"](), "a.yaml")
    b = write(tmp_path, SCENES["observed"](), "b.yaml")
    res = run("validate", "--json", str(a), str(b))
    assert res.exit_code == 0
    listed = [f["report"] for f in json.loads(res.stdout)["files"]]
    assert [r["scene"] for r in listed] == [str(a), str(b)]
    assert [r["summary"]["observed"] for r in listed] == [0, 1]


@pytest.mark.parametrize("command", ["render", "validate"])
@pytest.mark.parametrize(
    ("which", "plain", "strict"),
    [("guaranteed", 0, 0), ("observed", 0, 1), ("violated", 1, 1), ("broken-at-keys", 1, 1)],
)
def test_exit_codes(command: str, which: str, plain: int, strict: int, tmp_path: Path) -> None:
    scene = write(tmp_path, SCENES[which]())
    out = ["-o", str(tmp_path / "out"), "--format", "svg"] if command == "render" else []
    res = run(command, str(scene), *out)
    assert res.exit_code == plain, res.output
    assert f", 1 {which}" in res.output or f": 1 {which}" in res.output
    assert run(command, str(scene), *out, "--strict").exit_code == strict


def test_validate_table_names_the_failing_criterion(tmp_path: Path) -> None:
    res = run("validate", str(write(tmp_path, SCENES["violated"]())))
    lines = res.stdout.splitlines()
    assert lines[1].endswith("3 constraints: 1 guaranteed, 1 observed, 1 violated, 0 broken-at-keys")
    assert any(line.split()[:3] == ["violated", "head-area", "area"] for line in lines)
    i = lines.index(
        "      area: head encloses A₀: linear: head's area can change between keys: an area is not kept by interpolation"
    )
    assert (
        lines[i + 1]
        == '        an area is quadratic in the CVs, not a linear map (docs/theory.md, "What is not a linear map")'
    )
    assert lines[i + 2].startswith("        fix: cannot be guaranteed by the theorem")
    assert any(line.split()[:2] == ["guaranteed", "nose-on-head"] for line in lines)


def test_criteria_carry_reason_detail_and_fix(tmp_path: Path) -> None:
    """report.json: every criterion has ok, reason, detail, fix in that order; a failing one has all three."""
    res = run("validate", "--json", str(write(tmp_path, SCENES["violated"]())))
    rep = json.loads(res.stdout)["files"][0]["report"]
    assert not schema_errors(rep)
    for c in rep["constraints"]:
        for p in c["parts"]:
            for crit in p["criteria"].values():
                assert list(crit) == ["ok", "reason", "detail", "fix"]
                if not crit["ok"]:
                    assert crit["reason"] and crit["detail"] and crit["fix"]
                    assert crit["detail"] not in crit["reason"]
    area = rep["constraints"][2]["parts"][0]["criteria"]["linear"]
    assert area["reason"] == "head's area can change between keys: an area is not kept by interpolation"
    assert area["detail"].startswith("an area is quadratic in the CVs, not a linear map")


def test_merge_carries_the_detail(tmp_path: Path) -> None:
    from inbetween_cli.report import merge, to_markdown

    scene = str(write(tmp_path, SCENES["violated"]()))
    halves = [
        Report.model_validate(
            json.loads(run("validate", "--json", "--frames", f, scene).stdout)["files"][0]["report"]
        )
        for f in ("0:20", "21:48")
    ]
    merged = merge(halves)
    whole = Report.model_validate(json.loads(run("validate", "--json", scene).stdout)["files"][0]["report"])
    got = [p.criteria for c in merged.constraints for p in c.parts]
    assert got == [p.criteria for c in whole.constraints for p in c.parts]
    assert any(crit.detail for criteria in got for crit in criteria.values() if not crit.ok)
    assert "    - an area is quadratic in the CVs" in to_markdown(merged)


def test_report_schema_is_not_stale() -> None:
    res = run("schema", "--report")
    assert res.exit_code == 0
    assert res.stdout == SCHEMA.read_text()
    assert json.loads(res.stdout)["$id"] == "report.schema.json"


# --- overlay ----------------------------------------------------------------------------


def markers(svg: str) -> list[dict[str, str]]:
    """Attributes of every constraint marker circle."""
    tags = re.findall(r"<circle\b[^>]*>", svg)
    found = [dict(re.findall(r'([\w-]+)="([^"]*)"', tag)) for tag in tags]
    return [m for m in found if m.get("class", "").startswith("constraint")]


def circles(svg: str) -> list[str]:
    return [m["class"] for m in markers(svg)]


def glyphs(svg: str) -> list[str]:
    """Ticks and crosses of the overlay's parts (titled; the legend's have no title), in order."""
    return re.findall(r'<g class="glyph (tick|cross)"><title>', svg)


def test_overlay_marks_constraint_points(tmp_path: Path) -> None:
    """The attach holds (tick); a copy on a curve with other tension fails between keys (cross).

    The glyphs are in the review frames (overlay/); the frames themselves stay clean.
    """
    data = mickey([ATTACH], nose_params={24: {"tension": 0.2}})
    data["curves"]["nose2"] = {"keys": [dict(k, tension=0.0) for k in data["curves"]["nose"]["keys"]]}
    data["constraints"] = [
        {**ATTACH, "name": "good", "a": {"curve": "nose2", "at": "start"}},
        {**ATTACH, "name": "bad"},
    ]
    out = tmp_path / "out"
    res = run("render", str(write(tmp_path, data)), "-o", str(out), "--format", "svg", "--overlay")
    assert res.exit_code == 1
    at_key = (out / "overlay" / "frame_0000.svg").read_text()
    between = (out / "overlay" / "frame_0012.svg").read_text()
    assert glyphs(at_key) == ["tick"]  # 2 constraints × (point, tangent) at one point, all hold at t=0
    # bad's point strays less than a glyph's size from good's: one cross, one label for both
    assert glyphs(between) == ["cross"]
    label = re.findall(r"<text [^>]*>([^<]*good[^<]*)</text>", between)
    assert len(label) == 1 and "; bad: " in label[0] and " px" in label[0], label
    plain = tmp_path / "plain"
    run("render", str(write(tmp_path, data)), "-o", str(plain), "--format", "svg")
    assert circles((out / "frame_0012.svg").read_text()) == []
    assert (out / "frame_0012.svg").read_bytes() == (plain / "frame_0012.svg").read_bytes()


def test_overlay_marker_sits_on_the_constrained_point(rendered: tuple[Path, Path, Any]) -> None:
    """One glyph for the attach's point and tangent, at a's point (area and inside mark their curve)."""
    from inbetween_cli.pipeline import check, overlay_plan, plan
    from inbetween_cli.render.build import FrameBuilder
    from inbetween_cli.scene.load import read_scene
    from inbetween_cli.timeline import compile_scene

    scene_path, out, _ = rendered
    scene = read_scene(str(scene_path)).scene
    job, rig = plan(scene, 0, 24), compile_scene(scene)
    overlay = overlay_plan(scene, check(scene, str(scene_path), job, rig=rig), job, rig)
    frames = list(FrameBuilder(scene, rig).frames(job.frames, job.times))
    for frame, degrees in ((0, ROTATIONS[0]), (24, ROTATIONS[24])):
        review = overlay.annotate(frames[frame], frame, float(job.times[frame]), rig)
        found = [g for g in review.glyphs if g.shape in ("tick", "cross") and "point:" in g.title]
        assert [g.shape for g in found] == ["tick"] and "tangent:" in found[0].title
        expected = at(HEAD, rotate(circle_cvs(), degrees), 1.5)  # nose start = head(1.5)
        assert np.allclose([found[0].x, found[0].y], expected, atol=0.01)
        assert glyphs((out / "overlay" / f"frame_{frame:04d}.svg").read_text())[0] == "tick"


def test_every_part_reports_its_bound(rendered: tuple[Path, Path, Any]) -> None:
    """Exact bounds (issue 13 §7.2): areas and guaranteed parts exact, inside sampled; report.md says so."""
    _, out, _ = rendered
    report = Report.model_validate_json((out / "report.json").read_text())
    by_name = {c.name: c for c in report.constraints}
    for p in by_name["nose-on-head"].parts:
        assert p.bound is not None and p.bound.exact and p.bound.value == p.max_residual
    (area,) = by_name["head-area"].parts
    assert area.bound is not None and area.bound.exact
    assert area.bound.value >= area.max_residual and (area.bound.t0, area.bound.t1) == (0, 48)
    (inside,) = by_name["eye-in-head"].parts
    assert inside.bound is not None and not inside.bound.exact
    assert inside.bound.value == inside.max_residual
    md = (out / "report.md").read_text()
    assert f"stays within A₀ ± {area.bound.value:.3g} % of A₀ for every t in [0, 48]" in md
    assert "px of each other for every t in [0, 48]" in md


def test_a_violation_between_samples_is_never_missed(tmp_path: Path) -> None:
    """With no samples, a distance that holds at every frame is violated between them: the bound decides."""
    data = mickey(
        [{"kind": "distance", "a": {"curve": "nose", "at": "end"}, "b": {"curve": "head", "at": 0.3}}],
        rotations={0: 0.0, 24: 35.0, 48: -25.0},
    )
    res = run("validate", "--json", "--samples", "0", str(write(tmp_path, data)))
    (part,) = json.loads(res.stdout)["files"][0]["report"]["constraints"][0]["parts"]
    assert part["bound"]["exact"] and part["bound"]["value"] > part["max_residual"]
    data["constraints"][0]["tolerance"] = (part["bound"]["value"] + part["max_residual"]) / 2
    res = run("validate", "--json", "--samples", "0", str(write(tmp_path, data)))
    (part,) = json.loads(res.stdout)["files"][0]["report"]["constraints"][0]["parts"]
    assert part["max_residual"] <= part["tolerance"] < part["bound"]["value"]
    assert part["verdict"] == "violated"
