"""``write_atomic``: durable (the file and its folder are fsynced), modes as ``open()`` gives.

It never reads or changes the process-wide umask (another thread could create a file
with a wrong mode while it was changed): new files are created with mode 0666 and the
kernel applies the umask.
"""

from __future__ import annotations

import hashlib
import os
import stat
import threading
from pathlib import Path
from typing import Any

import pytest

from inbetween_cli.errors import RenderError
from inbetween_cli.outfolder import atomic


class _Recording:
    """``os`` as :mod:`inbetween_cli.outfolder.atomic` sees it, noting fsync and umask calls."""

    def __init__(self) -> None:
        self.synced: list[str] = []  # "file" or "folder", in order

    def __getattr__(self, name: str) -> Any:
        return getattr(os, name)

    def fsync(self, fd: int) -> None:
        kind = "folder" if stat.S_ISDIR(os.fstat(fd).st_mode) else "file"
        self.synced.append(kind)
        os.fsync(fd)

    def replace(self, src: str, dst: str) -> None:
        self.synced.append("rename")
        os.replace(src, dst)

    def umask(self, mask: int) -> int:
        raise AssertionError("write_atomic changed the umask")


@pytest.fixture
def recording(monkeypatch: pytest.MonkeyPatch) -> _Recording:
    monkeypatch.delenv("INBETWEEN_NO_FSYNC", raising=False)
    proxy = _Recording()
    monkeypatch.setattr(atomic, "os", proxy)
    return proxy


def test_the_file_is_synced_before_the_rename_and_the_folder_after(
    tmp_path: Path, recording: _Recording
) -> None:
    target = tmp_path / "frame_0000.svg"
    atomic.write_atomic(str(target), b"<svg/>")
    assert target.read_bytes() == b"<svg/>"
    expected = ["file", "rename", "folder"] if os.name == "posix" else ["file", "rename"]
    assert recording.synced == expected
    atomic.write_atomic(str(target), b"<svg></svg>")  # replacing, too
    assert recording.synced == expected * 2
    assert target.read_bytes() == b"<svg></svg>"
    assert [p.name for p in tmp_path.iterdir()] == ["frame_0000.svg"]


def test_a_folder_that_cannot_be_synced_is_not_an_error(
    tmp_path: Path, recording: _Recording, monkeypatch: pytest.MonkeyPatch
) -> None:
    def fsync(fd: int) -> None:
        if stat.S_ISDIR(os.fstat(fd).st_mode):
            raise OSError(22, "Invalid argument")  # some network file systems
        os.fsync(fd)

    monkeypatch.setattr(recording, "fsync", fsync, raising=False)
    atomic.write_atomic(str(tmp_path / "a.txt"), b"x")
    assert (tmp_path / "a.txt").read_bytes() == b"x"


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
@pytest.mark.parametrize("mask", [0o022, 0o077, 0o002])
def test_new_files_get_the_mode_open_gives_without_touching_the_umask(
    tmp_path: Path, recording: _Recording, mask: int
) -> None:
    old = os.umask(mask)
    try:
        atomic.write_atomic(str(tmp_path / "new.txt"), b"x")
        with open(tmp_path / "plain.txt", "wb"):
            pass
    finally:
        os.umask(old)
    mode = (tmp_path / "new.txt").stat().st_mode & 0o7777
    assert mode == 0o666 & ~mask == (tmp_path / "plain.txt").stat().st_mode & 0o7777


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_a_replaced_file_keeps_its_mode(tmp_path: Path, recording: _Recording) -> None:
    target = tmp_path / "report.json"
    target.write_bytes(b"old")
    target.chmod(0o640)
    atomic.write_atomic(str(target), b"new")
    assert target.read_bytes() == b"new"
    assert target.stat().st_mode & 0o7777 == 0o640


def test_a_batch_flushes_its_folder_once(tmp_path: Path, recording: _Recording) -> None:
    for i in range(3):
        atomic.write_atomic(str(tmp_path / f"frame_{i:04d}.svg"), b"<svg/>", sync=False)
    atomic.sync_folder(str(tmp_path))
    expected = ["file", "rename"] * 3 + (["folder"] if os.name == "posix" else [])
    assert recording.synced == expected


def test_a_render_flushes_every_file_and_its_folder_once_a_block(
    tmp_path: Path, recording: _Recording
) -> None:
    from inbetween_cli import pipeline
    from inbetween_cli.scene.load import read_scene

    text = (Path(__file__).resolve().parent.parent.parent / "samples" / "bouncing-ball.yaml").read_text()
    scene = read_scene("ball.yaml", text).scene
    job = pipeline.plan(scene, 0, 9, ("svg",))
    pipeline.render(scene, str(tmp_path), job)
    # ten frames and the manifest (saved with the frames pending, then complete)
    assert recording.synced.count("file") == 10 + 2
    # once for the block of frames, once for each save of the manifest
    assert recording.synced.count("folder") == (3 if os.name == "posix" else 0)


