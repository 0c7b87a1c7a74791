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
    """Print each problem on its own line (``file:line:column: path: message``) and exit 2."""
    if isinstance(err, SceneError):
        for problem in err.problems:
            click.echo(str(problem), err=True)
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
        raise click.BadParameter(
            f"{value!r}: expected A:B, A: or :B with whole frame numbers", param_hint="--frames"
        ) from None
    if lo is not None and hi is not None and hi < lo:
        raise click.BadParameter(f"{value!r}: empty range, {hi} is before {lo}", param_hint="--frames")
    return lo, hi


def _frame_span(
    scene: Any, first: int | None, last: int | None, value: str | None, doing: str, where: str = ""
) -> tuple[int, int] | None:
    """The frames of the scene's range that ``--frames`` selects, or None when it selects none.

    A range reaching past the scene's is clamped to it, with a warning on stderr that
    names the range used (``doing`` is "rendering" or "measuring").
    """
    lo, hi = scene.timing.frames
    a = lo if first is None else max(lo, first)
    b = hi if last is None else min(hi, last)
    if a > b:
        return None
    if (first is not None and first < lo) or (last is not None and last > hi):
        click.echo(
            f"warning: {where}--frames {value} reaches past the scene's range {lo}:{hi}; {doing} frames {a}:{b}",
            err=True,
        )
    return a, b


def _formats_option(value: str) -> tuple[str, ...]:
    from .pipeline import ALL_FORMATS

    parts = tuple(p.strip().lower() for p in value.split(",") if p.strip())
    bad = [p for p in parts if p not in ALL_FORMATS]
    if bad or not parts:
        shown = repr(bad[0]) if bad else repr(value)
        raise click.BadParameter(f"{shown}: expected a comma list of {', '.join(ALL_FORMATS)}")
    return tuple(dict.fromkeys(parts))


@click.group(cls=_DefaultGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="inbetween")
def main() -> None:
    """Inbetween spline keyframes: validate a scene, check its constraints, render frames.

    \b
    inbetween SCENE -o DIR          render every frame to SVG and PNG, with a report
    inbetween validate SCENE...     check files and constraints, write nothing
    inbetween snap SCENE -o FIXED   move keys onto their linear constraints
    inbetween fix SCENE -o FIXED    make constraints guaranteed where the theorem allows
    inbetween import SVG -o SCENE   make a scene from key drawings (Inkscape layers)
    inbetween sheet SCENE -o PNG    draw the frames on one contact sheet
    inbetween sweep SCENE -o MESH   write the surfaces the curves sweep (OBJ, glTF, STL)
    inbetween surfaces SCENE -o DIR write the animated surfaces' meshes per frame
    inbetween report merge DIR...   combine the reports of shards
    inbetween schema                print the scene file's JSON Schema
    """


def _count(n: int, noun: str) -> str:
    """``n`` and ``noun``, plural unless ``n`` is 1: ``1 key``, ``2 keys``, ``0 frames``."""
    return f"{n} {noun}{'' if n == 1 else 's'}"


def _exit_code(report: Any, strict: bool) -> int:
    s = report.summary
    if s.violated or s.broken_at_keys:
        return EXIT_CONSTRAINT
    if strict and (s.observed or s.repaired):
        return EXIT_CONSTRAINT
    return EXIT_OK


def _table(report: Any) -> list[str]:
    """Compact verdict table: a line per constraint; under a failure, each failing criterion and its fix."""
    from .report import failures, repair_text, summary_line, verdict_text, where_text

    lines = [f"{report.scene}: {summary_line(report.summary)}"]
    width = max((len(c.name) for c in report.constraints), default=0)
    for c in report.constraints:
        lines.append(
            f"  {c.verdict:<15} {c.name:<{width}}  {c.kind:<14} {where_text(c)} (tolerance {c.tolerance:.3g} {c.unit})"
            + "".join(f"; {p.note}" for p in c.parts if p.label == c.headline and p.note)
        )
        shown = verdict_text(c.verdict, c.visible, c.max_residual, c.unit, report.canvas)
        if shown != c.verdict:
            lines.append(f"      {shown}")
        if c.verdict != "guaranteed":
            for p in c.parts:
                if p.verdict == "guaranteed":
                    continue
                repaired = repair_text(p)
                if repaired:
                    lines.append(f"      {p.label}: repair: {repaired}")
                for name, reason, detail, fix in failures(p):
                    lines.append(f"      {p.label}: {name}: {reason}")
                    if detail:
                        lines.append(f"        {detail}")
                    if fix:
                        lines.append(f"        fix: {fix}")
    return lines


def _view_option(view: str) -> tuple[float, float]:
    """``--view AZ,EL``: azimuth and elevation in degrees (the elevation strictly within ±90)."""
    try:
        az, el = (float(v) for v in view.split(","))
    except ValueError:
        raise click.BadParameter(
            f"{view!r}: expected AZ,EL in degrees, e.g. 35,25", param_hint="--view"
        ) from None
    if not (abs(az) <= 3600 and -90 < el < 90):
        raise click.BadParameter(
            f"{view!r}: the elevation lies strictly between -90 and 90", param_hint="--view"
        )
    return az, el


def _limits(items: tuple[str, ...]) -> Any:
    from .limits import DEFAULT

    try:
        return DEFAULT.with_overrides(items)
    except ValueError as err:
        raise click.BadParameter(str(err), param_hint="--limit") from None


def _shard_option(value: str | None) -> tuple[int, int] | None:
    if value is None:
        return None
    k, sep, n = value.partition("/")
    try:
        shard = (int(k), int(n))
    except ValueError:
        raise click.BadParameter(f"{value!r}: expected K/N, e.g. 2/4", param_hint="--shard") from None
    if not sep or not 1 <= shard[0] <= shard[1]:
        raise click.BadParameter(f"{value!r}: expected K/N with 1 <= K <= N", param_hint="--shard")
    return shard


def default_jobs() -> int:
    """The number of cores this process may use."""
    import os

    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


