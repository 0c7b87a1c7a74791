from __future__ import annotations

from pathlib import Path

import pytest
from drawing_helpers import svg_text

from inbetween_cli.drawing import Drawings, read_drawings


@pytest.fixture
def write(tmp_path: Path):
    def _write(body: str, root: str = 'width="100" height="100"', name: str = "drawing.svg") -> Path:
        path = tmp_path / name
        path.write_text(svg_text(body, root), encoding="utf-8")
        return path

    return _write


@pytest.fixture
def read(write):
    def _read(body: str, root: str = 'width="100" height="100"', **kw) -> Drawings:
        return read_drawings([write(body, root)], **kw)

    return _read
