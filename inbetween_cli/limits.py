"""Resource limits: a scene that asks for more than these is refused before work starts.

The scene's own size (file size, values, depth, CVs, keys) is checked where it is read
(:func:`~inbetween_cli.scene.load.read_scene`); frames, work and pixels where the job
is planned (:func:`~inbetween_cli.pipeline.plan`), so a Python caller of the render
gets them too. Either raises an :class:`~inbetween_cli.errors.InbetweenError`.

Each limit can be raised for a big job with ``--limit NAME=N`` (repeatable):

============  ===========  ==========================================================
name          default      what it bounds
============  ===========  ==========================================================
file-size     64 MiB       bytes of the scene file
values        1,000,000    values in the parsed file, after YAML aliases expand
                           ("billion laughs")
depth         64           nesting depth of the file
cvs           2,000,000    control vertices over all curves and keys
keys          100,000      keys over all curves
frames        100,000      output frames of one render
work          2e9          CV evaluations of one render: frames × CVs of one frame
pixels        100,000,000  pixels of one PNG frame: canvas width × height
============  ===========  ==========================================================
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

from .errors import InbetweenError


class LimitExceeded(InbetweenError):
    """A job asks for more than a resource limit allows (the message names the limit)."""


@dataclass(frozen=True)
class Limits:
    """The limits in force (see module docstring)."""

    file_size: int = 64 * 1024 * 1024
    values: int = 1_000_000
    depth: int = 64
    cvs: int = 2_000_000
    keys: int = 100_000
    frames: int = 100_000
    work: int = 2_000_000_000
    pixels: int = 100_000_000

    def with_overrides(self, items: list[str] | tuple[str, ...]) -> Limits:
        """These limits with ``NAME=N`` overrides applied.

        Raises
        ------
        ValueError
            Unknown name or a value that is not a positive whole number.
        """
        out = self
        names = {f.name.replace("_", "-"): f.name for f in fields(self)}
        for item in items:
            name, sep, value = item.partition("=")
            key = names.get(name.strip())
            if not sep or key is None:
                raise ValueError(f"{item!r}: expected NAME=N with NAME one of {', '.join(names)}")
            try:
                number = int(float(value))
            except (ValueError, OverflowError):
                raise ValueError(f"{item!r}: {value!r} is not a whole number") from None
            if number <= 0:
                raise ValueError(f"{item!r}: a limit must be positive")
            out = replace(out, **{key: number})
        return out


def exceeded(what: str, amount: int, limit: int, name: str) -> str:
    """``3,000,000 control vertices exceed the limit of 2,000,000 (raise it with --limit cvs=N)``."""
    return f"{amount:,} {what} exceed the limit of {limit:,} (raise it with --limit {name}=N)"


DEFAULT = Limits()