_limit_option = click.option(
    "--limit",
    "limit",
    multiple=True,
    metavar="NAME=N",
    help="Raise a resource limit: file-size, values, depth, cvs, keys, frames, work, pixels (see docs/cli.md).",
)
_samples_option = click.option(
    "--samples",
    default=3,
    show_default=True,
    type=click.IntRange(0, 1000),
    help="Extra times measured between consecutive drawings.",
)
_strict_option = click.option("--strict", is_flag=True, help="Exit 1 when any constraint is not guaranteed.")
_repair_option = click.option(
    "--repair",
    is_flag=True,
    help="Move the CVs of every frame where a measured constraint is violated by the least amount "
    "that brings it within tolerance, keeping the guaranteed ones exact and the keys as drawn (see "
    "docs/constraints.md, Repair).",
)


def _raster_callback(ctx: click.Context, param: click.Parameter, value: str | None) -> None:
    """Select the rasteriser for this process and its workers (``render.raster.select``)."""
    if value is None:
        return
    from .render import raster

    try:
        raster.select(value)
    except ValueError as err:
        raise click.BadParameter(str(err), ctx=ctx, param=param) from None


_raster_option = click.option(
    "--raster",
    default=None,
    metavar="NAME",
    expose_value=False,
    callback=_raster_callback,
    help="PNG rasteriser: aggdraw or blend2d (the 'fast' extra)  [default: aggdraw]",
)


@main.command()
@click.argument("scenes", nargs=-1, required=True, metavar="SCENE...", type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    "out_dir",
    required=True,
    type=click.Path(file_okay=False),
    help="Folder for the frames (with several scenes: DIR/<scene name>/ for each).",
)
@click.option(
    "--frames",
    "frames",
    default=None,
    metavar="A:B",
    help="Render only frames A..B (inclusive) of the scene's range.",
)
@click.option(
    "--format",
    "fmt",
    default="svg,png",
    show_default=True,
    metavar="LIST",
    help="Comma list of svg, png (a file per frame) and gif, apng, mp4, lottie, html "
    "(animation.gif, animation.apng, animation.mp4, animation.json, index.html).",
)
@click.option(
    "--overlay",
    is_flag=True,
    help="Also write review frames showing each constraint into DIR/overlay/ (the frames stay clean), "
    "and the overlay layer of index.html.",
)
@click.option(
    "--onion",
    type=click.IntRange(0, 100),
    default=0,
    show_default=True,
    help="Also write review frames with the N drawings before (red) and after (blue) ghosted "
    "into DIR/onion/ (the frames stay clean).",
)
@_samples_option
@_strict_option
@_repair_option
@_limit_option
@click.option(
    "-j",
    "--jobs",
    type=click.IntRange(1, 256),
    default=None,
    help="Worker processes [default: the number of cores].",
)
@click.option(
    "--shard", default=None, metavar="K/N", help="Render the K-th of N contiguous blocks of frames."
)
@click.option(
    "--force", is_flag=True, help="Overwrite files in DIR this tool did not write (it never deletes any)."
)
@click.option("--resume", is_flag=True, help="Only render frames that are missing or whose inputs changed.")
@click.option(
    "--executor",
    type=click.Choice(["local", "dask"]),
    default="local",
    show_default=True,
    help="Where the frames render: processes of this machine (--jobs) or the workers of a Dask cluster "
    "(--scheduler; pip install 'inbetween[dask]').",
)
@click.option(
    "--scheduler",
    default=None,
    metavar="ADDRESS",
    help="The Dask scheduler, tcp://HOST:PORT  [default: $DASK_SCHEDULER_ADDRESS]",
)
@click.option(
    "--scheduler-timeout",
    type=click.FloatRange(0.1, 3600),
    default=10.0,
    show_default=True,
    help="Seconds to wait for the Dask scheduler and a worker.",
)
@click.option("-q", "--quiet", is_flag=True, help="No progress or summary.")
@_raster_option
def render(
    scenes: tuple[str, ...],
    out_dir: str,
    frames: str | None,
    fmt: str,
    overlay: bool,
    onion: int,
    samples: int,
    strict: bool,
    repair: bool,
    limit: tuple[str, ...],
    jobs: int | None,
    shard: str | None,
    force: bool,
    resume: bool,
    executor: str,
    scheduler: str | None,
    scheduler_timeout: float,
    quiet: bool,
) -> None:
    """Render SCENE's frames into DIR as frame_NNNN.svg / .png, with report.json and report.md.

    With several scenes, each renders into DIR/<scene name>/ (its file name without
    the extension), all on the same workers (the next scene's frames start while the
    last ones of the scene before render), with one progress display and a summary
    table; the exit status is the worst of all.

    Animated formats write one file each: animation.gif, animation.apng,
    animation.mp4 (the video extra), animation.json (Lottie) and index.html (a
    player with onion skin, the overlay and each constraint's residual over time).

    Exit status 1 when a constraint is violated or broken at the keys (with --strict,
    also when one is only observed or repaired), 2 for invalid input or output that cannot be
    written. Files in DIR that this tool did not write are never overwritten (unless
    --force) nor deleted.
    """
    first, last = _frames_option(frames)
    formats = _formats_option(fmt)
    limits = _limits(limit)
    shard_k_n = _shard_option(shard)
    animated = [f for f in formats if f not in ("svg", "png")]
    if shard_k_n is not None and animated:
        raise click.BadParameter(
            f"cannot write {', '.join(animated)} for one shard: an animation needs every frame; "
            "render the animated formats in a job of their own, without --shard",
            param_hint="--shard",
        )
    if scheduler is not None and executor != "dask":
        raise click.BadParameter("--scheduler needs --executor dask", param_hint="--scheduler")
    many = len(scenes) > 1
    targets = _scene_folders(scenes, out_dir) if many else [(scenes[0], out_dir)]
    settings: dict[str, Any] = {
        "first": first,
        "last": last,
        "frames": frames,
        "formats": formats,
        "shard": shard_k_n,
        "shard_text": shard,
        "limits": limits,
        "samples": samples,
        "repair": repair,
        "overlay": overlay,
        "many": many,
        "options": {"force": force, "resume": resume, "jobs": jobs or default_jobs(), "onion": onion},
    }
    from .pipeline import render as run

    runner: Any = None  # an Executor, made here for several scenes or for Dask
    try:
        if executor == "dask":
            from .executors import DaskExecutor

            runner = DaskExecutor.connect(scheduler, scheduler_timeout)
        prepared: list[dict[str, Any]] = []
        rows: list[tuple[str, int, Any, int]] = []  # scene, frames, report, exit status
        for path, folder in targets:
            try:
                prepared.append(_prepare_render(path, folder, settings))
            except (InbetweenError, click.BadParameter) as err:
                if not many:
                    raise
                _scene_problem(path, err)
                rows.append((path, 0, None, EXIT_INPUT))
        total = sum(int(p["job"].frames.shape[0]) for p in prepared)
        written = 0
        show = not quiet and sys.stderr.isatty()
        if runner is None and many:  # one pool of worker processes for every scene
            from .executors import LocalExecutor
            from .pipeline import start_method

            runner = LocalExecutor(settings["options"]["jobs"], start_method(), shared=True)
        with (
            click.progressbar(length=total, label="rendering", file=sys.stderr) if show else _no_bar() as bar
        ):
            import functools
            import threading

            drawing = threading.Lock()  # the scenes' renders run on threads (Executor.in_turn)

            def tick(n: int) -> None:
                with drawing:
                    bar.update(n)

            tasks = [
                functools.partial(
                    run,
                    p["scene"],
                    p["folder"],
                    p["job"],
                    progress=tick if show else None,
                    executor=runner,
                    **p["options"],
                )
                for p in prepared
            ]
            outcomes = runner.in_turn(tasks) if runner is not None else ((t(), None) for t in tasks)
            for p, (result, failure) in zip(prepared, outcomes, strict=True):
                if failure is not None:
                    if not many or not isinstance(failure, InbetweenError):
                        raise failure
                    _scene_problem(p["path"], failure)
                    rows.append((p["path"], int(p["job"].frames.shape[0]), None, EXIT_INPUT))
                    continue
                assert result is not None
                report = p["checked"].report
                rows.append((p["path"], int(p["job"].frames.shape[0]), report, _exit_code(report, strict)))
                written += len(result.written)
        if not many and not quiet:  # after the bar is gone
            report = prepared[0]["checked"].report
            for line in _table(report) if report.constraints else []:
                click.echo(line, err=True)
            kept = f", {len(result.skipped)} up to date" if result.skipped else ""
            frames_done = _count(prepared[0]["job"].frames.shape[0], "frame")
            click.echo(
                f"wrote {_count(len(result.written), 'file')} for {frames_done} to {out_dir}{kept}", err=True
            )
    except InbetweenError as err:
        _fail(err)
    except KeyboardInterrupt:  # reading, checking or rendering (every scene's render has stopped)
        click.echo(
            f"interrupted: the frames finished so far are in {out_dir}; --resume completes them", err=True
        )
        sys.exit(130)
    finally:
        if runner is not None:
            runner.close()
    if many and not quiet:
        rows.sort(key=lambda r: scenes.index(r[0]))
        for line in _scenes_table(rows):
            click.echo(line, err=True)
        frame_total = sum(r[1] for r in rows if r[2] is not None)
        click.echo(
            f"wrote {_count(written, 'file')} for {_count(frame_total, 'frame')} of "
            f"{_count(len(rows), 'scene')} to {out_dir}",
            err=True,
        )
    sys.exit(max(r[3] for r in rows))


