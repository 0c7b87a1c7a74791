"""Writing one file atomically and durably: a temporary in the same folder, fsync, rename.

:func:`write_atomic` writes the bytes to ``.inbetween-XXXXXXXX.tmp`` beside the target,
flushes them to the disk (``fsync``), renames the temporary over the target and flushes
the folder (:func:`sync_folder`), so that after a crash or a power loss the target is
absent, old or complete, never partial, and once the call returns it stays. A caller
writing many files into one folder (the frames of a block) may flush the folder once
after them instead. Errors become :class:`~inbetween_cli.errors.RenderError` naming the
file and the reason.

:class:`Batch` writes a batch of files that way on a background thread, so the caller
makes the next file (draws and encodes the next frame) while the disk flushes the last.

``INBETWEEN_NO_FSYNC=1`` in the environment skips both flushes (the writes stay atomic
for a crash of the process, not for a power loss): for scratch output on a slow disk,
where an ``fsync`` can cost more than drawing the frame.

A new file gets the permissions ``open()`` would give it: the temporary is created
with mode ``0666`` and the kernel applies the process's umask (and any default ACL),
so the umask is never read or changed. A file that is replaced keeps its mode.
"""

from __future__ import annotations

import errno
import hashlib
import os
import secrets
import threading
from collections import deque
from typing import TYPE_CHECKING

from ..errors import RenderError

if TYPE_CHECKING:
    from concurrent.futures import Future, ThreadPoolExecutor

#: Temporaries are named ``.inbetween-XXXXXXXX.tmp``: never like a frame, and ignored.
TMP_PREFIX, TMP_SUFFIX = ".inbetween-", ".tmp"
_FLAGS = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0) | getattr(os, "O_CLOEXEC", 0)


def describe(err: OSError, path: str) -> str:
    """One-line description of an OS error while writing ``path``."""
    reasons = {
        errno.ENOSPC: "no space left on device",
        errno.EACCES: "permission denied",
        errno.EPERM: "permission denied",
        errno.EROFS: "read-only file system",
        errno.EDQUOT: "disk quota exceeded",
    }
    reason = reasons.get(err.errno or 0, err.strerror or str(err))
    return f"{path}: cannot write: {reason}"


def _create_temporary(folder: str) -> tuple[int, str]:
    """A new, empty, uniquely named temporary in ``folder`` (mode 0666 less the umask)."""
    for _ in range(100):
        path = os.path.join(folder, f"{TMP_PREFIX}{secrets.token_hex(4)}{TMP_SUFFIX}")
        try:
            return os.open(path, _FLAGS, 0o666), path
        except FileExistsError:
            continue
    raise OSError(errno.EEXIST, "no unused temporary name", folder)


def durable() -> bool:
    """Whether writes are flushed to the disk (unless ``INBETWEEN_NO_FSYNC=1``)."""
    return os.environ.get("INBETWEEN_NO_FSYNC", "") in ("", "0")


def sync_folder(folder: str) -> None:
    """Flush ``folder``'s entries (a rename into it) to the disk, where the system can.

    POSIX only: Windows cannot open a folder as a file, and its renames are journaled.
    File systems that refuse to sync a folder (some network ones) are left as they are.
    """
    if os.name != "posix" or not durable():
        return
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def write_atomic(path: str, data: bytes, *, sync: bool = True) -> None:
    """Write ``data`` to ``path`` so that ``path`` is absent, old or complete, even after a crash.

    ``sync=False`` leaves the folder's flush to the caller (:func:`sync_folder` once
    after a batch of files); the file's own bytes are flushed before the rename anyway.
    """
    folder = os.path.dirname(path) or "."
    tmp = None
    try:
        try:
            mode = os.stat(path).st_mode & 0o7777
        except OSError:
            mode = None  # a new file: the mode the temporary was created with
        fd, tmp = _create_temporary(folder)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            if durable():
                fh.flush()
                os.fsync(fh.fileno())
        if mode is not None:
            os.chmod(tmp, mode)
        os.replace(tmp, path)
        tmp = None
        if sync:
            sync_folder(folder)
    except OSError as err:
        raise RenderError(describe(err, path)) from None
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass


#: Files a :class:`Batch` holds at most while they wait for the disk.
DEPTH = 4
#: Background threads of a :class:`Batch` (0: write in the caller's thread, as before it).
THREADS = 1


