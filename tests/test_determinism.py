"""Output bytes are a function of the scene only: fresh processes, hash seeds and --jobs.

Each render runs in its own interpreter (address layout, hash seed and heap differ
from run to run), as a user's renders do; every file written (SVG, PNG, report) must
have the same SHA-256 in all of them. With ISA-L as the PNG deflate, frames of
``samples/gallery.yaml`` came out with different deflate streams for identical
pixels in some processes (issue 8, item 1).
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "samples" / "gallery.yaml"  # eleven curves of every kind, 960×540
SEEDS = range(1, 9)
#: Processes started at once (the machine may have two cores only).
AT_ONCE = 4


def _digests(folder: Path) -> dict[str, str]:
    return {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()
    }


def test_every_file_is_the_same_in_fresh_processes(tmp_path: Path) -> None:
    runs: list[tuple[int, int, Path]] = [(seed, 1 + seed % 2, tmp_path / f"seed{seed}") for seed in SEEDS]
    for start in range(0, len(runs), AT_ONCE):
        procs = []
        for seed, jobs, out in runs[start : start + AT_ONCE]:
            env = {**os.environ, "PYTHONHASHSEED": str(seed)}
            args = [sys.executable, "-m", "inbetween_cli", "render", str(SCENE), "-o", str(out)]
            args += ["--frames", "0:3", "--format", "svg,png", "--jobs", str(jobs), "-q"]
            procs.append(subprocess.Popen(args, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE))
        for proc in procs:
            stdout, stderr = proc.communicate(timeout=120)
            assert proc.returncode in (0, 1), stderr.decode()
    first = _digests(runs[0][2])
    assert sum(name.endswith(".png") for name in first) == 4
    assert sum(name.endswith(".svg") for name in first) == 4
    for seed, jobs, out in runs[1:]:
        assert _digests(out) == first, f"PYTHONHASHSEED={seed} --jobs {jobs} differs from the first run"
