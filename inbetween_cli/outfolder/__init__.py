"""The output folder: atomic file writes, the folder's lock and its manifest.

* :mod:`.atomic`: :func:`~.atomic.write_atomic`, one file written whole and durably
  (temporary, fsync, rename), used for every file the tool writes; :class:`~.atomic.Batch`,
  the frames of a block written so on a background thread while the next is drawn.
* :mod:`.lock`: :class:`~.lock.FolderLock`, the operating system's lock on
  ``DIR/.inbetween.lock``: one render writes into a folder at a time.
* :mod:`.manifest`: :class:`~.manifest.OutputFolder`, a folder opened for a render
  under its lock, with ``DIR/inbetween-manifest.json`` listing what the tool wrote, so
  it never overwrites a file of yours.
"""

from __future__ import annotations

from .atomic import Batch, describe, ensure_dir, write_atomic
from .lock import LOCK, FolderLock
from .manifest import MANIFEST, OutputFolder, file_sha256, sha256

__all__ = [
    "LOCK",
    "Batch",
    "MANIFEST",
    "FolderLock",
    "OutputFolder",
    "describe",
    "ensure_dir",
    "file_sha256",
    "sha256",
    "write_atomic",
]
