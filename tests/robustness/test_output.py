"""The output folder under stress: SIGKILL, foreign files, locks, disk full, no permission.

* A render killed with SIGKILL partway (a real subprocess) leaves only complete, valid
  frames: every ``frame_*.svg`` parses as XML, every ``frame_*.png`` decodes. The only
  other leftovers allowed are the manifest, the stale lock and at most one temporary
  ``.inbetween-*.tmp`` per process (a write cut short before its rename); those are
  never named like a frame, and the next render ignores them. ``--resume`` takes the
  stale lock over, re-renders only what is missing, and the folder then equals a
  fresh render byte for byte.
* While a render runs, a second one into the same folder refuses with a clear
  message naming the holder; a lock file no process holds (its render died, or it
  is empty or garbled) is free, whatever pid it names.
* Files that are not the tool's (``notes.txt``, a user's ``frame_0007.svg``, a frame
  the user edited) survive renders, ``--resume`` and, when not in the way,
  ``--force``, byte for byte; a render that would overwrite one refuses (exit 2) and
  writes nothing; ``--force`` overwrites exactly the files in the way.
* ENOSPC and EACCES, simulated in :mod:`inbetween_cli.outfolder.atomic` after a few files:
  exit 2, a message naming the file and the reason, the frames written before stay,
  valid and recorded, and ``--resume`` completes the set. A real read-only folder is
  tried too, unless the tests run as root (root writes anyway).
"""

from __future__ import annotations

import errno
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
from click.testing import Result
from PIL import Image

from bench.stress import stress_scene
from inbetween_cli.outfolder import LOCK, MANIFEST, atomic
from tests.conftest import ONE_ARC, invoke

TINY = ONE_ARC


def render(scene: Path, out: Path, *more: str) -> Result:
    return invoke("render", scene, "-o", out, "--jobs", "1", "-q", *more)


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative name → bytes)."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


FRAME = re.compile(r"frame_-?\d{4,}\.(svg|png)")


def frame_files(folder: Path) -> list[Path]:
    return sorted(p for p in folder.iterdir() if FRAME.fullmatch(p.name))


def assert_valid_frame(path: Path) -> None:
    if path.suffix == ".svg":
        root = ET.parse(path).getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg", path.name
    else:
        assert path.suffix == ".png", path.name
        with Image.open(path) as image:
            assert image.format == "PNG"
            image.load()


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY, encoding="utf-8")
    return path


def _command() -> list[str]:
    script = Path(sys.executable).with_name("inbetween")
    return [str(script)] if script.exists() else [sys.executable, "-m", "inbetween_cli"]


# --- SIGKILL partway ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def stress(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("stress") / "stress.json"
    path.write_text(json.dumps(stress_scene(n=40, frames=200, width=640, height=360)), encoding="utf-8")
    return path


def _start(scene: Path, out: Path, jobs: int) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [*_command(), str(scene), "-o", str(out), "--jobs", str(jobs), "-q"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group: kill -9 reaches the workers too
    )


