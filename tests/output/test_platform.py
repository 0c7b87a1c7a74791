"""Platform-specific calls are safe on the other platforms (the platform is faked here).

* ``malloc_trim`` is looked up only where glibc can have it; ``ctypes.CDLL(None)``
  raising ``TypeError`` (Windows), ``OSError`` or a C library without the function
  (macOS, musl) means "nothing to trim", never a crash.
* Worker processes fork only on Linux before Python 3.14; elsewhere ``forkserver`` or
  ``spawn``, and workers started by ``spawn`` write the bytes one process writes.
* The folder lock imports without ``fcntl`` (Windows' ``msvcrt`` instead), and forked
  children do not keep it.
"""

from __future__ import annotations

import ctypes
import importlib.util
import json
import os
import sys
import types
from pathlib import Path
from typing import Any

import pytest

from bench.stress import stress_scene
from inbetween_cli import pipeline
from inbetween_cli.errors import RenderError
from inbetween_cli.outfolder import lock as lock_module
from inbetween_cli.scene.model import Scene


@pytest.fixture(autouse=True)
def _fresh_trimmer() -> Any:
    pipeline._TRIM.clear()
    yield
    pipeline._TRIM.clear()


def _platform(monkeypatch: pytest.MonkeyPatch, platform: str, version: tuple[int, int] = (3, 12)) -> None:
    fake = types.SimpleNamespace(platform=platform, version_info=version)
    monkeypatch.setattr(pipeline, "sys", fake)


@pytest.mark.parametrize("error", [TypeError, OSError, AttributeError])
def test_a_c_library_without_malloc_trim_is_no_crash(monkeypatch: pytest.MonkeyPatch, error: type) -> None:
    def cdll(name: object) -> object:
        if error is AttributeError:
            return types.SimpleNamespace()  # a C library without malloc_trim (musl)
        raise error("no C library by that name")

    monkeypatch.setattr(ctypes, "CDLL", cdll)
    _platform(monkeypatch, "linux")
    assert pipeline._trimmer() is None
    pipeline.release_memory()  # nothing to call, no error


@pytest.mark.parametrize("platform", ["win32", "darwin", "cygwin"])
def test_malloc_trim_is_not_looked_up_off_linux(monkeypatch: pytest.MonkeyPatch, platform: str) -> None:
    def cdll(name: object) -> object:
        if name is None:
            raise TypeError("LoadLibrary() argument 1 must be str, not None")  # as on Windows
        raise AssertionError(name)

    monkeypatch.setattr(ctypes, "CDLL", cdll)
    _platform(monkeypatch, platform)
    assert pipeline._trimmer() is None
    pipeline.release_memory()


@pytest.mark.parametrize(
    ("platform", "version", "methods", "expected"),
    [
        ("linux", (3, 12), ["fork", "spawn", "forkserver"], "fork"),
        ("linux", (3, 14), ["fork", "spawn", "forkserver"], "forkserver"),
        ("darwin", (3, 12), ["spawn", "fork", "forkserver"], "forkserver"),
        ("win32", (3, 12), ["spawn"], "spawn"),
    ],
)
def test_workers_fork_only_on_linux_before_3_14(
    monkeypatch: pytest.MonkeyPatch,
    platform: str,
    version: tuple[int, int],
    methods: list[str],
    expected: str,
) -> None:
    _platform(monkeypatch, platform, version)
    monkeypatch.setattr(pipeline.multiprocessing, "get_all_start_methods", lambda: methods)
    assert pipeline.start_method() == expected


@pytest.mark.parametrize("method", ["spawn", "forkserver"])
def test_workers_started_without_fork_write_the_same_bytes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, method: str
) -> None:
    if method not in pipeline.multiprocessing.get_all_start_methods():
        pytest.skip(f"no {method} here")
    scene = Scene.model_validate(stress_scene(n=4, k=7, frames=20, width=96, height=64))
    job = pipeline.plan(scene)
    checked = pipeline.check(scene, "s.json", job, samples=1)
    one, two = tmp_path / "one", tmp_path / "two"
    pipeline.render(scene, str(one), job, report=checked.report, jobs=1)
    monkeypatch.setattr(pipeline, "start_method", lambda: method)
    result = pipeline.render(scene, str(two), job, report=checked.report, jobs=2)
    assert len(result.written) == 2 * 20 + 2
    a = {p.name: p.read_bytes() for p in sorted(one.iterdir())}
    b = {p.name: p.read_bytes() for p in sorted(two.iterdir())}
    assert a.keys() == b.keys()
    assert [n for n in a if a[n] != b[n]] == []


class _FakeMsvcrt(types.ModuleType):
    """``msvcrt.locking`` over files of this process: one locker per file at a time."""

    LK_UNLCK, LK_NBLCK = 0, 2

    def __init__(self) -> None:
        super().__init__("msvcrt")
        self.locked: dict[tuple[int, int], int] = {}

    def locking(self, fd: int, mode: int, nbytes: int) -> None:
        st = os.fstat(fd)
        key = (st.st_dev, st.st_ino)
        if mode == self.LK_UNLCK:
            del self.locked[key]
        elif key in self.locked and self.locked[key] != fd:
            raise OSError(36, "Resource deadlock avoided")
        else:
            self.locked[key] = fd


def test_the_lock_works_without_fcntl(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    fake = _FakeMsvcrt()
    monkeypatch.setitem(sys.modules, "fcntl", None)  # importing it fails, as on Windows
    monkeypatch.setitem(sys.modules, "msvcrt", fake)
    monkeypatch.setattr(sys, "platform", "win32")
    spec = importlib.util.spec_from_file_location(
        "inbetween_cli.outfolder._lock_on_windows", lock_module.__file__
    )
    assert spec is not None and spec.loader is not None
    windows = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(windows)
    monkeypatch.setattr(windows, "HOLDER_WAIT", 0.0)
    held = windows.FolderLock(str(tmp_path))
    held.acquire()
    assert fake.locked and json.loads((tmp_path / lock_module.LOCK).read_text())["pid"] == os.getpid()
    with pytest.raises(RenderError, match=f"another render is writing here \\(pid {os.getpid()} on "):
        windows.FolderLock(str(tmp_path)).acquire()
    held.release()
    assert not fake.locked and not (tmp_path / lock_module.LOCK).exists()


@pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork here")
def test_a_forked_child_does_not_keep_the_lock(tmp_path: Path) -> None:
    with lock_module.FolderLock(str(tmp_path)) as held:
        fd = held._fd
        assert fd is not None
        pid = os.fork()
        if pid == 0:  # the child: its copy of the lock is closed
            try:
                os.fstat(fd)
            except OSError:
                os._exit(0)
            os._exit(1)
        _, status = os.waitpid(pid, 0)
        assert os.waitstatus_to_exitcode(status) == 0
