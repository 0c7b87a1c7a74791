"""The output folder's manifest: what the tool wrote there, so it never clobbers a file.

``DIR/inbetween-manifest.json`` lists every file the tool wrote there, with its
SHA-256 and a hash of the inputs it was made from (scene, options, tool version). A
render only replaces files the manifest lists with the hash they still have; any other
file it would overwrite makes it stop before writing anything, unless ``force``. It
never deletes a file. ``resume`` skips files that exist, are unchanged and were made
from the same inputs.

Entries are recorded as *pending* before their files are written and completed after,
so a render killed at any point leaves a manifest that claims every file it may have
written; files themselves are written atomically (:func:`~.atomic.write_atomic`).

Renders into one folder add to its manifest: the shards of a job rendered one after
another into one folder (each with its own report file) end with one manifest that
lists all their files. ``scene_sha256`` is the scene of the latest render.

Files are recorded alike whatever made them: the frames, the review frames
(``overlay/``, ``onion/``), the reports and the animated files (``animation.gif``,
``index.html`` ...), which the render writes itself and records once complete.

The folder is held under :class:`~.lock.FolderLock` from opening to closing, so the
manifest is read, changed and saved by one render at a time.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from typing import Any

from ..errors import RenderError
from .atomic import ensure_dir, write_atomic
from .lock import FolderLock

MANIFEST = "inbetween-manifest.json"


def sha256(data: bytes) -> str:
    """Hex SHA-256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


#: Bytes read at a time when hashing a file (an animation can be large).
CHUNK = 1 << 20


def file_sha256(path: str) -> str | None:
    """Hex SHA-256 of a file's bytes, read a chunk at a time, or ``None`` when it cannot be read."""
    digest = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            while chunk := fh.read(CHUNK):
                digest.update(chunk)
    except OSError:
        return None
    return digest.hexdigest()


@dataclass
class OutputFolder:
    """An output folder opened for one render (use as a context manager).

    Parameters
    ----------
    path : str
    scene_hash : str or None
        Hash of the scene's content, recorded in the manifest; ``None`` keeps the one
        recorded (``report merge`` writing into a shards' folder).
    force : bool
        Overwrite files the tool did not write (still never deletes any).
    """

    path: str
    scene_hash: str | None
    force: bool = False
    entries: dict[str, dict[str, Any]] = field(default_factory=dict)
    _lock: FolderLock | None = None
    #: Entries changed since the manifest was last saved (a refused render saves nothing).
    _dirty: bool = False

    # --- lifetime ----------------------------------------------------------------------

    def __enter__(self) -> OutputFolder:
        ensure_dir(self.path)
        self._lock = FolderLock(self.path)
        self._lock.acquire()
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

    def _unlock(self) -> None:
        if self._lock is not None:
            self._lock.release()
            self._lock = None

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
            if self.scene_hash is None and isinstance(data.get("scene_sha256"), str):
                self.scene_hash = data["scene_sha256"]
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
