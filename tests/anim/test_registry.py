"""The animation writers' registry, and that importing it loads nothing heavy."""

from __future__ import annotations

import subprocess
import sys

from inbetween_cli.anim import FILE_NAMES, WRITERS


def test_every_format_has_a_file_and_a_writer():
    assert set(WRITERS) == set(FILE_NAMES) == {"gif", "apng", "mp4", "lottie"}
    assert FILE_NAMES == {
        "gif": "animation.gif",
        "apng": "animation.apng",
        "mp4": "animation.mp4",
        "lottie": "animation.json",
    }
    assert {fmt for fmt, w in WRITERS.items() if not w.wants_raster} == {"lottie"}


def test_import_loads_no_image_or_video_library():
    code = "import sys, inbetween_cli.anim; print(sorted(m for m in ('PIL', 'imageio_ffmpeg', 'aggdraw') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"
