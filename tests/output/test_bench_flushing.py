"""``make bench``'s fsync row (``bench.__main__.flushing``) runs the three ways and puts everything back.

No time is asserted: only that each way wrote through its own path and that the
benchmark leaves the writer as rendering uses it (background thread, fsync as set).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # the bench package lives beside tests/

from bench.__main__ import Case, file_system, flushing  # noqa: E402
from inbetween_cli import pipeline  # noqa: E402
from inbetween_cli.outfolder import atomic  # noqa: E402


def test_flushing_measures_three_ways_and_restores_the_writer(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("INBETWEEN_NO_FSYNC", "1")  # as the test suite runs; the row turns it off and back
    scene = Case("tiny", 5, 160, 120, 4).scene()
    times = flushing(scene, ("svg",), 1)
    assert list(times) == ["background", "critical path", "none"]
    assert all(wall > 0 and 0 < writing <= wall for wall, writing in times.values())
    assert pipeline.Batch is atomic.Batch and atomic.THREADS == 1
    assert os.environ["INBETWEEN_NO_FSYNC"] == "1"


def test_file_system_names_the_mount(tmp_path: Path) -> None:
    assert isinstance(file_system(str(tmp_path)), str) and file_system(str(tmp_path))