class _no_bar:
    """A progress bar that shows nothing (quiet, or stderr is not a terminal)."""

    def __enter__(self) -> _no_bar:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def update(self, n: int) -> None:
        """Nothing to show."""


def _scene_folders(scenes: tuple[str, ...], out_dir: str) -> list[tuple[str, str]]:
    """Each scene's folder, ``DIR/<file name without extension>``; two scenes of one name exit 2."""
    import os

    seen: dict[str, str] = {}
    out = []
    for path in scenes:
        name = os.path.splitext(os.path.basename(path))[0]
        if name in seen:
            click.echo(
                f"error: {seen[name]} and {path} would both render into {os.path.join(out_dir, name)}: "
                "rename one (a scene's folder is its file name without the extension)",
                err=True,
            )
            sys.exit(EXIT_INPUT)
        seen[name] = path
        out.append((path, os.path.join(out_dir, name)))
    return out


def _scene_problem(path: str, err: InbetweenError | click.BadParameter) -> None:
    """Print why one scene of several could not be rendered (the others go on)."""
    if isinstance(err, SceneError):
        for problem in err.problems:
            click.echo(str(problem), err=True)
    elif isinstance(err, click.BadParameter):
        click.echo(f"error: {path}: {err.format_message()}", err=True)
    else:
        click.echo(f"error: {path}: {err}", err=True)


def _scenes_table(rows: list[tuple[str, int, Any, int]]) -> list[str]:
    """Summary of several scenes: a line each, with its frames, verdict counts and status."""
    status = {EXIT_OK: "ok", EXIT_CONSTRAINT: "failed", EXIT_INPUT: "error"}
    width = max(len("scene"), *(len(r[0]) for r in rows))
    head = f"{'scene':<{width}}  {'frames':>6}  {'guaranteed':>10}  {'observed':>8}  {'violated':>8}  {'broken':>6}  status"
    lines = [head]
    for path, count, report, code in rows:
        if report is None:
            lines.append(
                f"{path:<{width}}  {'-':>6}  {'-':>10}  {'-':>8}  {'-':>8}  {'-':>6}  {status[code]}"
            )
            continue
        s = report.summary
        lines.append(
            f"{path:<{width}}  {count:>6}  {s.guaranteed:>10}  {s.observed:>8}  {s.violated:>8}  "
            f"{s.broken_at_keys:>6}  {status[code]}"
        )
    return lines