def _wait_for_frames(proc: subprocess.Popen[bytes], out: Path, count: int, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if out.is_dir() and sum(1 for p in out.iterdir() if p.name.startswith("frame_")) >= count:
            return
        if proc.poll() is not None:
            pytest.fail(f"the render ended before it was killed: {proc.stderr.read().decode()}")  # type: ignore[union-attr]
        time.sleep(0.005)
    proc.kill()
    pytest.fail("the render wrote no frames in time")


@pytest.mark.parametrize("jobs", [1, 2], ids=["one-process", "two-workers"])
def test_sigkill_leaves_complete_frames_and_resume_completes_them(
    stress: Path, tmp_path: Path, jobs: int
) -> None:
    out = tmp_path / "out"
    proc = _start(stress, out, jobs)
    try:
        _wait_for_frames(proc, out, 12)
        # a second render into the same folder while the first runs: refused by the lock
        # (one frame, no samples: it reaches the lock quickly)
        second = render(stress, out, "--frames", "0:0", "--samples", "0", "--format", "svg")
        assert second.exit_code == 2
        assert "another render is writing here" in second.stderr, second.stderr
        assert f"pid {proc.pid} " in second.stderr
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
        assert proc.stderr is not None
        proc.stderr.close()
    time.sleep(0.2)  # let orphaned workers (if any) notice and die

    left = sorted(p.name for p in out.iterdir())
    frames = frame_files(out)
    assert 0 < len(frames) < 402, left  # partway
    for path in frames:
        assert_valid_frame(path)
    expected = {f"frame_{i:04d}.{fmt}" for i in range(200) for fmt in ("svg", "png")}
    others = [n for n in left if n not in expected]
    # what else a SIGKILL may leave: the manifest, the dead process's lock, and
    # temporaries of writes cut short (never named like a frame)
    for name in others:
        assert name in (MANIFEST, LOCK) or (name.startswith(".inbetween-") and name.endswith(".tmp")), name
    processes = jobs + 1 if jobs > 1 else 1  # the workers, and the parent saving the manifest
    assert len([n for n in others if n.endswith(".tmp")]) <= processes
    assert LOCK in left, "the killed render's lock should still be there (stale)"
    manifest = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    assert set(manifest["files"]) <= expected | {"report.json", "report.md"}

    before = {p.name: p.read_bytes() for p in frames}
    resumed = render(stress, out, "--resume")
    assert resumed.exit_code == 0, resumed.stderr  # the stale lock is taken over
    assert not (out / LOCK).exists()
    assert {p.name for p in frame_files(out)} == expected
    for name, data in before.items():  # complete frames were kept, not redone
        assert (out / name).read_bytes() == data

    fresh = tmp_path / "fresh"
    assert render(stress, fresh).exit_code == 0
    ours = {n: b for n, b in snapshot(out).items() if not n.endswith(".tmp")}
    theirs = snapshot(fresh)
    assert ours.keys() == theirs.keys()
    assert [n for n in ours if ours[n] != theirs[n]] == []


def test_stale_lock_of_a_dead_process_is_taken_over(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (out / LOCK).write_text(json.dumps({"pid": dead.pid, "host": socket.gethostname()}), encoding="utf-8")
    result = render(tiny, out)
    assert result.exit_code == 0, result.stderr
    assert not (out / LOCK).exists()
    assert len(frame_files(out)) == 20


@pytest.mark.parametrize("content", ["", "{", '{"pid": "x"}', "[]"], ids=["empty", "half", "bad-pid", "list"])
def test_unreadable_lock_is_stale(tiny: Path, tmp_path: Path, content: str) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / LOCK).write_text(content, encoding="utf-8")
    assert render(tiny, out).exit_code == 0
    assert not (out / LOCK).exists()


_HOLD = """\
import fcntl, os, sys, time
from inbetween_cli.outfolder.lock import FolderLock
folder, how = sys.argv[1], sys.argv[2]
if how == "lock":
    FolderLock(folder).acquire()
else:  # the kernel lock taken, the pid not yet recorded
    fd = os.open(os.path.join(folder, ".inbetween.lock"), os.O_RDWR | os.O_CREAT)
    fcntl.flock(fd, fcntl.LOCK_EX)
print("locked", flush=True)
time.sleep(60)
"""


def _holder(folder: Path, how: str = "lock") -> subprocess.Popen[str]:
    """A process that holds ``folder``'s lock until killed."""
    proc = subprocess.Popen(
        [sys.executable, "-c", _HOLD, str(folder), how], stdout=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None and proc.stdout.readline() == "locked\n"
    return proc


def test_live_lock_refuses_a_second_render(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine\n", encoding="utf-8")
    holder = _holder(out)
    try:
        assert json.loads((out / LOCK).read_text(encoding="utf-8")) == {
            "pid": holder.pid,
            "host": socket.gethostname(),
        }
        before = snapshot(out)
        result = render(tiny, out)
        assert result.exit_code == 2
        assert result.stderr.splitlines() == [
            f"error: {out}: another render is writing here (pid {holder.pid} on {socket.gethostname()}); "
            "wait for it to finish"
        ]
        assert snapshot(out) == before  # nothing written, the lock left alone
        assert render(tiny, out, "--force").exit_code == 2  # --force does not break a live lock
        assert render(tiny, out, "--resume").exit_code == 2
    finally:
        holder.kill()
        holder.wait()
        assert holder.stdout is not None
        holder.stdout.close()
    assert render(tiny, out).exit_code == 0  # its process is gone: the kernel let the lock go
    assert not (out / LOCK).exists()


def test_a_lock_held_before_its_pid_is_recorded_still_refuses(tiny: Path, tmp_path: Path) -> None:
    # the old lock counted an empty lock file as stale even while its writer lived
    out = tmp_path / "out"
    out.mkdir()
    holder = _holder(out, "flock-only")
    try:
        assert (out / LOCK).read_bytes() == b""
        result = render(tiny, out)
        assert result.exit_code == 2
        assert result.stderr.splitlines() == [
            f"error: {out}: another render is writing here (its pid is not recorded); wait for it to finish"
        ]
        assert not frame_files(out)
    finally:
        holder.kill()
        holder.wait()
        assert holder.stdout is not None
        holder.stdout.close()


def test_a_lock_file_naming_a_live_process_that_holds_nothing_is_free(tiny: Path, tmp_path: Path) -> None:
    # the kernel knows the holder: a pid written in the file is only a message
    out = tmp_path / "out"
    out.mkdir()
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (out / LOCK).write_text(
            json.dumps({"pid": sleeper.pid, "host": socket.gethostname()}), encoding="utf-8"
        )
        result = render(tiny, out)
        assert result.exit_code == 0, result.stderr
        assert not (out / LOCK).exists()
        assert len(frame_files(out)) == 20
    finally:
        sleeper.kill()
        sleeper.wait()


# --- foreign files ---------------------------------------------------------------------------


def test_foreign_files_survive_everything(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    (out / "sub").mkdir(parents=True)
    mine = {
        "notes.txt": b"my notes\n",
        "sub/frame_0001.svg": b"not the tool's, in a subfolder\n",
        "frame_0001.svg.bak": b"backup\n",
        "report.txt": b"my report\n",
    }
    for name, data in mine.items():
        (out / name).write_bytes(data)

    def foreign_intact() -> None:
        for name, data in mine.items():
            assert (out / name).read_bytes() == data, name

    assert render(tiny, out, "--frames", "0:5").exit_code == 0
    foreign_intact()
    assert render(tiny, out).exit_code == 0  # a new render replaces its own files
    foreign_intact()
    assert render(tiny, out, "--resume").exit_code == 0
    foreign_intact()
    assert render(tiny, out, "--force").exit_code == 0
    foreign_intact()
    assert render(tiny, out, "--frames", "2:3").exit_code == 0  # never deletes frames 0-1, 4-9
    assert len(frame_files(out)) == 20
    foreign_intact()


def test_render_refuses_to_overwrite_a_foreign_frame_and_writes_nothing(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_bytes(b"my notes\n")
    (out / "frame_0007.svg").write_bytes(b"<svg>the user's own frame 7</svg>\n")
    before = snapshot(out)
    for extra in ([], ["--resume"]):
        result = render(tiny, out, *extra)
        assert result.exit_code == 2
        assert "would overwrite files this tool did not write" in result.stderr
        assert "frame_0007.svg" in result.stderr and "--force" in result.stderr
        assert snapshot(out) == before  # nothing written: no frame, no manifest, no lock
    # frames that do not touch frame 7 are fine
    assert render(tiny, out, "--frames", "0:3").exit_code == 0
    assert (out / "frame_0007.svg").read_bytes() == before["frame_0007.svg"]
    # --force overwrites exactly the files in the way
    assert render(tiny, out, "--force").exit_code == 0
    assert (out / "frame_0007.svg").read_bytes() != before["frame_0007.svg"]
    assert_valid_frame(out / "frame_0007.svg")
    assert (out / "notes.txt").read_bytes() == before["notes.txt"]


def test_a_frame_the_user_changed_is_not_overwritten(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert render(tiny, out).exit_code == 0
    edited = out / "frame_0003.svg"
    edited.write_bytes(edited.read_bytes().replace(b"</svg>", b"<!-- touched up --></svg>"))
    (out / "notes.txt").write_bytes(b"my notes\n")
    before = snapshot(out)
    for extra in ([], ["--resume"], ["--frames", "3:3"]):
        result = render(tiny, out, *extra)
        assert result.exit_code == 2, extra
        assert "frame_0003.svg" in result.stderr
        assert snapshot(out) == before
    assert render(tiny, out, "--frames", "4:9", "--resume").exit_code == 0  # not in the way
    assert snapshot(out)["frame_0003.svg"] == before["frame_0003.svg"]
    assert render(tiny, out, "--force").exit_code == 0
    assert (out / "frame_0003.svg").read_bytes() != before["frame_0003.svg"]
    assert (out / "notes.txt").read_bytes() == b"my notes\n"


def test_a_foreign_manifest_is_not_replaced_without_force(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / MANIFEST).write_text('{"mine": true}\n', encoding="utf-8")
    before = snapshot(out)
    result = render(tiny, out)
    assert result.exit_code == 2
    assert f"{out / MANIFEST} is not a manifest this tool wrote" in result.stderr
    assert snapshot(out) == before
    assert render(tiny, out, "--force").exit_code == 0


def test_resume_renders_only_what_is_missing_or_changed(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert render(tiny, out).exit_code == 0
    (out / "frame_0004.png").unlink()
    stamps = {p.name: p.stat().st_mtime_ns for p in frame_files(out)}
    result = invoke("render", tiny, "-o", out, "--jobs", "1", "--resume")
    assert result.exit_code == 0
    assert "wrote 3 files for 10 frames" in result.stderr  # frame 4's PNG + the reports
    assert "19 up to date" in result.stderr  # frame 4's SVG too: only missing files are written
    for p in frame_files(out):
        if p.name.startswith("frame_0004"):
            continue
        assert p.stat().st_mtime_ns == stamps[p.name], p.name
    # inputs changed: every frame again
    tiny.write_text(TINY.replace("[44, 40]", "[45, 40]"), encoding="utf-8")
    result = invoke("render", tiny, "-o", out, "--jobs", "1", "--resume")
    assert "wrote 22 files" in result.stderr


# --- disk full, no permission --------------------------------------------------------------


def _is_frame(data: bytes) -> bool:
    return data.startswith((b"\x89PNG", b"<"))  # PNG or SVG; the manifest and reports are not


class _FailingOS:
    """``os`` as :mod:`inbetween_cli.outfolder.atomic` sees it: frame writes fail after ``after`` frames.

    ``at`` is where: ``write`` (the data does not fit: ENOSPC), ``replace`` (the rename
    into place) or ``create`` (no file can be made in the folder: EACCES, EROFS).
    The manifest and the reports are still written, as a small file often still fits.
    """

    def __init__(self, error: int, after: int, at: str) -> None:
        self.error, self.after, self.at, self.frames = error, after, at, 0

    def __getattr__(self, name: str) -> Any:
        return getattr(os, name)

    def failing(self, what: str) -> bool:
        return self.at == what and self.frames >= self.after

    def fail(self, path: str) -> None:
        raise OSError(self.error, os.strerror(self.error), path)

    def fdopen(self, fd: int, mode: str) -> Any:
        handle = os.fdopen(fd, mode)
        proxy = self

        class Handle:
            def __enter__(self) -> Handle:
                return self

            def __exit__(self, *exc: object) -> None:
                handle.close()

            def write(self, data: bytes) -> int:
                if _is_frame(data) and proxy.failing("write"):
                    proxy.fail(handle.name)
                return handle.write(data)

            def flush(self) -> None:
                handle.flush()

            def fileno(self) -> int:
                return handle.fileno()

        return Handle()

    def open(self, path: str, flags: int, mode: int = 0o777) -> int:
        if os.path.basename(path).startswith(".inbetween-") and self.failing("create"):
            self.fail(os.path.dirname(path))
        return os.open(path, flags, mode)

    def replace(self, src: str, dst: str) -> None:
        is_frame = os.path.basename(dst).startswith("frame_")
        if is_frame and self.failing("replace"):
            self.fail(dst)
        os.replace(src, dst)
        self.frames += is_frame


def _failing(monkeypatch: pytest.MonkeyPatch, error: int, after: int, at: str) -> _FailingOS:
    proxy = _FailingOS(error, after, at)
    monkeypatch.setattr(atomic, "os", proxy)
    return proxy


@pytest.mark.parametrize(
    ("error", "at", "reason"),
    [
        (errno.ENOSPC, "write", "no space left on device"),
        (errno.ENOSPC, "replace", "no space left on device"),
        (errno.EACCES, "create", "permission denied"),
        (errno.EACCES, "replace", "permission denied"),
        (errno.EROFS, "replace", "read-only file system"),
    ],
    ids=["enospc-write", "enospc-rename", "eacces-create", "eacces-rename", "erofs"],
)
def test_disk_full_and_no_permission(
    tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, error: int, at: str, reason: str
) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_bytes(b"my notes\n")
    _failing(monkeypatch, error, after=5, at=at)
    result = render(tiny, out)
    assert result.exit_code == 2
    # frames 0, 1 (svg + png) and frame 2's svg were written; frame 2's png was not
    lines = result.stderr.splitlines()
    assert lines == [f"error: {out / 'frame_0002.png'}: cannot write: {reason}"], lines
    kept = frame_files(out)
    assert [p.name for p in kept] == [
        "frame_0000.png",
        "frame_0000.svg",
        "frame_0001.png",
        "frame_0001.svg",
        "frame_0002.svg",
    ]
    for path in kept:
        assert_valid_frame(path)
    assert not list(out.glob(".inbetween-*.tmp")), "a failed write leaves its temporary behind"
    assert not (out / LOCK).exists()
    assert (out / "notes.txt").read_bytes() == b"my notes\n"
    manifest = json.loads((out / MANIFEST).read_text(encoding="utf-8"))["files"]
    # recorded as finished; a folder where no file can be made keeps the manifest saved
    # before the first frame, which lists them as pending (they are re-rendered)
    recorded = at != "create"
    assert all((manifest[p.name]["sha256"] is not None) == recorded for p in kept)
    before = {p.name: p.read_bytes() for p in kept}

    monkeypatch.undo()  # space freed, permission given
    resumed = invoke("render", tiny, "-o", out, "--jobs", "1", "--resume")
    assert resumed.exit_code == 0, resumed.stderr
    # frames 0 and 1 and frame 2's SVG are complete; only the files missing are written
    assert ("wrote 17 files for 10 frames" in resumed.stderr) == recorded
    assert ("5 up to date" in resumed.stderr) == recorded
    assert len(frame_files(out)) == 20
    for name, data in before.items():
        assert (out / name).read_bytes() == data


def test_manifest_that_cannot_be_written(tiny: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    out = tmp_path / "out"
    out.mkdir()
    real = os.replace

    def replace(src: str, dst: str) -> None:
        if os.path.basename(dst) == MANIFEST:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), dst)
        real(src, dst)

    monkeypatch.setattr(atomic, "os", type("OS", (), {"__getattr__": lambda s, n: getattr(os, n)})())
    monkeypatch.setattr(atomic.os, "replace", replace, raising=False)
    result = render(tiny, out)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [f"error: {out / MANIFEST}: cannot write: no space left on device"]
    assert not list(out.glob(".inbetween-*.tmp"))
    assert not (out / LOCK).exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders; simulated above")
def test_real_read_only_folder(tiny: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert render(tiny, out, "--frames", "0:1").exit_code == 0
    before = snapshot(out)
    out.chmod(0o555)
    try:
        result = render(tiny, out)
        assert result.exit_code == 2
        assert "permission denied" in result.stderr
        assert snapshot(out) == before
    finally:
        out.chmod(0o755)


def test_output_folder_that_cannot_be_made(tiny: Path, tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_bytes(b"x")
    result = render(tiny, blocker / "out")
    assert result.exit_code == 2
    assert result.stderr.startswith(f"error: {blocker / 'out'}: cannot write: ")
