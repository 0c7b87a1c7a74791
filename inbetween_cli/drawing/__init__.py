"""SVG drawings → a neutral description of key drawings (:func:`read_drawings`).

In the user's words:

- **One SVG file with one layer per key**: every top-level Inkscape layer is a key, hidden
  layers included; sub-layers belong to their top-level layer. A key's time comes from its
  layer's label (``12``, ``t=12``, ``frame 12``) or from ``at``, in document order.
- **Several SVG files, one key each**, in the order given; times from ``at`` or the last
  number in each file name (``ball_012.svg`` is t=12).
- **Curves are matched across keys by name**: the element's ``inkscape:label`` (its name in
  Inkscape's Objects panel), else its ``id``; each subpath is its own curve (``name``,
  ``name-2``, ...).
- Geometry is in canvas px (y down), cubic Bézier CVs; elliptical arcs are within
  :data:`~inbetween_cli.drawing.paths.ARC_TOLERANCE` (0.01 px) of the exact ellipse, lines
  and quadratics are exact.
"""

from __future__ import annotations

from .model import Curve, DrawingError, Drawings, Key, Style
from .paths import ARC_TOLERANCE
from .read import read_drawings

__all__ = ["ARC_TOLERANCE", "Curve", "DrawingError", "Drawings", "Key", "Style", "read_drawings"]