def _prepare_render(path: str, folder: str, settings: dict[str, Any]) -> dict[str, Any]:
    """Read, plan and check one scene of a render: what :func:`pipeline.render` needs for it.

    Raises
    ------
    InbetweenError
        The scene cannot be read or its job is over the limits.
    click.BadParameter
        ``--frames`` selects none of its frames, or its shard has none.
    """
    import os

    from .pipeline import check, overlay_plan, plan
    from .scene.load import read_scene
    from .timeline import compile_scene

    frames, shard = settings["frames"], settings["shard_text"]
    loaded = read_scene(path, limits=settings["limits"])
    where = f"{path}: " if settings["many"] else ""
    span = _frame_span(loaded.scene, settings["first"], settings["last"], frames, "rendering", where)
    if span is None:
        lo, hi = loaded.scene.timing.frames
        raise click.BadParameter(
            f"{frames!r} selects no frame of the scene's range {lo}:{hi}", param_hint="--frames"
        )
    job = plan(
        loaded.scene,
        settings["first"],
        settings["last"],
        settings["formats"],
        settings["shard"],
        settings["limits"],
    )
    if job.frames.shape[0] == 0:
        raise click.BadParameter(
            f"shard {shard} has no frames: there are fewer frames than shards", param_hint="--shard"
        )
    rig = compile_scene(loaded.scene)
    checked = check(loaded.scene, path, job, settings["samples"], rig, repair=settings["repair"])
    rig = checked.rig or rig  # with --repair, the frames are drawn from the repaired CVs
    from .surface.wire import with_wireframes

    drawn, rig = with_wireframes(loaded.scene, rig)  # a surface is drawn as its iso-lines
    options: dict[str, Any] = {
        **settings["options"],
        "overlay": overlay_plan(loaded.scene, checked, job, rig) if settings["overlay"] else None,
        "rig": rig,
        "report": checked.report,
        "results": checked.results,
        "title": os.path.basename(path),
    }
    return {
        "path": path,
        "folder": folder,
        "scene": drawn,
        "job": job,
        "checked": checked,
        "options": options,
    }


def _json_entry(
    path: str, report: Any = None, problems: Any = (), message: str | None = None
) -> dict[str, Any]:
    """One file of ``validate --json``: the same keys for a valid file and an invalid one.

    An error's ``line``, ``column`` and ``field`` are null when the problem has no place
    in the file (a resource limit, an unreadable file).
    """
    errors = [
        {
            "file": p.file,
            "line": p.line or None,
            "column": p.column or None,
            "field": p.path or None,
            "message": p.message,
        }
        for p in problems
    ]
    if message is not None:
        errors.append({"file": path, "line": None, "column": None, "field": None, "message": message})
    return {
        "file": path,
        "valid": report is not None,
        "errors": errors,
        "report": None if report is None else report.model_dump(mode="json", by_alias=True),
    }


