"""Writing output files: atomically (temporary name in the same folder, then rename).

A killed render leaves only complete files. Errors become :class:`RenderError`
with the file and the reason.
"""

from __future__ import annotations

import errno
import os
import tempfile

from .errors import RenderError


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


def _mode(path: str) -> int:
    """An existing file's permissions, else the default for new files (0666 less umask)."""
    try:
        return os.stat(path).st_mode & 0o7777
    except OSError:
        mask = os.umask(0o022)
        os.umask(mask)
        return 0o666 & ~mask


def write_atomic(path: str, data: bytes) -> None:
    """Write ``data`` to ``path`` so that ``path`` is either absent, old or complete."""
    folder = os.path.dirname(path) or "."
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=".inbetween-", suffix=".tmp", dir=folder)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, _mode(path))  # mkstemp makes 0600; give the mode open() would
        os.replace(tmp, path)
        tmp = None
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
