"""The docs' transcripts of ``inbetween validate samples/...`` are what the command prints.

Every ```` ``` ```` block of README.md and docs/*.md is read for lines ``$ inbetween validate
samples/...``; the lines under each (up to the next ``$`` line or the end of the block) must
be the command's output, line for line. A line of ``...`` ends the comparison there (the
transcript shows the start). Round-off figures (below 1e-9, which differ in their last digits
between machines) are compared as such, not digit by digit.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from tests.conftest import invoke

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
COMMAND = re.compile(r"^\$ inbetween (validate samples/\S+(?: --?[a-z-]+)*)$")
#: A figure of round-off: 1.17e-13, 8.8e-16 (what a guaranteed part measures).
DUST = re.compile(r"\b\d(?:\.\d+)?e-(?:1\d|[2-9]\d)\b")


def transcripts() -> list[tuple[str, str, list[str]]]:
    """``(page, command, shown lines)`` of every transcript in the docs."""
    found = []
    for page in PAGES:
        blocks = page.read_text(encoding="utf-8").split("```")[1::2]
        for block in blocks:
            lines = block.split("\n")
            for i, line in enumerate(lines):
                m = COMMAND.match(line)
                if not m:
                    continue
                shown = []
                for rest in lines[i + 1 :]:
                    if rest.startswith("$ "):
                        break
                    shown.append(rest)
                while shown and not shown[-1].strip():
                    shown.pop()
                found.append((page.name, m[1], shown))
    return found


def normal(line: str) -> str:
    return DUST.sub("<round-off>", line.rstrip())


FOUND = transcripts()


def test_the_docs_have_transcripts() -> None:
    assert len(FOUND) >= 3, FOUND


@pytest.mark.parametrize(("page", "command", "shown"), FOUND, ids=[f"{p}: {c}" for p, c, _ in FOUND])
def test_transcript_is_what_the_command_prints(
    page: str, command: str, shown: list[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(ROOT)
    printed = invoke(*shlex.split(command)).stdout.rstrip("\n").split("\n")
    cut = [i for i, line in enumerate(shown) if line.strip() == "..."]
    if cut:
        shown = shown[: cut[0]]
        printed = printed[: len(shown)]
    assert [normal(x) for x in shown] == [normal(x) for x in printed]