@main.command()
@click.argument("scenes", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--frames", "frames", default=None, metavar="A:B", help="Measure only frames A..B.")
@_samples_option
@_strict_option
@_repair_option
@click.option(
    "--json",
    "as_json",
    is_flag=True,
    help='Print one JSON document to stdout, {"files": [...]}: each scene\'s report or its errors.',
)
@_limit_option
@click.option("-q", "--quiet", is_flag=True, help="Print problems only.")
def validate(
    scenes: tuple[str, ...],
    frames: str | None,
    samples: int,
    strict: bool,
    repair: bool,
    as_json: bool,
    limit: tuple[str, ...],
    quiet: bool,
) -> None:
    """Validate scene files, check their constraints and measure every frame; write nothing.

    Exit status 2 when a file is invalid, else 1 when a constraint is violated or
    broken at the keys (with --strict, also when one is only observed or repaired), else 0.
    """
    import json

    from .pipeline import check, plan
    from .scene.load import describe_refinement, read_scene, refinements

    first, last = _frames_option(frames)
    limits = _limits(limit)
    invalid, code, entries = False, EXIT_OK, []
    for path in scenes:
        try:
            loaded = read_scene(path, limits=limits)
            span = _frame_span(loaded.scene, first, last, frames, "measuring", f"{path}: ")
            if span is None:
                lo, hi = loaded.scene.timing.frames
                raise InbetweenError(f"--frames {frames!r} selects no frame of the scene's range {lo}:{hi}")
            job = plan(loaded.scene, first, last, (), limits=limits)
        except SceneError as err:
            invalid = True
            for problem in err.problems:
                click.echo(str(problem), err=True)
            entries.append(_json_entry(path, problems=err.problems))
            continue
        except InbetweenError as err:
            invalid = True
            click.echo(f"error: {path}: {err}", err=True)
            entries.append(_json_entry(path, message=str(err)))
            continue
        report = check(loaded.scene, path, job, samples, repair=repair).report
        status = _exit_code(report, strict)
        code = max(code, status)
        entries.append(_json_entry(path, report=report))
        if as_json:
            continue
        if not quiet:
            s = loaded.scene
            click.echo(
                f"{path}: ok: {_count(len(s.curves), 'curve')}, frames {s.timing.frames[0]}..{s.timing.frames[1]}"
            )
            for name in refinements(s):
                click.echo(f"  refined {name}: {describe_refinement(s, name)}")
        if report.constraints and (not quiet or status):
            for line in _table(report):
                click.echo(line)
    if as_json:
        click.echo(json.dumps({"files": entries}, indent=2, ensure_ascii=False))
    sys.exit(EXIT_INPUT if invalid else code)


@main.command()
@click.argument("scene", type=click.Path(dir_okay=False, exists=False))
@click.option(
    "-o",
    "--output",
    "out_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="The snapped scene file to write.",
)
@click.option("--in-place", is_flag=True, help="Overwrite SCENE itself.")
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
def snap(scene: str, out_file: str | None, in_place: bool, force: bool, quiet: bool) -> None:
    """Move keys' CVs by the least amount so every linear constraint holds exactly.

    Writes a new scene file that keeps the input's comments, order and layout; only
    the numbers that moved change. Never overwrites SCENE unless --in-place.
    """
    import os

    from .outfolder.atomic import write_atomic
    from .scene.load import read_scene, read_text, refined_moves
    from .snap import rewrite, snap_keys

    if in_place and out_file is not None and os.path.abspath(out_file) != os.path.abspath(scene):
        raise click.UsageError("give -o or --in-place, not both")
    if not in_place and out_file is None:
        raise click.UsageError("give -o FIXED.yaml (or --in-place to overwrite SCENE)")
    target = scene if in_place else str(out_file)
    if not in_place and os.path.exists(target):
        if os.path.abspath(target) == os.path.abspath(scene):
            raise click.UsageError(f"{target} is the input; use --in-place to overwrite it")
        if not force:
            raise click.UsageError(f"{target} exists; use --force to overwrite it")
    try:
        text = read_text(scene)
        loaded = read_scene(scene, text)
        keys, moves = snap_keys(loaded.scene)
        refused = refined_moves(loaded.scene, moves)
        if refused:
            raise InbetweenError(refused)
        new_text = rewrite(text, loaded.source, loaded.scene, keys)
        write_atomic(target, new_text.encode("utf-8"))
    except InbetweenError as err:
        _fail(err)
    if not quiet:
        for m in moves:
            click.echo(
                f"{m.curve} t={m.t:g}: moved {m.cvs} CV{'s' if m.cvs != 1 else ''} by up to {m.largest:.3g} ({m.parts} constraint part{'s' if m.parts != 1 else ''})",
                err=True,
            )
        click.echo(
            f"{'nothing moved' if not moves else _count(len(moves), 'key') + ' moved'}; wrote {target}",
            err=True,
        )


@main.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    "out_file",
    required=True,
    type=click.Path(dir_okay=False),
    help="The PNG file to write.",
)
@click.option(
    "--frames",
    "frames",
    default=None,
    metavar="A:B",
    help="Only frames A..B (inclusive) of the scene's range.",
)
@click.option(
    "--every",
    type=click.IntRange(1),
    default=1,
    show_default=True,
    help="Every Nth frame of the range, from its first.",
)
@click.option("--cols", type=click.IntRange(1, 1000), default=6, show_default=True, help="Cells per row.")
@click.option(
    "--cell-width",
    type=click.IntRange(16, 4096),
    default=240,
    show_default=True,
    help="Width of a cell's picture in pixels; its height keeps the canvas's aspect.",
)
@click.option(
    "--onion",
    type=click.IntRange(0, 100),
    default=0,
    show_default=True,
    help="Ghost the N drawings before (red) and after (blue) each frame's.",
)
@click.option(
    "--overlay",
    is_flag=True,
    help="Draw the review overlay in each cell: ticks and crosses, gaps in px, angles, area in % of A0, a legend.",
)
@_samples_option
@_repair_option
@_limit_option
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
@_raster_option
def sheet(
    scene: str,
    out_file: str,
    frames: str | None,
    every: int,
    cols: int,
    cell_width: int,
    onion: int,
    overlay: bool,
    samples: int,
    repair: bool,
    limit: tuple[str, ...],
    force: bool,
    quiet: bool,
) -> None:
    """Draw SCENE's frames (or every Nth) on one contact sheet, a PNG of labelled cells.

    Each cell is labelled with its frame number, and a "key" badge marks a frame whose
    drawing time is a key time of some curve. With --overlay the title names each
    constraint's verdict. With --repair the cells are drawn from the repaired CVs, as a
    render with --repair draws its frames. Exit status 0 when the sheet is written (a
    violated constraint does not change it), 2 for invalid input or output that cannot
    be written. An existing file is never overwritten without --force.
    """
    import os

    from .limits import LimitExceeded, exceeded
    from .outfolder.atomic import write_atomic
    from .pipeline import RenderPlan, check, overlay_plan, plan
    from .review import sheet as contact
    from .scene.load import read_scene
    from .timeline import compile_scene

    first, last = _frames_option(frames)
    limits = _limits(limit)
    if os.path.exists(out_file):
        if os.path.abspath(out_file) == os.path.abspath(scene):
            raise click.UsageError(f"{out_file} is the input scene")
        if not force:
            raise click.UsageError(f"{out_file} exists; use --force to overwrite it")
    try:
        loaded = read_scene(scene, limits=limits)
        s = loaded.scene
        span = _frame_span(s, first, last, frames, "drawing")
        if span is None:
            lo, hi = s.timing.frames
            raise click.BadParameter(
                f"{frames!r} selects no frame of the scene's range {lo}:{hi}", param_hint="--frames"
            )
        job = plan(s, first, last, (), limits=limits)
        job = RenderPlan(job.frames[::every], job.times[::every], ())
        count = int(job.frames.shape[0])
        grid = contact.layout(count, cols, (s.canvas.width, s.canvas.height), cell_width, title=True)
        if grid.width * grid.height > limits.pixels:
            what = f"pixels in the sheet ({grid.width:,} × {grid.height:,})"
            raise LimitExceeded(exceeded(what, grid.width * grid.height, limits.pixels, "pixels"))
        title = f"{os.path.basename(scene)}: frames {span[0]}-{span[1]}"
        title += f", every {every}" if every > 1 else ""
        title += f", onion skin {onion} (before red, after blue)" if onion else ""
        title += ", repaired" if repair else ""
        rig = compile_scene(s)
        annotate: Any = None
        if overlay or repair:
            checked = check(s, scene, job, samples, rig, repair=repair)
            rig = checked.rig or rig  # with --repair, the cells are drawn from the repaired CVs
        if overlay:
            review = overlay_plan(s, checked, job, rig)
            times = job.times

            def mark(frame: Any, i: int) -> Any:
                return review.annotate(frame, i, float(times[i]), rig)

            annotate = mark
            verdicts = "; ".join(f"{c.name} {c.verdict}" for c in checked.report.constraints)
            title += f"; {verdicts}" if verdicts else ""
        from .surface.wire import with_wireframes

        drawn, rig = with_wireframes(s, rig)  # a surface is drawn as its iso-lines
        cells = contact.cells(drawn, rig, job.frames, job.times, onion, annotate=annotate)
        write_atomic(out_file, contact.encode_png(contact.contact_sheet(cells, grid, title)))
    except InbetweenError as err:
        _fail(err)
    if not quiet:
        click.echo(
            f"wrote {out_file}: {_count(count, 'frame')} in {grid.rows} × {grid.cols} cells, {grid.width} × {grid.height} pixels",
            err=True,
        )


