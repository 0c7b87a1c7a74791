"""The folder lock under a real race: 16 renders started at once into one folder.

The drivers are real processes running the command line. They all wait for one
signal before starting, so the lock is contested; the render that takes it then
waits, before its first frame, until every other has exited, so "exactly one
writes" does not depend on how fast anything runs.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from inbetween_cli.cli import main
from inbetween_cli.errors import RenderError
from inbetween_cli.outfolder import LOCK, MANIFEST, FolderLock
from tests.conftest import ONE_ARC

TINY = ONE_ARC

DRIVER = """\
import os, sys, time
from inbetween_cli import pipeline
from inbetween_cli.cli import main
from inbetween_cli.errors import RenderError
scene, out, sync = sys.argv[1:4]
blocks = pipeline._render_block

def held_back(*args, **kwargs):  # the lock is taken: wait until the others are done
    while not os.path.exists(os.path.join(sync, "release")):
        time.sleep(0.01)
    return blocks(*args, **kwargs)

pipeline._render_block = held_back
open(os.path.join(sync, f"ready-{os.getpid()}"), "w").close()
while not os.path.exists(os.path.join(sync, "go")):
    time.sleep(0.002)
main([scene, "-o", out, "--jobs", "1", "-q", "--samples", "0"], prog_name="inbetween")
"""

RENDERS = 16


def _wait(condition, what: str, timeout: float = 240.0) -> None:  # type: ignore[no-untyped-def]
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.02)


def test_sixteen_renders_at_once_one_writes_the_others_name_it(tmp_path: Path) -> None:
    scene = tmp_path / "tiny.yaml"
    scene.write_text(TINY, encoding="utf-8")
    out, sync = tmp_path / "out", tmp_path / "sync"
    sync.mkdir()
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", DRIVER, str(scene), str(out), str(sync)],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        for _ in range(RENDERS)
    ]
    try:
        _wait(lambda: len(list(sync.glob("ready-*"))) == RENDERS, "the drivers to start")
        (sync / "go").touch()
        _wait(lambda: sum(p.poll() is not None for p in procs) >= RENDERS - 1, "the refused renders")
        running = [p for p in procs if p.poll() is None]
        assert len(running) == 1, [p.returncode for p in procs]
        winner = running[0]
        assert json.loads((out / LOCK).read_text(encoding="utf-8"))["pid"] == winner.pid
        assert not list(out.glob("frame_*")), "a refused render wrote a frame"
        message = (
            f"error: {out}: another render is writing here (pid {winner.pid} on {socket.gethostname()}); "
            "wait for it to finish"
        )
        for p in procs:
            if p is winner:
                continue
            _, err = p.communicate()
            assert p.returncode == 2, err
            assert err.splitlines() == [message]
        (sync / "release").touch()
        _, err = winner.communicate(timeout=240)
        assert winner.returncode == 0, err
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.wait()

    assert not (out / LOCK).exists()
    fresh = tmp_path / "fresh"
    result = CliRunner().invoke(main, [str(scene), "-o", str(fresh), "--jobs", "1", "-q", "--samples", "0"])
    assert result.exit_code == 0, result.output
    ours = {p.name: p.read_bytes() for p in sorted(out.iterdir())}
    theirs = {p.name: p.read_bytes() for p in sorted(fresh.iterdir())}
    assert ours.keys() == theirs.keys() and len([n for n in ours if n.startswith("frame_")]) == 20
    assert [n for n in ours if ours[n] != theirs[n]] == []  # complete, and the manifest too
    manifest = json.loads(ours[MANIFEST])
    assert all(entry["sha256"] is not None for entry in manifest["files"].values())


def test_the_lock_is_taken_again_after_release_and_refused_while_held(tmp_path: Path) -> None:
    first = FolderLock(str(tmp_path))
    with first:
        assert first.held
        second = FolderLock(str(tmp_path))
        with pytest.raises(RenderError, match=f"another render is writing here \\(pid {os.getpid()} on "):
            second.acquire()
        assert not second.held
    assert not first.held and not (tmp_path / LOCK).exists()
    with FolderLock(str(tmp_path)) as again:
        assert again.held
