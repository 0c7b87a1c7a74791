"""Every sample's constraint verdicts, exactly, and why the not-guaranteed ones are not.

Each scene in ``samples/`` must be listed in :data:`EXPECTED` (a new sample cannot go
untested), be what its generator in ``tools/samples/`` makes (run ``make samples``),
carry a description and have its row in ``samples/README.md``. The verdicts are the checker's over the scene's whole frame range with the
default extra samples, as ``inbetween validate`` prints them; for every part that is
not guaranteed, :data:`REASONS` names the one criterion that fails and a phrase of
its reason.
"""

from __future__ import annotations

import json
import re
from functools import cache
from pathlib import Path

import pytest

from inbetween_cli.constraints.check import ConstraintResult
from inbetween_cli.pipeline import check, overlay_markers, plan
from inbetween_cli.scene.load import read_scene
from inbetween_cli.snap import snap_keys
from tools.samples import SAMPLES as GENERATORS
from tools.samples import generate

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
SCENES = sorted(p.name for p in SAMPLES.iterdir() if p.is_file() and p.suffix in (".yaml", ".json"))

#: sample file → {constraint name: verdict}
EXPECTED: dict[str, dict[str, str]] = {
    "mickey.yaml": {"nose-on-head": "guaranteed", "head-area": "violated"},
    "mickey-b1.yaml": {"nose-on-head": "violated"},
    "clamped.yaml": {"boat-on-sea": "violated"},
    "tcb-mismatch.yaml": {"tail-on-body": "violated"},
    "fillet.yaml": {"ramp-fillet": "guaranteed"},
    "t-junction.yaml": {"branch-on-stem": "guaranteed"},
    "intersection.yaml": {"sails-cross": "guaranteed"},
    "two-point-loop.yaml": {"handle-on-mug": "guaranteed"},
    "join.yaml": {"hammock": "guaranteed"},
    "angle-distance.yaml": {
        "rod-on-roof": "guaranteed",
        "rod-on-bob": "guaranteed",
        "bob-distance": "guaranteed",
        "bob-angle": "guaranteed",
    },
    "angle-distance-free.yaml": {
        "rod-on-ceiling": "guaranteed",
        "rod-on-bob": "guaranteed",
        "bob-distance": "violated",
        "bob-angle": "violated",
    },
    "bouncing-ball.yaml": {},
    "gallery.yaml": {},
    "walk-cycle.json": {},
    "lantern-cycle.yaml": {"tassel-on-lantern": "guaranteed"},
    "vase.yaml": {},
    "branch-tube.yaml": {"branch-on-trunk": "guaranteed"},
    "balloon.yaml": {},
    "coincide.yaml": {"nose-on-snout": "guaranteed"},
    "pendulum.yaml": {"pivot": "guaranteed", "bob-on-rod": "guaranteed", "rod-length": "violated"},
    "mickey-contact.yaml": {"nose-touches-snout": "violated"},
    "ball-floor.yaml": {
        "floor-left": "guaranteed",
        "floor-right": "guaranteed",
        "ball-above-floor": "violated",
        "ball-area": "violated",
    },
}

#: sample file → the constraints ``--repair`` repairs (verdict ``repaired``); every other
#: constraint of the sample keeps its verdict of :data:`EXPECTED`.
REPAIRED: dict[str, set[str]] = {
    "mickey.yaml": {"head-area"},
    "angle-distance-free.yaml": {"bob-distance", "bob-angle"},
    "pendulum.yaml": {"rod-length"},
    "mickey-contact.yaml": {"nose-touches-snout"},
    "ball-floor.yaml": {"ball-above-floor", "ball-area"},
}

