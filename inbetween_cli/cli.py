"""The ``inbetween`` command line. The only module that prints or picks exit codes.

Exit status: 0 done; 1 a constraint is violated (or, with ``--strict``, not
guaranteed); 2 invalid input or usage, or output that cannot be written.
"""

from __future__ import annotations

import sys
from typing import Any

import click

from . import __version__
from .errors import InbetweenError, SceneError

EXIT_OK, EXIT_CONSTRAINT, EXIT_INPUT = 0, 1, 2


class _DefaultGroup(click.Group):
    """A group whose first argument, when not a command, is a scene to render."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and not args[0].startswith("-"):
            args = ["render", *args]
        elif args and args[0].startswith("-") and args[0] not in ("--help", "-h", "--version"):
            args = ["render", *args]
        return super().parse_args(ctx, args)


def _fail(err: InbetweenError) -> None:
    """Print each problem on its own line and exit 2."""
    if isinstance(err, SceneError):
        for problem in err.problems:
            click.echo(f"error: {problem}", err=True)
    else:
        click.echo(f"error: {err}", err=True)
    sys.exit(EXIT_INPUT)


def _frames_option(value: str | None) -> tuple[int | None, int | None]:
    if value is None:
        return None, None
    first, sep, last = value.partition(":")
    try:
        lo = int(first) if first.strip() else None
        hi = int(last) if last.strip() else None
        if not sep:
            hi = lo
    except ValueError:
        raise click.BadParameter(f"{value!r}: expected A:B, A: or :B with whole frame numbers") from None
    if lo is not None and hi is not None and hi < lo:
        raise click.BadParameter(f"{value!r}: empty range, {hi} is before {lo}")
    return lo, hi


def _formats_option(value: str) -> tuple[str, ...]:
    parts = tuple(p.strip().lower() for p in value.split(",") if p.strip())
    bad = [p for p in parts if p not in ("svg", "png")]
    if bad or not parts:
        raise click.BadParameter(f"{value!r}: expected svg, png or svg,png")
    return tuple(dict.fromkeys(parts))


@click.group(cls=_DefaultGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="inbetween")
def main() -> None:
    """Inbetween spline keyframes: validate a scene, check its constraints, render frames.

    \b
    inbetween SCENE -o DIR        render every frame to SVG and PNG
    inbetween validate SCENE...   check scene files without rendering
    inbetween schema              print the scene file's JSON Schema
    """


@main.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    "out_dir",
    required=True,
    type=click.Path(file_okay=False),
    help="Folder for the frames.",
)
@click.option(
    "--frames",
    "frames",
    default=None,
    metavar="A:B",
    help="Render only frames A..B (inclusive) of the scene's range.",
)
@click.option(
    "--format", "fmt", default="svg,png", show_default=True, metavar="LIST", help="svg, png or svg,png."
)
@click.option("-q", "--quiet", is_flag=True, help="No progress or summary.")
def render(scene: str, out_dir: str, frames: str | None, fmt: str, quiet: bool) -> None:
    """Render SCENE's frames into DIR as frame_NNNN.svg / .png."""
    first, last = _frames_option(frames)
    formats = _formats_option(fmt)
    from .pipeline import plan
    from .pipeline import render as run
    from .scene.load import read_scene

    try:
        loaded = read_scene(scene)
        job = plan(loaded.scene, first, last, formats)
        if job.frames.shape[0] == 0:
            lo, hi = loaded.scene.timing.frames
            raise click.BadParameter(
                f"{frames!r} selects no frame of the scene's range {lo}:{hi}", param_hint="--frames"
            )
        show = not quiet and sys.stderr.isatty()
        if show:
            with click.progressbar(
                length=int(job.frames.shape[0]), label="rendering", file=sys.stderr
            ) as bar:
                written = run(loaded.scene, out_dir, job, progress=bar.update)
        else:
            written = run(loaded.scene, out_dir, job)
    except InbetweenError as err:
        _fail(err)
    if not quiet:
        click.echo(f"wrote {len(written)} files for {job.frames.shape[0]} frames to {out_dir}", err=True)


@main.command()
@click.argument("scenes", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("-q", "--quiet", is_flag=True, help="Print problems only.")
def validate(scenes: tuple[str, ...], quiet: bool) -> None:
    """Load and validate scene files without rendering."""
    from .scene.load import read_scene

    failed = False
    for path in scenes:
        try:
            loaded = read_scene(path)
        except SceneError as err:
            failed = True
            for problem in err.problems:
                click.echo(f"error: {problem}", err=True)
            continue
        if not quiet:
            s = loaded.scene
            click.echo(
                f"{path}: ok: {len(s.curves)} curves, frames {s.timing.frames[0]}..{s.timing.frames[1]}"
            )
    sys.exit(EXIT_INPUT if failed else EXIT_OK)


@main.command()
def schema() -> None:
    """Print the scene file's JSON Schema."""
    from .scene.schema import scene_schema_text

    click.echo(scene_schema_text(), nl=False)


def run(argv: list[str] | None = None) -> Any:
    """Entry point for tests: run the CLI without exiting the interpreter."""
    return main.main(args=argv, prog_name="inbetween", standalone_mode=False)
