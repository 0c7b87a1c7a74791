"""The output folder's lock: one render writes into a folder at a time.

The lock is the operating system's, held on ``DIR/.inbetween.lock``: ``fcntl.flock``
on POSIX, ``msvcrt.locking`` on Windows. The kernel knows the holder, so two renders
can never both hold it, and it is released when its process ends, however it ends
(a lock file left by a killed render is free again and is simply taken). The file
itself only records ``{"pid": ..., "host": ...}`` of the holder, for the message of
the render that is refused.

On POSIX the holder removes the file when it releases the lock (while still holding
it); a render that locked a file which is no longer the one at that path (it was
removed meanwhile) lets it go and tries again, so removal never lets two renders in.
Worker processes forked from the holder close their copy of the lock at once, so
the lock is the holder's alone.
"""

from __future__ import annotations

import json
import os
import socket
import sys
import time
from typing import Any

from ..errors import RenderError
from .atomic import describe

LOCK = ".inbetween.lock"
#: Seconds a refused render waits for the holder to record its pid (it records it
#: right after taking the lock).
HOLDER_WAIT = 2.0

if sys.platform == "win32":  # pragma: no cover - exercised on Windows only
    import msvcrt

    #: Windows locks are on byte ranges and forbid reading them: lock one byte far
    #: beyond the recorded pid and host.
    _WIN_OFFSET = 1 << 30

    def _try_lock(fd: int) -> bool:
        os.lseek(fd, _WIN_OFFSET, os.SEEK_SET)
        try:
            msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        except OSError:
            return False
        return True

    def _unlock(fd: int) -> None:
        os.lseek(fd, _WIN_OFFSET, os.SEEK_SET)
        msvcrt.locking(fd, msvcrt.LK_UNLCK, 1)

else:
    import fcntl

    def _try_lock(fd: int) -> bool:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except (BlockingIOError, PermissionError):
            return False
        return True

    def _unlock(fd: int) -> None:
        fcntl.flock(fd, fcntl.LOCK_UN)


#: Descriptors of the locks this process holds (closed in forked children).
_HELD: set[int] = set()


def _close_in_child() -> None:
    for fd in _HELD:
        try:
            os.close(fd)
        except OSError:
            pass
    _HELD.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_close_in_child)


def _alive(pid: int) -> bool:
    """Whether process ``pid`` of this host lives (POSIX; elsewhere assumed)."""
    if os.name != "posix":  # os.kill(pid, 0) would terminate it on Windows
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def _read_holder(path: str) -> dict[str, Any] | None:
    """The pid and host recorded in the lock file, when complete and plausible."""
    try:
        with open(path, encoding="utf-8") as fh:
            holder = json.load(fh)
        pid, host = int(holder["pid"]), str(holder["host"])
    except (OSError, ValueError, KeyError, TypeError):
        return None  # not written yet, or being written
    if host == socket.gethostname() and not _alive(pid):
        return None  # left by a process that is gone: the new holder has not written yet
    return {"pid": pid, "host": host}


class FolderLock:
    """The lock of one output folder (use as a context manager).

    Parameters
    ----------
    folder : str
        An existing folder.

    Raises
    ------
    RenderError
        On entry, when another process holds the lock (the message names its pid and
        host), or when the lock file cannot be made.
    """

    def __init__(self, folder: str) -> None:
        self.folder = folder
        self.path = os.path.join(folder, LOCK)
        self._fd: int | None = None

    def __enter__(self) -> FolderLock:
        self.acquire()
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    @property
    def held(self) -> bool:
        """Whether this object holds the lock now."""
        return self._fd is not None

    def acquire(self) -> None:
        """Take the lock, or raise :class:`RenderError` naming the render that holds it."""
        if self._fd is not None:
            return
        deadline = time.monotonic() + HOLDER_WAIT
        while True:
            fd = self._open()
            if _try_lock(fd):
                if self._is_current(fd):
                    self._record(fd)
                    self._fd = fd
                    _HELD.add(fd)
                    return
                os.close(fd)  # removed by a holder that finished: try the new file
                continue
            holder = _read_holder(self.path)
            os.close(fd)
            if holder is not None or time.monotonic() > deadline:
                raise RenderError(self._refusal(holder))
            time.sleep(0.01)

    def release(self) -> None:
        """Let the lock go (and, on POSIX, remove its file first)."""
        fd, self._fd = self._fd, None
        if fd is None:
            return
        _HELD.discard(fd)
        try:
            if os.name == "posix":  # removed while held: see the module docstring
                try:
                    os.unlink(self.path)
                except OSError:
                    pass
            _unlock(fd)
        finally:
            os.close(fd)
        if os.name != "posix":  # pragma: no cover - Windows cannot remove an open file
            try:
                os.unlink(self.path)
            except OSError:
                pass  # another render has it open: it is theirs now

    # --- pieces -------------------------------------------------------------------------

    def _open(self) -> int:
        flags = os.O_RDWR | os.O_CREAT | getattr(os, "O_BINARY", 0) | getattr(os, "O_CLOEXEC", 0)
        try:
            return os.open(self.path, flags, 0o666)
        except OSError as err:
            raise RenderError(describe(err, self.path)) from None

    def _is_current(self, fd: int) -> bool:
        """Whether the locked file is still the one at the lock's path."""
        if os.name != "posix":  # pragma: no cover - never removed while open there
            return True
        try:
            return os.path.samestat(os.fstat(fd), os.stat(self.path))
        except OSError:
            return False

    def _record(self, fd: int) -> None:
        me = json.dumps({"pid": os.getpid(), "host": socket.gethostname()}).encode()
        try:
            os.ftruncate(fd, 0)
            os.lseek(fd, 0, os.SEEK_SET)
            os.write(fd, me)
        except OSError as err:
            _unlock(fd)
            os.close(fd)
            raise RenderError(describe(err, self.path)) from None

    def _refusal(self, holder: dict[str, Any] | None) -> str:
        who = f"pid {holder['pid']} on {holder['host']}" if holder else "its pid is not recorded"
        return f"{self.folder}: another render is writing here ({who}); wait for it to finish"
