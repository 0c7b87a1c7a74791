"""inbetween: batch inbetweening of spline keyframes with constraint guarantees.

Heavy modules load on first use, so ``inbetween --help`` starts fast::

    from inbetween_cli import load_scene
"""

from __future__ import annotations

from typing import Any

__version__ = "0.1.0"
__all__ = ["__version__", "load_scene", "compile_scene"]


def __getattr__(name: str) -> Any:
    if name == "load_scene":
        from .scene.load import load_scene

        return load_scene
    if name == "compile_scene":
        from .timeline import compile_scene

        return compile_scene
    raise AttributeError(name)