#: (sample, constraint) → (the criterion that fails, a phrase of its reason), for every
#: part of the constraint that is not guaranteed.
REASONS: dict[tuple[str, str], tuple[str, str]] = {
    ("mickey.yaml", "head-area"): ("linear", "an area is not kept by interpolation"),
    ("mickey-b1.yaml", "nose-on-head"): ("linear", "the parameter of head moves between keys"),
    ("clamped.yaml", "boat-on-sea"): ("unique", "not a fixed mix of the keys"),
    ("tcb-mismatch.yaml", "tail-on-body"): ("conformity", "different tension at t=24 (0.2 vs 0)"),
    ("angle-distance-free.yaml", "bob-distance"): (
        "linear",
        "the offset vector between the two points changes",
    ),
    ("angle-distance-free.yaml", "bob-angle"): (
        "linear",
        "the turn or length ratio between the two tangents changes",
    ),
    ("pendulum.yaml", "rod-length"): ("linear", "the offset vector between the two points changes"),
    ("mickey-contact.yaml", "nose-touches-snout"): ("linear", "touching is not kept by interpolation"),
    ("ball-floor.yaml", "ball-above-floor"): ("linear", "is not kept by interpolation"),
    ("ball-floor.yaml", "ball-area"): ("linear", "an area is not kept by interpolation"),
}


@cache
def results(name: str) -> dict[str, ConstraintResult]:
    """The checker's results of one sample, by constraint name."""
    scene = read_scene(SAMPLES / name).scene
    return {r.name: r for r in check(scene, name, plan(scene)).results}


def test_every_sample_is_listed() -> None:
    assert set(SCENES) == set(EXPECTED), "add new samples to EXPECTED (and remove deleted ones)"
    others = {p.name for p in SAMPLES.iterdir()} - set(SCENES)
    # samples/drawn/: drawings and the scenes `inbetween import` made of them (tests/importing/)
    assert others == {"README.md", "drawn"}, "samples/ holds scenes, its README and drawn/ only"


def test_every_sample_has_a_generator() -> None:
    assert set(GENERATORS) == set(SCENES), "add the sample's module to tools/samples/ (SAMPLES)"


@pytest.mark.parametrize("name", SCENES)
def test_sample_is_what_its_generator_makes(name: str) -> None:
    """Fails when a committed sample is stale or edited by hand: run `make samples`."""
    committed = (SAMPLES / name).read_text(encoding="utf-8")
    assert committed == generate(name), f"samples/{name} is not what tools/samples/ makes: run make samples"


@pytest.mark.parametrize("name", SCENES)
def test_sample_has_a_description(name: str) -> None:
    """YAML: an opening comment after the schema line; JSON: a ``description`` field."""
    text = (SAMPLES / name).read_text(encoding="utf-8")
    if name.endswith(".json"):
        description = json.loads(text).get("description")
        assert isinstance(description, str)
        assert read_scene(SAMPLES / name).scene.description == description
    else:
        comment = [line for line in text.splitlines()[1:] if line.startswith("#")]
        description = " ".join(line.lstrip("# ") for line in comment)
    assert len(description) > 80, description
    if EXPECTED[name]:
        assert "Expected verdict" in description
    else:
        assert "No constraints" in description


def readme_rows(repaired: bool = False) -> dict[str, dict[str, str]]:
    """``samples/README.md``'s table: sample → {constraint: verdict} of its verdicts column.

    With ``repaired``, the verdicts after ``with `--repair`:`` in that column instead
    (samples without such a part are left out).
    """
    rows: dict[str, dict[str, str]] = {}
    for line in (SAMPLES / "README.md").read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 3 or not re.fullmatch(r"`[\w.-]+`", cells[0]):
            continue
        before, _, after = cells[2].partition("with `--repair`:")
        if repaired:
            if after:
                rows[cells[0].strip("`")] = dict(re.findall(r"`([\w-]+)` (repaired)", after))
            continue
        verdicts = dict(re.findall(r"`([\w-]+)` (guaranteed|observed|violated|broken-at-keys)", before))
        assert verdicts or cells[2] == "no constraints", line
        rows[cells[0].strip("`")] = verdicts
    return rows


def test_readme_table_lists_every_sample_with_its_verdicts() -> None:
    assert readme_rows() == EXPECTED, "samples/README.md: one row per sample, its verdicts as in EXPECTED"


def test_readme_table_says_what_repair_repairs() -> None:
    """A row's ``with `--repair`: `NAME` repaired`` names exactly the parts of :data:`REPAIRED`."""
    expected = {name: dict.fromkeys(sorted(cs), "repaired") for name, cs in REPAIRED.items()}
    assert readme_rows(repaired=True) == expected
    for name, cs in REPAIRED.items():
        assert cs and all(EXPECTED[name][c] == "violated" for c in cs), "repair repairs violated constraints"