class Batch:
    """Files written like :func:`write_atomic`, one after another, on a background thread.

    Use as a context manager around a batch of files (the frames of a block). Each
    :meth:`write` hands the bytes to a background thread, which writes the
    temporary, flushes it to the disk, renames it over the target and takes its
    SHA-256, in the order given, while the caller makes the next file: the flush,
    disk time, overlaps the drawing and encoding of the next frame. At most ``depth``
    files wait, so memory stays bounded and a disk slower than the caller slows the
    caller down instead of piling up files. Leaving the block waits for every write,
    flushes each folder the files went to once (:func:`sync_folder`), and raises the
    first write's error (:class:`~inbetween_cli.errors.RenderError`), if any.

    :attr:`done` lists ``(path, sha256)`` of the files complete, in the order given,
    once the block is left: their bytes and their renames are then on the disk. It is
    a prefix of the files given: after a write fails, the ones after it are not
    written. When the caller's code raises (an interrupt, an error making a file),
    the writes not started are dropped, the one under way finishes, and the folders
    of the files done are flushed before the exception goes on: no write outlives
    the block (the folder's lock is still held), and the files done are whole and
    durable.

    Parameters
    ----------
    depth : int
        Files waiting at most (written or being written).
    threads : int, optional
        Background threads (default :data:`THREADS`); 0 writes each file in
        :meth:`write` itself, flushes on the caller's time (for comparison).
    """

    def __init__(self, depth: int = DEPTH, threads: int | None = None) -> None:
        self.depth = max(1, depth)
        self.threads = THREADS if threads is None else max(0, threads)
        self.done: list[tuple[str, str]] = []
        self._pending: deque[Future[tuple[str, str] | None]] = deque()
        self._failed = threading.Event()
        self._pool: ThreadPoolExecutor | None = None
        self._open = False

    def __enter__(self) -> Batch:
        self.done, self._pending = [], deque()
        self._failed.clear()
        if self.threads:
            from concurrent.futures import ThreadPoolExecutor  # only renders need it

            self._pool = ThreadPoolExecutor(max_workers=self.threads, thread_name_prefix="inbetween-write")
        self._open = True
        return self

    def _write(self, path: str, data: bytes) -> tuple[str, str] | None:
        """One file (on the background thread), unless one before it failed."""
        if self._failed.is_set():
            return None
        try:
            write_atomic(path, data, sync=False)
        except BaseException:
            self._failed.set()
            raise
        return path, hashlib.sha256(data).hexdigest()

    def _collect(self, wait: bool) -> None:
        """Move the finished writes at the head of the queue to :attr:`done` (all, with ``wait``)."""
        while self._pending and (wait or self._pending[0].done()):
            made = self._pending.popleft().result()  # a write's error is raised here
            if made is not None:
                self.done.append(made)

    def write(self, path: str, data: bytes) -> None:
        """Queue ``data`` for ``path``; wait while ``depth`` files are waiting already.

        Raises
        ------
        RenderError
            This write (without threads) or an earlier one failed (disk full, no permission).
        """
        if not self._open:
            raise RuntimeError("Batch.write outside its with block")
        if self._pool is None:
            made = self._write(path, data)
            if made is not None:
                self.done.append(made)
            return
        self._collect(wait=False)
        while len(self._pending) >= self.depth:
            made = self._pending.popleft().result()
            if made is not None:
                self.done.append(made)
        self._pending.append(self._pool.submit(self._write, path, data))

    def __exit__(self, kind: type[BaseException] | None, *exc: object) -> None:
        pool, self._pool, self._open = self._pool, None, False
        try:
            if kind is None:
                self._collect(wait=True)
        finally:
            self._failed.set()  # the writes not started are skipped (after an error or an interrupt)
            if pool is not None:
                pool.shutdown(wait=True, cancel_futures=True)
            for future in self._pending:  # after an error: keep what finished, raise nothing new
                if future.done() and not future.cancelled() and future.exception() is None:
                    made = future.result()
                    if made is not None:
                        self.done.append(made)
            self._pending.clear()
            for folder in dict.fromkeys(os.path.dirname(p) or "." for p, _ in self.done):
                sync_folder(folder)


def ensure_dir(path: str) -> None:
    """Create the output folder (and parents) if needed."""
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as err:
        raise RenderError(describe(err, path)) from None
    if not os.path.isdir(path):
        raise RenderError(f"{path}: not a folder")