def test_no_fsync_for_scratch_output(
    tmp_path: Path, recording: _Recording, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("INBETWEEN_NO_FSYNC", "1")
    atomic.write_atomic(str(tmp_path / "a.txt"), b"x")
    assert recording.synced == ["rename"]
    assert (tmp_path / "a.txt").read_bytes() == b"x"


# --- Batch: the writes of a block on a background thread ---------------------------------


@pytest.mark.parametrize("threads", [1, 0])
def test_a_batch_writes_in_order_flushes_each_file_before_its_rename_and_the_folder_once(
    tmp_path: Path, recording: _Recording, threads: int
) -> None:
    """The same with no background thread (``threads=0``, what ``make bench`` compares with)."""
    (tmp_path / "sub").mkdir()
    paths = [str(tmp_path / f"frame_{i:04d}.svg") for i in range(5)] + [str(tmp_path / "sub" / "a.svg")]
    with atomic.Batch(depth=2, threads=threads) as batch:
        for i, path in enumerate(paths):
            batch.write(path, f"<svg>{i}</svg>".encode())
    assert [p for p, _ in batch.done] == paths
    assert [d for _, d in batch.done] == [
        hashlib.sha256(f"<svg>{i}</svg>".encode()).hexdigest() for i in range(6)
    ]
    folders = ["folder", "folder"] if os.name == "posix" else []  # the two folders, once each
    assert recording.synced == ["file", "rename"] * 6 + folders
    assert (tmp_path / "sub" / "a.svg").read_bytes() == b"<svg>5</svg>"
    assert sorted(p.name for p in tmp_path.iterdir()) == [*(f"frame_{i:04d}.svg" for i in range(5)), "sub"]


def test_the_caller_makes_the_next_file_while_the_last_one_is_flushed(
    tmp_path: Path, recording: _Recording, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The first file's fsync waits until the caller has handed over the second: no deadlock."""
    next_made = threading.Event()
    seen: list[tuple[str, bool]] = []

    def fsync(fd: int) -> None:
        if not stat.S_ISDIR(os.fstat(fd).st_mode):
            seen.append((threading.current_thread().name, next_made.wait(timeout=10)))
        os.fsync(fd)

    monkeypatch.setattr(recording, "fsync", fsync, raising=False)
    with atomic.Batch(depth=2) as batch:
        batch.write(str(tmp_path / "a.png"), b"a")
        batch.write(str(tmp_path / "b.png"), b"b")  # returns while a.png is being flushed
        next_made.set()
    assert [ok for _, ok in seen] == [True, True]
    assert all(name != threading.main_thread().name for name, _ in seen)
    assert [os.path.basename(p) for p, _ in batch.done] == ["a.png", "b.png"]


def test_a_failed_write_stops_the_batch_and_done_is_what_came_before(
    tmp_path: Path, recording: _Recording, monkeypatch: pytest.MonkeyPatch
) -> None:
    def replace(src: str, dst: str) -> None:
        if dst.endswith("c.png"):
            raise OSError(28, "No space left on device")
        recording.synced.append("rename")
        os.replace(src, dst)

    monkeypatch.setattr(recording, "replace", replace, raising=False)
    batch = atomic.Batch(depth=8)
    with pytest.raises(RenderError, match=r"c\.png: cannot write: no space left on device"):
        with batch:
            for name in "abcde":
                batch.write(str(tmp_path / f"{name}.png"), name.encode())
    assert [os.path.basename(p) for p, _ in batch.done] == ["a.png", "b.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png", "b.png"]  # no temporary, nothing after c
    assert recording.synced[-1] == ("folder" if os.name == "posix" else "rename")


def test_an_interrupt_drops_the_writes_not_started_and_keeps_the_finished_ones(
    tmp_path: Path, recording: _Recording, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Ctrl-C in the caller: the write under way finishes before the block is left, no later one starts."""
    started = threading.Event()
    batch = atomic.Batch(depth=8)

    def fsync(fd: int) -> None:
        if not stat.S_ISDIR(os.fstat(fd).st_mode) and len(recording.synced) == 2:  # the second file
            started.set()
            batch._failed.wait(timeout=10)  # until the interrupt has reached the batch
        recording.synced.append("folder" if stat.S_ISDIR(os.fstat(fd).st_mode) else "file")
        os.fsync(fd)

    monkeypatch.setattr(recording, "fsync", fsync, raising=False)
    with pytest.raises(KeyboardInterrupt):
        with batch:
            for name in "abcd":
                batch.write(str(tmp_path / f"{name}.png"), name.encode())
            assert started.wait(timeout=10)
            raise KeyboardInterrupt
    assert [os.path.basename(p) for p, _ in batch.done] == ["a.png", "b.png"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png", "b.png"]  # c and d never started
    assert recording.synced[-1] == ("folder" if os.name == "posix" else "rename")
    assert not any(t.name.startswith("inbetween-write") for t in threading.enumerate())


def test_a_render_flushes_its_frames_on_a_background_thread(
    tmp_path: Path, recording: _Recording, monkeypatch: pytest.MonkeyPatch
) -> None:
    from inbetween_cli import pipeline
    from inbetween_cli.scene.load import read_scene

    threads: list[str] = []

    def fsync(fd: int) -> None:
        if not stat.S_ISDIR(os.fstat(fd).st_mode):
            threads.append(threading.current_thread().name)
        os.fsync(fd)

    monkeypatch.setattr(recording, "fsync", fsync, raising=False)
    text = (Path(__file__).resolve().parent.parent.parent / "samples" / "bouncing-ball.yaml").read_text()
    scene = read_scene("ball.yaml", text).scene
    result = pipeline.render(scene, str(tmp_path), pipeline.plan(scene, 0, 9, ("svg",)))
    assert len(result.written) == 10
    main = threading.main_thread().name
    assert threads.count(main) == 2  # the manifest's two saves
    assert len(threads) == 12 and all(t.startswith("inbetween-write") for t in threads if t != main)