@main.command()
@click.argument("scene", type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    "out_file",
    required=True,
    type=click.Path(dir_okay=False),
    help="The mesh to write: .obj, .glb (glTF binary) or .stl, by extension.",
)
@click.option(
    "--u-samples",
    type=click.IntRange(2, 100_000),
    default=None,
    help="N parameters per curve, uniform over [0, segments]  [default: 16 per segment, +1 if open]",
)
@click.option(
    "--t-samples",
    type=click.IntRange(2, 100_000),
    default=None,
    help="M times, uniform from the curve's first to its last key  [default: one per frame]",
)
@click.option(
    "--curves", default=None, metavar="A,B", help="Only these curves  [default: every curve with 2+ keys]"
)
@click.option(
    "--preview", type=click.Path(dir_okay=False), default=None, help="Also draw a shaded PNG of the mesh."
)
@click.option(
    "--view",
    default="35,25",
    show_default=True,
    metavar="AZ,EL",
    help="The preview's azimuth, elevation (degrees).",
)
@click.option("--force", is_flag=True, help="Overwrite existing output files.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
def sweep(
    scene: str,
    out_file: str,
    u_samples: int | None,
    t_samples: int | None,
    curves: str | None,
    preview: str | None,
    view: str,
    force: bool,
    quiet: bool,
) -> None:
    """Write the surfaces swept by SCENE's curves: keys are cross-sections, time the sweep.

    Each selected curve's surface S(u, t) is sampled on an M × N grid (t outer, u
    inner) with normals from the exact partial derivatives. 2D CVs (x, y) at time t
    become (x, y, t). Exit status 0 when written, 2 for invalid input or output that
    cannot be written (then nothing is written). Existing files are never
    overwritten without --force.
    """
    import os

    from .outfolder.atomic import write_atomic
    from .scene.load import read_scene
    from .surface import build, mesh
    from .surface import preview as shaded

    suffix = os.path.splitext(out_file)[1].lower()
    if suffix not in mesh.FORMATS:
        raise click.BadParameter(
            f"{out_file!r}: expected a name ending in {', '.join(mesh.FORMATS)}", param_hint="-o"
        )
    az, el = _view_option(view)
    names = None
    if curves is not None:
        names = [c.strip() for c in curves.split(",")]
        if not all(names):
            raise click.BadParameter(f"{curves!r}: expected curve names A,B,...", param_hint="--curves")
    targets = [out_file] + ([preview] if preview else [])
    if preview and os.path.abspath(preview) == os.path.abspath(out_file):
        raise click.UsageError("--preview and -o name the same file")
    for target in targets:
        if os.path.exists(target):
            if os.path.abspath(target) == os.path.abspath(scene):
                raise click.UsageError(f"{target} is the input scene")
            if not force:
                raise click.UsageError(f"{target} exists; use --force to overwrite it")
    try:
        loaded = read_scene(scene)
        surfaces = build.surfaces(loaded, names, u_samples, t_samples)
        data = mesh.encode(surfaces, suffix)
        picture = shaded.picture(surfaces, azimuth=az, elevation=el) if preview else None
        write_atomic(out_file, data)
        if preview and picture is not None:
            write_atomic(preview, picture)
    except InbetweenError as err:
        _fail(err)
    if not quiet:
        for s in surfaces:
            m, n = s.t.shape[0], s.u.shape[0]
            note = f", {s.fallback} normals from faces (degenerate tangents)" if s.fallback else ""
            click.echo(f"{s.name}: {m} × {n} vertices, {s.faces.shape[0]} triangles{note}", err=True)
        click.echo(f"wrote {out_file}" + (f" and {preview}" if preview else ""), err=True)


@main.command("surfaces")
@click.argument("scene", type=click.Path(dir_okay=False))
@click.option(
    "-o", "--output", "out_dir", required=True, type=click.Path(file_okay=False), help="Folder to write."
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["obj", "glb", "stl"]),
    default="obj",
    show_default=True,
    help="Mesh format of frame_NNNN files.",
)
@click.option(
    "--samples",
    type=click.IntRange(1, 10_000),
    default=None,
    help="Mesh samples per segment in u and v (+1 where open)  [default: 8]",
)
@click.option("--frames", "frames", default=None, metavar="A:B", help="Only frames A..B (inclusive).")
@click.option("--preview", is_flag=True, help="Also draw every frame as a shaded frame_NNNN.png.")
@click.option(
    "--view",
    default="35,25",
    show_default=True,
    metavar="AZ,EL",
    help="The preview's azimuth, elevation (degrees).",
)
@click.option("--strict", is_flag=True, help="Exit 1 unless every surface constraint is guaranteed.")
@click.option("--force", is_flag=True, help="Overwrite existing files in DIR.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
def surfaces_command(
    scene: str,
    out_dir: str,
    fmt: str,
    samples: int | None,
    frames: str | None,
    preview: bool,
    view: str,
    strict: bool,
    force: bool,
    quiet: bool,
) -> None:
    """Write SCENE's animated surfaces: one mesh per frame, areas, volumes and ties.

    Every frame's surfaces go to DIR/frame_NNNN.obj (or .glb, .stl), and
    DIR/surfaces.json holds each surface's area (and enclosed volume) per frame and
    each surface constraint's criteria and verdict; --preview adds a shaded
    DIR/frame_NNNN.png per frame. Exit status 0 when written; 1
    when a surface constraint is violated (or, with --strict, not guaranteed); 2
    for invalid input or output that cannot be written (then nothing is written).
    """
    import os

    from .outfolder.atomic import ensure_dir, write_atomic
    from .scene.load import read_scene
    from .surface import frames as animated

    first, last = _frames_option(frames)
    az, el = _view_option(view)
    try:
        loaded = read_scene(scene)
        result = animated.build(loaded, "." + fmt, samples, first, last, (az, el) if preview else None)
        existing = sorted(n for n in result.files if os.path.exists(os.path.join(out_dir, n)))
        if existing and not force:
            raise click.UsageError(
                f"{os.path.join(out_dir, existing[0])} exists; use --force to overwrite it"
            )
        ensure_dir(out_dir)
        for name, data in result.files.items():
            write_atomic(os.path.join(out_dir, name), data)
    except InbetweenError as err:
        _fail(err)
    if not quiet:
        for name, m in result.measures.items():
            nu, nv = result.grids[name]
            line = f"{name}: {nu} × {nv} vertices, area {m.area.min():.6g}..{m.area.max():.6g}"
            if m.volume is not None:
                line += f", volume {m.volume.min():.6g}..{m.volume.max():.6g}"
            click.echo(line + " (measured)", err=True)
        for r in result.ties:
            click.echo(
                f"{r.name}: {r.verdict} (max residual {r.max_residual:.3g}, tolerance {r.tolerance:.3g})",
                err=True,
            )
        click.echo(
            f"wrote {_count(result.frames.size, 'frame')} and {animated.SUMMARY} to {out_dir}", err=True
        )
    bad = [
        r
        for r in result.ties
        if r.verdict in ("violated", "broken-at-keys") or (strict and r.verdict != "guaranteed")
    ]
    sys.exit(EXIT_CONSTRAINT if bad else EXIT_OK)


def _times_option(value: str | None) -> list[float] | None:
    if value is None:
        return None
    try:
        times = [float(v) for v in value.split(",")]
    except ValueError:
        raise click.BadParameter(
            f"{value!r}: expected key times T,T,..., e.g. 0,12,24", param_hint="--at"
        ) from None
    if not all(abs(t) < 1e9 for t in times):
        raise click.BadParameter(f"{value!r}: key times are finite numbers", param_hint="--at")
    return times


@main.command("fix")
@click.argument("scene", type=click.Path(dir_okay=False, exists=False))
@click.option(
    "-o",
    "--output",
    "out_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="The fixed scene file to write.",
)
@click.option("--in-place", is_flag=True, help="Overwrite SCENE itself.")
@click.option("--dry-run", is_flag=True, help="Print the edits and the new verdicts; write nothing.")
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors.")
def fix(scene: str, out_file: str | None, in_place: bool, dry_run: bool, force: bool, quiet: bool) -> None:
    """Make SCENE's constraints guaranteed where the theorem allows, in one go.

    Copies T/C/B/ease values between attached curves, inserts the keys one lacks,
    switches non-linear methods to tcb, then snaps the keys; prints every edit and
    the new verdicts. Keeps the input's comments and layout. Edits that conflict
    are not made. Exit status as validate's, on the fixed scene.
    """
    import os

    from .fix import plan_fix
    from .outfolder.atomic import write_atomic
    from .pipeline import check, plan
    from .scene.load import read_scene, read_text

    if in_place and out_file is not None and os.path.abspath(out_file) != os.path.abspath(scene):
        raise click.UsageError("give -o or --in-place, not both")
    if not in_place and out_file is None and not dry_run:
        raise click.UsageError("give -o FIXED.yaml (or --in-place to overwrite SCENE, or --dry-run)")
    target = scene if in_place or out_file is None else str(out_file)
    if not dry_run and not in_place and os.path.exists(target):
        if os.path.abspath(target) == os.path.abspath(scene):
            raise click.UsageError(f"{target} is the input; use --in-place to overwrite it")
        if not force:
            raise click.UsageError(f"{target} exists; use --force to overwrite it")
    try:
        text = read_text(scene)
        loaded = read_scene(scene, text)
        planned = plan_fix(text, scene, loaded.scene, loaded.source)
        fixed = read_scene(target, planned.text)
        report = check(fixed.scene, target, plan(fixed.scene, formats=())).report
        if not dry_run:
            write_atomic(target, planned.text.encode("utf-8"))
    except InbetweenError as err:
        _fail(err)
    if not quiet:
        for e in planned.edits:
            click.echo(e.text(), err=True)
        for c in planned.conflicts:
            click.echo(f"not edited: {', '.join(c.constraints)}: {c.why}", err=True)
        done = "would write" if dry_run else "wrote"
        click.echo(
            f"{len(planned.edits) or 'no'} edit{'s' if len(planned.edits) != 1 else ''}; {done} {target}",
            err=True,
        )
        for line in _table(report) if report.constraints else []:
            click.echo(line, err=True)
    sys.exit(_exit_code(report, False))


@main.command("import")
@click.argument("drawings", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option(
    "-o",
    "--output",
    "out_file",
    type=click.Path(dir_okay=False),
    default=None,
    help="The scene file to write.",
)
@click.option("--at", "at", default=None, metavar="T,T,...", help="Key times, in layer (or file) order.")
@click.option(
    "--fps",
    type=click.FloatRange(min=0, min_open=True, max=1e6),
    default=None,
    help="Frames per second [24].",
)
@click.option(
    "--into",
    "into",
    type=click.Path(dir_okay=False),
    default=None,
    help="Replace the keys of the imported curves in this scene, keeping everything else.",
)
@click.option("--in-place", is_flag=True, help="With --into: overwrite that scene itself.")
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
@_limit_option
@click.option("-q", "--quiet", is_flag=True, help="Print nothing but errors and warnings.")
def import_(
    drawings: tuple[str, ...],
    out_file: str | None,
    at: str | None,
    fps: float | None,
    into: str | None,
    in_place: bool,
    force: bool,
    limit: tuple[str, ...],
    quiet: bool,
) -> None:
    """Make a scene from key drawings: SVG files (one Inkscape layer per key, or one file per key).

    \b
    Keys: each top-level Inkscape layer of one file (hidden ones too), its time from
    the label (12, t=12, frame 12); or each file, its time from the last number in its
    name (ball_012.svg is t=12); --at gives the times in layer (or file) order instead.
    Curves are matched across keys by name: the element's inkscape:label (its name in
    Inkscape's Objects panel), else its id; each further subpath is NAME-2, NAME-3, ...
    Keys with different node counts are refined exactly (the drawing is unchanged) and
    closed curves aligned in start and direction, so every key has the same CVs.

    With --into SCENE the keys of the imported curves are replaced and everything else
    is kept (constraints, other curves, comments; each key's tension, continuity, bias
    and easing where the time matches); new curves are added. The drawings are never
    overwritten; an existing output file only with --force (SCENE itself with --in-place).
    See docs/import.md.
    """
    import os

    from .drawing import read_drawings
    from .importer import import_drawings, merge_into, scene_text, schema_reference
    from .outfolder.atomic import write_atomic
    from .scene.load import read_scene, read_text

    times = _times_option(at)
    limits = _limits(limit)
    if into is None:
        if in_place:
            raise click.UsageError("--in-place needs --into SCENE")
        if out_file is None:
            raise click.UsageError("give -o SCENE.yaml (or --into SCENE --in-place)")
        target = out_file
    else:
        if fps is not None:
            raise click.UsageError("--fps is for a new scene; with --into the scene's timing is kept")
        if in_place and out_file is not None and os.path.abspath(out_file) != os.path.abspath(into):
            raise click.UsageError("give -o or --in-place, not both")
        if not in_place and out_file is None:
            raise click.UsageError("give -o NEW.yaml (or --in-place to overwrite SCENE)")
        target = into if in_place else str(out_file)
        if not in_place and os.path.abspath(target) == os.path.abspath(into):
            raise click.UsageError(f"{target} is the scene given to --into; use --in-place to overwrite it")
    for path in drawings:
        if os.path.abspath(path) == os.path.abspath(target):
            raise click.UsageError(f"{target} is an input drawing; it is never overwritten")
    if not in_place and os.path.exists(target) and not force:
        raise click.UsageError(f"{target} exists; use --force to overwrite it")
    try:
        read = read_drawings(drawings, at=times, limits=limits)
        imported = import_drawings(read)
        notes = list(imported.notes)
        if into is None:
            text = scene_text(imported, drawings, 24.0 if fps is None else fps, schema_reference(target))
        else:
            old_text = read_text(into, limits.file_size)
            loaded = read_scene(into, old_text, limits)
            text, more = merge_into(old_text, loaded.scene, into, imported)
            notes += more
        read_scene(target, text, limits)  # what is written reads back as a valid scene
        for warning in read.warnings + notes:
            click.echo(f"warning: {warning}", err=True)
        write_atomic(target, text.encode("utf-8"))
    except InbetweenError as err:
        _fail(err)
    except OSError as err:
        _fail(InbetweenError(f"{target}: {err.strerror or err}"))
    if not quiet:
        for curve in imported.curves.values():
            click.echo(curve.summary())
        n = len(read.keys)
        click.echo(f"wrote {target}: {len(imported.curves)} curves, {n} key{'s' if n != 1 else ''}", err=True)


@main.group()
def report() -> None:
    """Work with constraint reports (report.json)."""


@report.command("merge")
@click.argument("dirs", nargs=-1, required=True, type=click.Path(file_okay=False, exists=True))
@click.option(
    "-o",
    "--output",
    "out_dir",
    type=click.Path(file_okay=False),
    default=None,
    help="Write report.json and report.md here.",
)
@_strict_option
@click.option(
    "--force", is_flag=True, help="Overwrite report files in the folder that this tool did not write."
)
def report_merge(dirs: tuple[str, ...], out_dir: str | None, strict: bool, force: bool) -> None:
    """Combine the partial reports of shards into one.

    Each DIR gives its shards' reports (report.shard-K-of-N.json), or else its
    report.json; shards may share a folder. All N shards of a job must be there, of
    the same scene (by content). The result is the report a single run over all their
    frames writes. Printed to stdout as JSON, or written to OUT with -o (which may be
    the shards' folder). Exit status as for render.
    """
    from pydantic import ValidationError

    from .outfolder.manifest import OutputFolder, sha256
    from .pipeline import find_reports
    from .report import Report, merge, to_json, to_markdown

    reports = []
    for d in dirs:
        try:
            paths = find_reports(d)
        except OSError as err:
            _fail(InbetweenError(str(err)))
        for path in paths:
            try:
                with open(path, encoding="utf-8") as fh:
                    reports.append(Report.model_validate_json(fh.read()))
            except OSError as err:
                _fail(InbetweenError(f"{path}: {err.strerror or err}"))
            except ValidationError as err:
                first = err.errors()[0]
                loc = ".".join(str(x) for x in first["loc"])
                where = f"{loc}: " if loc else ""
                _fail(InbetweenError(f"{path}: not a report of this tool: {where}{first['msg']}"))
    try:
        merged = merge(reports)
    except ValueError as err:
        raise click.UsageError(f"cannot merge: {err}") from None
    text = to_json(merged)
    if out_dir is None:
        click.echo(text, nl=False)
    else:
        try:
            with OutputFolder(out_dir, merged.scene_sha256, force) as out:
                out.claim(["report.json", "report.md"])
                out.write("report.json", text.encode("utf-8"), sha256(text.encode()))
                out.write("report.md", to_markdown(merged).encode("utf-8"), sha256(text.encode()))
        except InbetweenError as err:
            _fail(err)
        for line in _table(merged):
            click.echo(line, err=True)
    sys.exit(_exit_code(merged, strict))


@main.command()
@click.option("--report", "which", flag_value="report", help="The report.json schema instead.")
def schema(which: str | None) -> None:
    """Print the scene file's JSON Schema (or, with --report, report.json's)."""
    from .report import report_schema_text
    from .scene.schema import scene_schema_text

    click.echo(report_schema_text() if which == "report" else scene_schema_text(), nl=False)


def run(argv: list[str] | None = None) -> Any:
    """Entry point for tests: run the CLI without exiting the interpreter."""
    return main.main(args=argv, prog_name="inbetween", standalone_mode=False)
