"""``inbetween snap``: least movement of the ``a`` side's CVs so linear constraints hold,
written back into the input text with every other character kept."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main
from inbetween_cli.scene.load import read_scene
from inbetween_cli.snap import snap_keys

from ._scenes import ROTATIONS, circle_cvs, nose_on, result, rotate

#: Nose CVs 0 and 1 (the attachment's support) are pushed off by these at each key.
OFFSETS = {0: ([3.0, -2.0], [1.5, 4.0]), 24: ([-2.5, 1.0], [0.0, -3.0]), 48: ([4.0, 4.0], [-1.0, 2.5])}


def cv_line(cv: np.ndarray, comment: str) -> str:
    return f"          - [{cv[0]:.3f}, {cv[1]:.3f}]  # {comment}\n"


def scene_text() -> str:
    """Mickey with the nose a few units off the head at every key; comments everywhere."""
    lines = [
        "# Mickey, nose slightly off the head: snap should fix it.\n",
        "inbetween: 1   # format version\n",
        "canvas: {width: 640, height: 480}\n",
        "timing:\n",
        "  frames: [0, 48]  # two seconds\n",
        "curves:\n",
        "  head:\n",
        "    closed: true\n",
        "    keys:\n",
    ]
    heads = {t: rotate(circle_cvs(), a) for t, a in ROTATIONS.items()}
    for t, head in heads.items():
        lines.append(f"      - t: {t}   # head key at {t}\n")
        lines.append("        cvs:\n")
        lines += [cv_line(cv, f"head {t}/{i}") for i, cv in enumerate(head)]
    lines += ["  nose:\n", "    # the nose is the side that moves\n", "    keys:\n"]
    for t, head in heads.items():
        nose = nose_on(np.round(head, 3), 1.5)
        nose[0] += OFFSETS[t][0]
        nose[1] += OFFSETS[t][1]
        lines.append(f"      - t: {t}\n")
        lines.append("        cvs:\n")
        lines += [cv_line(cv, f"nose {t}/{i}") for i, cv in enumerate(nose)]
    lines += [
        "constraints:\n",
        "  - kind: attach   # Mickey's nose\n",
        "    name: nose-on-head\n",
        "    a: {curve: nose, at: start}\n",
        "    b: {curve: head, at: 1.5}   # fixed parameter\n",
        "# end\n",
    ]
    return "".join(lines)


def moved_line(line: str) -> bool:
    """Lines holding the nose's CVs 0 and 1: the only ones snap may change."""
    return any(f"# nose {t}/{i}\n" in line for t in OFFSETS for i in (0, 1))


@pytest.fixture
def scene_file(tmp_path: Path) -> Path:
    path = tmp_path / "mickey.yaml"
    path.write_text(scene_text())
    return path


def snap(*args: str) -> tuple[int, str]:
    out = CliRunner().invoke(main, ["snap", *args])
    return out.exit_code, out.output


def test_the_input_is_broken_at_keys(scene_file: Path) -> None:
    r = result(read_scene(scene_file).scene.model_dump())
    assert r.verdict == "broken-at-keys"


