"""The pictures in docs/images/ are what ``make docs-images`` draws now: run it when this fails.

The commands are read from the Makefile's ``docs-images`` recipe, so the test and the
target cannot drift apart. The bytes depend on Pillow's and zlib's versions, as the
schemas depend on pydantic's.
"""

from __future__ import annotations

import shlex
from pathlib import Path

import pytest

from tests.conftest import invoke

ROOT = Path(__file__).resolve().parent.parent.parent


def recipe(target: str) -> list[list[str]]:
    """The commands of a Makefile target, each split into words."""
    lines = (ROOT / "Makefile").read_text(encoding="utf-8").splitlines()
    start = lines.index(next(line for line in lines if line.startswith(f"{target}:")))
    out = []
    for line in lines[start + 1 :]:
        if not line.startswith("\t"):
            break
        out.append(shlex.split(line.strip()))
    return out


COMMANDS = recipe("docs-images")


def test_the_target_draws_sheets_of_the_two_figures_and_the_repair() -> None:
    outputs = [words[words.index("-o") + 1] for words in COMMANDS]
    assert outputs == [
        "docs/images/mickey-sheet.png",
        "docs/images/mickey-b1-sheet.png",
        "docs/images/mickey-repair-before.png",
        "docs/images/mickey-repair-after.png",
    ]
    before, after = COMMANDS[2:]
    assert after == [*before[:4], "docs/images/mickey-repair-after.png", *before[5:], "--repair"]
    assert all(words[:2] == ["$(BIN)/inbetween", "sheet"] for words in COMMANDS)
    assert all("--overlay" in words for words in COMMANDS)


@pytest.mark.parametrize("words", COMMANDS, ids=lambda w: w[w.index("-o") + 1])
def test_committed_picture_is_current(
    words: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)  # the recipe's paths are relative to the repository
    args = list(words[1:])
    target = ROOT / args[args.index("-o") + 1]
    fresh = tmp_path / target.name
    args[args.index("-o") + 1] = str(fresh)
    result = invoke(*args)
    assert result.exit_code == 0, result.stderr
    assert target.is_file(), f"{target.relative_to(ROOT)} is missing: run make docs-images"
    assert fresh.read_bytes() == target.read_bytes(), (
        f"{target.relative_to(ROOT)} is stale: run make docs-images"
    )
    assert len(fresh.read_bytes()) < 60_000, "a README picture should stay small"