@pytest.mark.parametrize("name", sorted(REPAIRED))
def test_repair_repairs_the_violated_samples(name: str) -> None:
    """``--repair``: the named parts become repaired, within tolerance on every frame; the rest keep their verdicts.

    The guaranteed constraints stay guaranteed, at round-off level after repair.
    """
    scene = read_scene(SAMPLES / name).scene
    checked = check(scene, name, plan(scene), repair=True)
    got = {r.name: r for r in checked.results}
    want = {c: "repaired" if c in REPAIRED[name] else v for c, v in EXPECTED[name].items()}
    assert {n: r.verdict for n, r in got.items()} == want
    for result in got.values():
        for part in result.parts:
            assert part.max_residual <= part.tolerance, (result.name, part.label)
            if result.verdict == "guaranteed":
                assert part.max_residual <= 1e-6 * part.tolerance, (result.name, part.label)


def test_reasons_name_not_guaranteed_constraints_only() -> None:
    not_guaranteed = {(s, c) for s, cs in EXPECTED.items() for c, v in cs.items() if v != "guaranteed"}
    assert set(REASONS) == not_guaranteed


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_verdicts(name: str) -> None:
    got = {n: r.verdict for n, r in results(name).items()}
    assert got == EXPECTED[name]


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_guaranteed_parts_meet_every_criterion(name: str) -> None:
    for cname, result in results(name).items():
        if result.verdict != "guaranteed":
            continue
        for part in result.parts:
            failed = {k: c.reason for k, c in part.criteria.items() if not c.ok}
            assert not failed, f"{cname}: {part.label}: {failed}"
            assert part.max_residual <= 1e-6 * part.tolerance  # round-off level: the theorem


@pytest.mark.parametrize(("name", "cname"), sorted(REASONS), ids=lambda v: v)
def test_not_guaranteed_reason(name: str, cname: str) -> None:
    criterion, phrase = REASONS[(name, cname)]
    result = results(name)[cname]
    unguaranteed = [p for p in result.parts if p.verdict != "guaranteed"]
    assert unguaranteed
    for part in unguaranteed:
        failed = {k for k, c in part.criteria.items() if not c.ok}
        assert failed == {criterion}, f"{part.label}: {failed}"
        assert phrase in part.criteria[criterion].reason, part.criteria[criterion].reason


def test_violations_are_visible() -> None:
    """The violated samples drift by more than a pixel (or a tenth in relative units)."""
    for name, cname, least in [
        ("mickey-b1.yaml", "nose-on-head", 10.0),
        ("clamped.yaml", "boat-on-sea", 5.0),
        ("tcb-mismatch.yaml", "tail-on-body", 3.0),
        ("angle-distance-free.yaml", "bob-distance", 20.0),
    ]:
        point = max(p.max_residual for p in results(name)[cname].parts if p.unit == "px")
        assert point > least, (name, cname, point)
    assert results("mickey.yaml")["head-area"].parts[0].max_residual > 0.1  # the area drops > 10 %
    assert results("angle-distance-free.yaml")["bob-angle"].parts[0].max_residual > 0.5  # degrees


@pytest.mark.parametrize("name", sorted(n for n, cs in EXPECTED.items() if cs))
def test_samples_are_snapped(name: str) -> None:
    _, moves = snap_keys(read_scene(SAMPLES / name).scene)
    assert moves == [], f"run: inbetween snap samples/{name} --in-place"


def test_failing_overlay_marker_is_drawn_on_top() -> None:
    """tcb-mismatch at frame 12: the tangent holds, the point does not; same spot, red on top."""
    scene = read_scene(SAMPLES / "tcb-mismatch.yaml").scene
    job = plan(scene)
    marks = overlay_markers(check(scene, "tcb-mismatch.yaml", job).results, job)[12]
    assert [m.ok for m in marks] == [True, False]
    assert (marks[0].x, marks[0].y) == (marks[1].x, marks[1].y)
