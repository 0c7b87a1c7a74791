"""Key times from layer labels and file names."""

from __future__ import annotations

import math
import re
from pathlib import Path

_NUMBER = r"[-+]?(?:\d+(?:\.\d*)?|\.\d+)"
_LABEL = re.compile(rf"\s*(?:(?:t|time)\s*=?\s*|(?:frame|key)\s*[:=]?\s*)?({_NUMBER})\s*", re.IGNORECASE)
_LAST = re.compile(r"\d+(?:\.\d+)?")


def time_from_label(label: str) -> float | None:
    """The time a layer label names: ``12``, ``t=12``, ``t 12``, ``frame 12``, ``key 2.5``; else ``None``."""
    match = _LABEL.fullmatch(label)
    if not match:
        return None
    value = float(match.group(1))
    return value if math.isfinite(value) else None


def time_from_filename(path: Path) -> float | None:
    """The last number in the file name without its extension (``ball_012.svg`` → 12); else ``None``."""
    found = _LAST.findall(path.name[: -len(path.suffix)] if path.suffix else path.name)
    return float(found[-1]) if found else None
