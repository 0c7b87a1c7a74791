"""The documentation: the README is a short user's page whose minimal scene runs, every
relative link in README.md and docs/ points at a file, and nothing points outside the
repository.
"""

from __future__ import annotations

import re
from pathlib import Path
from urllib.parse import unquote

import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").glob("*.md"))
MARKER = "<!-- minimal-scene -->"
# Written split, so that this file does not match its own patterns.
OUTSIDE = ("../" + "shared", "THEORY" + ".md", "shared" + "/seed")
CHECKED = ("inbetween_cli", "tests", "samples", "tools", "schemas", "docs", "bench")
TEXT = {".py", ".md", ".yaml", ".yml", ".json", ".txt", ".toml", ".cfg"}


def minimal_scene() -> str:
    """The first ```yaml block after the minimal-scene marker in the README."""
    text = README.read_text(encoding="utf-8")
    assert MARKER in text, f"README.md has no {MARKER} marker before its minimal scene"
    found = re.search(r"```yaml\n(.*?)```", text[text.index(MARKER) :], re.S)
    assert found, "no ```yaml block after the minimal-scene marker"
    return found.group(1)


def test_readme_is_short() -> None:
    lines = README.read_text(encoding="utf-8").count("\n")
    assert lines < 250, f"README.md has {lines} lines; keep it under 250 and move reference to docs/"


def test_readme_minimal_scene_validates_and_renders(tmp_path: Path) -> None:
    scene = tmp_path / "scene.yaml"
    scene.write_text(minimal_scene(), encoding="utf-8")
    assert "..." not in scene.read_text(encoding="utf-8")
    runner = CliRunner()
    checked = runner.invoke(main, ["validate", str(scene)])
    assert checked.exit_code == 0, checked.output
    out = tmp_path / "out"
    rendered = runner.invoke(main, [str(scene), "-o", str(out), "--jobs", "1", "--quiet"])
    assert rendered.exit_code == 0, rendered.output
    assert (out / "frame_0000.svg").is_file()
    assert (out / "frame_0000.png").is_file()
    assert (out / "report.json").is_file()
    assert (out / "report.md").is_file()


def _repository_files() -> list[Path]:
    files = [README, ROOT / "Makefile", ROOT / "pyproject.toml"]
    for folder in CHECKED:
        files += [p for p in sorted((ROOT / folder).rglob("*")) if p.is_file() and p.suffix in TEXT]
    return [p for p in files if p.is_file() and "__pycache__" not in p.parts]


def test_nothing_points_outside_the_repository() -> None:
    offenders = []
    for path in _repository_files():
        text = path.read_text(encoding="utf-8", errors="replace")
        for pattern in OUTSIDE:
            if pattern in text:
                offenders.append(f"{path.relative_to(ROOT)}: {pattern}")
    assert not offenders, "files refer outside the repository:\n" + "\n".join(offenders)


def test_docs_point_nowhere_outside_the_repository() -> None:
    """The part of the check above that holds today: README and docs/ are clean."""
    for path in [README, *DOCS]:
        text = path.read_text(encoding="utf-8")
        for pattern in OUTSIDE:
            assert pattern not in text, f"{path.relative_to(ROOT)} mentions {pattern}"


LINK = re.compile(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


@pytest.mark.parametrize("page", [README, *DOCS], ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_point_at_files(page: Path) -> None:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    broken = []
    for target in LINK.findall(text):
        if re.match(r"[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue  # absolute URLs and anchors within the page
        path = unquote(target.split("#", 1)[0])
        if not (page.parent / path).exists():
            broken.append(target)
    assert not broken, f"{page.relative_to(ROOT)}: links to missing files: {broken}"


def test_docs_exist() -> None:
    names = {p.name for p in DOCS}
    for name in ("scene-format.md", "constraints.md", "report.md", "cli.md", "performance.md", "theory.md"):
        assert name in names
    for image in ("mickey-sheet.png", "mickey-b1-sheet.png"):  # make docs-images
        assert (ROOT / "docs" / "images" / image).is_file()
