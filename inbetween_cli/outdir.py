"""The output folder: a manifest of what the tool wrote, a lock, and no clobbering.

``DIR/inbetween-manifest.json`` lists every file the tool wrote there, with its
SHA-256 and a hash of the inputs it was made from (scene, options, tool version). A
render only replaces files the manifest lists with the hash they still have; any other
file it would overwrite makes it stop before writing anything, unless ``force``. It
never deletes a file. ``resume`` skips files that exist, are unchanged and were made
from the same inputs.

Entries are recorded as *pending* before their files are written and completed after,
so a render killed at any point leaves a manifest that claims every file it may have
written; files themselves are written atomically (:func:`~.output.write_atomic`).

``DIR/.inbetween.lock`` holds the pid and host of the render in progress; a second
render refuses while that process lives, and a lock left by a dead process is taken
over.
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
from dataclasses import dataclass, field
from typing import Any

from .errors import RenderError
from .output import describe, ensure_dir, write_atomic

MANIFEST = "inbetween-manifest.json"
LOCK = ".inbetween.lock"


def sha256(data: bytes) -> str:
    """Hex SHA-256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


def file_sha256(path: str) -> str | None:
    """Hex SHA-256 of a file's bytes, or ``None`` when it cannot be read."""
    try:
        with open(path, "rb") as fh:
            return sha256(fh.read())
    except OSError:
        return None


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@dataclass
class OutputDir:
    """An output folder opened for one render (use as a context manager).

    Parameters
    ----------
    path : str
    scene_hash : str
        Hash of the scene's content, recorded in the manifest.
    force : bool
        Overwrite files the tool did not write (still never deletes any).
    """

    path: str
    scene_hash: str
    force: bool = False
    entries: dict[str, dict[str, Any]] = field(default_factory=dict)
    _locked: bool = False
    #: Entries changed since the manifest was last saved (a refused render saves nothing).
    _dirty: bool = False

    # --- lifetime ----------------------------------------------------------------------

    def __enter__(self) -> OutputDir:
        ensure_dir(self.path)
        self._lock()
        try:
            self._load()
        except BaseException:
            self._unlock()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        try:
            if self._dirty:
                self.flush()
        except RenderError:
            if exc[0] is None:
                raise
        finally:
            self._unlock()

    def _lock(self) -> None:
        lock = os.path.join(self.path, LOCK)
        me = {"pid": os.getpid(), "host": socket.gethostname()}
        for _ in range(2):
            try:
                fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                holder = self._holder(lock)
                if holder is not None:
                    raise RenderError(
                        f"{self.path}: another render is writing here (pid {holder['pid']} on {holder['host']}); "
                        f"wait for it, or remove {lock} if that process is gone"
                    ) from None
                try:  # stale: its process is gone
                    os.unlink(lock)
                except FileNotFoundError:
                    pass
                except OSError as err:
                    raise RenderError(describe(err, lock)) from None
                continue
            except OSError as err:
                raise RenderError(describe(err, lock)) from None
            with os.fdopen(fd, "w") as fh:
                json.dump(me, fh)
            self._locked = True
            return
        raise RenderError(f"{lock}: cannot take the lock")

    def _holder(self, lock: str) -> dict[str, Any] | None:
        """The live process holding ``lock``, or ``None`` when the lock is stale."""
        try:
            with open(lock, encoding="utf-8") as fh:
                holder = json.load(fh)
            pid, host = int(holder["pid"]), str(holder["host"])
        except (OSError, ValueError, KeyError, TypeError):
            return None  # unreadable or half-written: its writer died
        if host != socket.gethostname():
            return holder  # cannot tell whether a process on another host lives
        return holder if _alive(pid) and pid != os.getpid() else None

    def _unlock(self) -> None:
        if self._locked:
            try:
                os.unlink(os.path.join(self.path, LOCK))
            except OSError:
                pass
            self._locked = False

    def _load(self) -> None:
        path = os.path.join(self.path, MANIFEST)
        if not os.path.exists(path):
            return
        try:
            with open(path, encoding="utf-8") as fh:
                data = json.load(fh)
            if data.get("inbetween_manifest") != 1 or not isinstance(data.get("files"), dict):
                raise ValueError("not an inbetween manifest")
            self.entries = {str(k): dict(v) for k, v in data["files"].items()}
        except (OSError, ValueError, AttributeError, TypeError):
            if not self.force:
                raise RenderError(
                    f"{path} is not a manifest this tool wrote; use --force to replace it"
                ) from None
            self.entries = {}

    # --- claims ------------------------------------------------------------------------

    def ours(self, name: str) -> bool:
        """Whether ``name`` is absent, or a file this tool wrote and nobody changed since."""
        full = os.path.join(self.path, name)
        if not os.path.lexists(full):
            return True
        entry = self.entries.get(name)
        if entry is None or os.path.islink(full) or not os.path.isfile(full):
            return False
        if entry.get("sha256") is None:  # pending: written by a render that was stopped
            return True
        return file_sha256(full) == entry["sha256"]

    def claim(self, names: list[str]) -> None:
        """Refuse (before writing anything) when a file in ``names`` is not the tool's."""
        if self.force:
            return
        foreign = [n for n in names if not self.ours(n)]
        if foreign:
            shown = ", ".join(foreign[:3]) + (f" and {len(foreign) - 3} more" if len(foreign) > 3 else "")
            raise RenderError(
                f"{self.path}: would overwrite files this tool did not write (or that changed since): {shown}; "
                "use another folder, or --force to overwrite them"
            )

    def up_to_date(self, name: str, inputs: str) -> bool:
        """Whether ``name`` exists unchanged and was made from ``inputs`` (for ``--resume``)."""
        entry = self.entries.get(name)
        if not entry or entry.get("inputs") != inputs or entry.get("sha256") is None:
            return False
        return file_sha256(os.path.join(self.path, name)) == entry["sha256"]

    # --- writing -----------------------------------------------------------------------

    def pending(self, names: list[tuple[str, str]]) -> None:
        """Record ``(name, inputs)`` as about to be written, and save the manifest."""
        for name, inputs in names:
            self.entries[name] = {"inputs": inputs, "sha256": None}
        self._dirty = True
        self.flush()

    def record(self, name: str, digest: str, inputs: str) -> None:
        """Record a file written elsewhere (by a worker process)."""
        self.entries[name] = {"inputs": inputs, "sha256": digest}
        self._dirty = True

    def write(self, name: str, data: bytes, inputs: str) -> None:
        """Write one file atomically and record it."""
        write_atomic(os.path.join(self.path, name), data)
        self.entries[name] = {"inputs": inputs, "sha256": sha256(data)}
        self._dirty = True

    def flush(self) -> None:
        """Save the manifest atomically."""
        doc = {
            "inbetween_manifest": 1,
            "scene_sha256": self.scene_hash,
            "files": {k: self.entries[k] for k in sorted(self.entries)},
        }
        write_atomic(
            os.path.join(self.path, MANIFEST), (json.dumps(doc, indent=1, sort_keys=True) + "\n").encode()
        )
        self._dirty = False