def test_snap_makes_the_attach_guaranteed(scene_file: Path, tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    before = scene_file.read_bytes()
    code, output = snap(str(scene_file), "-o", str(fixed))
    assert code == 0, output
    assert "nose t=0: moved 2 CVs by up to" in output
    assert "3 keys moved; wrote" in output
    assert scene_file.read_bytes() == before  # the input is untouched
    r = result(read_scene(fixed).scene.model_dump())
    assert r.verdict == "guaranteed"
    for part in r.parts:  # the numbers written are rounded within 1e-4 of the tolerance
        assert part.worst_key_residual < 0.01 * part.tolerance
        assert part.max_residual < 0.01 * part.tolerance
    text = fixed.read_text()
    assert "99999" not in text and "00000" not in text, "snap writes no float noise"
    validate = CliRunner().invoke(main, ["validate", str(fixed)])
    assert validate.exit_code == 0, validate.output
    assert "1 guaranteed" in validate.output


def test_snap_keeps_every_character_but_the_moved_numbers(scene_file: Path, tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    assert snap(str(scene_file), "-o", str(fixed))[0] == 0
    old, new = scene_file.read_text().splitlines(True), fixed.read_text().splitlines(True)
    assert len(old) == len(new)
    changed = [i for i, (a, b) in enumerate(zip(old, new, strict=True)) if a != b]
    assert changed and all(moved_line(old[i]) for i in changed)
    assert len(changed) == 6  # CVs 0 and 1 of the three nose keys, each one line
    for i in changed:
        # the layout and comment survive byte for byte; only the numbers differ
        assert new[i].startswith("          - [")
        assert new[i].split("]", 1)[1] == old[i].split("]", 1)[1]
    comments = [line[line.index("#") :] for line in old if "#" in line]
    assert comments == [line[line.index("#") :] for line in new if "#" in line]


def test_only_the_a_side_moves(scene_file: Path, tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    assert snap(str(scene_file), "-o", str(fixed))[0] == 0
    before, after = read_scene(scene_file).scene, read_scene(fixed).scene
    assert before.curves["head"] == after.curves["head"]
    for k, (b, a) in enumerate(zip(before.curves["nose"].keys, after.curves["nose"].keys, strict=True)):
        old, new = np.array(b.cvs), np.array(a.cvs)
        assert np.array_equal(old[2:], new[2:]), k  # off the attachment's support: untouched
        assert not np.array_equal(old[:2], new[:2])
        moved = np.linalg.norm(new[:2] - old[:2], axis=1)
        assert 0.1 < moved.max() < 10  # a few units, as the offsets
    keys, moves = snap_keys(before)
    assert {m.curve for m in moves} == {"nose"}
    assert np.array_equal(keys["head"], np.array([k.cvs for k in before.curves["head"].keys]))


def test_snapping_twice_moves_nothing(scene_file: Path, tmp_path: Path) -> None:
    once, twice = tmp_path / "once.yaml", tmp_path / "twice.yaml"
    assert snap(str(scene_file), "-o", str(once))[0] == 0
    code, output = snap(str(once), "-o", str(twice))
    assert code == 0
    assert "nothing moved" in output
    assert twice.read_bytes() == once.read_bytes()
    assert snap_keys(read_scene(once).scene)[1] == []


def test_snap_refuses_to_overwrite_the_input(scene_file: Path) -> None:
    before = scene_file.read_bytes()
    for target in (str(scene_file), str(scene_file.parent / "." / scene_file.name)):
        code, output = snap(str(scene_file), "-o", target)
        assert code == 2
        assert "is the input; use --in-place to overwrite it" in output
    assert scene_file.read_bytes() == before
    code, output = snap(str(scene_file))
    assert code == 2
    assert "give -o FIXED.yaml (or --in-place to overwrite SCENE)" in output


def test_snap_refuses_an_existing_output_without_force(scene_file: Path, tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    fixed.write_text("keep me\n")
    code, output = snap(str(scene_file), "-o", str(fixed))
    assert code == 2
    assert "exists; use --force to overwrite it" in output
    assert fixed.read_text() == "keep me\n"
    code, _ = snap(str(scene_file), "-o", str(fixed), "--force")
    assert code == 0
    assert read_scene(fixed).scene.constraints


def test_snap_in_place(scene_file: Path, tmp_path: Path) -> None:
    fixed = tmp_path / "fixed.yaml"
    assert snap(str(scene_file), "-o", str(fixed))[0] == 0
    code, output = snap(str(scene_file), "--in-place", "-o", str(fixed))
    assert code == 2 and "give -o or --in-place, not both" in output
    assert snap(str(scene_file), "--in-place")[0] == 0
    assert scene_file.read_bytes() == fixed.read_bytes()


def test_snap_of_an_invalid_scene_writes_nothing(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(scene_text().replace("at: 1.5", "at: 9.5"))
    fixed = tmp_path / "fixed.yaml"
    code, output = snap(str(bad), "-o", str(fixed))
    assert code == 2
    assert "constraints[0].b.at: parameter 9.5 is outside the curve's range [0, 4]" in output
    assert not fixed.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]
