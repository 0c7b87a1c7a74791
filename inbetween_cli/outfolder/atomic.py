"""Writing one file atomically and durably: a temporary in the same folder, fsync, rename.

:func:`write_atomic` writes the bytes to ``.inbetween-XXXXXXXX.tmp`` beside the target,
flushes them to the disk (``fsync``), renames the temporary over the target and flushes
the folder (:func:`sync_folder`), so that after a crash or a power loss the target is
absent, old or complete, never partial, and once the call returns it stays. A caller
writing many files into one folder (the frames of a block) may flush the folder once
after them instead. Errors become :class:`~inbetween_cli.errors.RenderError` naming the
file and the reason.

``INBETWEEN_NO_FSYNC=1`` in the environment skips both flushes (the writes stay atomic
for a crash of the process, not for a power loss): for scratch output on a slow disk,
where an ``fsync`` can cost more than drawing the frame.

A new file gets the permissions ``open()`` would give it: the temporary is created
with mode ``0666`` and the kernel applies the process's umask (and any default ACL),
so the umask is never read or changed. A file that is replaced keeps its mode.
"""

from __future__ import annotations

import errno
import os
import secrets

from ..errors import RenderError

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


def ensure_dir(path: str) -> None:
    """Create the output folder (and parents) if needed."""
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as err:
        raise RenderError(describe(err, path)) from None
    if not os.path.isdir(path):
        raise RenderError(f"{path}: not a folder")
