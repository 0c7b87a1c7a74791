"""The constraint report: a pydantic model (``schemas/report.schema.json``), JSON and Markdown.

Built from :class:`~.constraints.check.ConstraintResult` objects; no I/O here.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from .constraints.check import ConstraintResult, PartResult
from .constraints.verdict import CRITERIA, Verdict, combine, decide, headline

#: A px residual below this is not visible in a PNG frame (a quarter pixel).
VISIBLE_PX = 0.25


class _Out(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class CriterionReport(_Out):
    """One association criterion: pass or fail, why (in plain words, then the math), and what to do."""

    ok: bool
    reason: str = Field(description="Why it holds or fails, in plain words: curves, keys, px, degrees.")
    detail: str | None = Field(
        None,
        description="The math behind the reason: the formula or linear map, the support CVs, the citation "
        "of docs/theory.md (null when there is none).",
    )
    fix: str | None = Field(None, description="What to do about it, when it fails (else null).")


class KeyReport(_Out):
    """The key where the residual is largest."""

    t: float
    residual: float


class Series(_Out):
    """A part's residual on every output frame measured, in the part's unit."""

    frames: list[int]
    residual: list[float]


class BoundReport(_Out):
    """The largest residual over every time of the scene's range, in the part's unit."""

    value: float = Field(description="The bound ε: the residual never exceeds it on [t0, t1].")
    t: float = Field(description="A time where the bound is reached.")
    exact: bool = Field(
        description="true: no time of [t0, t1] exceeds it: the exact maximum over continuous time "
        "(polynomial extrema), or, for a guaranteed part, the measured round-off of a residual the "
        "theorem makes 0; false: the largest sampled residual (angles, inside/outside, clamped "
        "curves, ...)."
    )
    t0: float = Field(description="First time of the range the bound covers (the scene's first drawing).")
    t1: float = Field(description="Last time of that range (the scene's last drawing).")


class RepairReport(_Out):
    """What ``--repair`` did for a violated part."""

    max_correction: float = Field(
        description="Largest move of one CV of the part's curves over the scene's frames, in px."
    )
    frame: int = Field(description="The first frame showing that move.")
    residual_after: float = Field(description="The largest residual on the output frames after repair.")
    moves: list[float] = Field(
        default_factory=list,
        description="The largest move of one CV of the part's curves at each frame of the part's series, in px.",
    )
    failed: str | None = Field(
        None, description="Why the part is still violated after repair (null when it is repaired)."
    )


class PartReport(_Out):
    """A primitive part of a constraint."""

    label: str
    kind: str
    verdict: Verdict
    criteria: dict[str, CriterionReport] = Field(description="linear, keys, conformity, unique.")
    max_residual: float = Field(description="Largest residual over frames and samples.")
    worst_frame: int = Field(
        description="The output frame with the largest residual (the earliest among equals)."
    )
    frame_residual: float = Field(description="The residual at worst_frame.")
    worst_t: float = Field(description="Time of the largest residual (a frame's drawing or a sample).")
    worst_between: KeyReport | None = Field(
        description="The largest residual and its time when that is a sample between frames, else null."
    )
    worst_key: KeyReport
    tolerance: float
    unit: str = Field(description="px, degrees, % of A₀ or relative.")
    note: str | None = Field(None, description="What the figure needs besides its unit (an area's A₀).")
    visible: bool | None = Field(
        None, description="px parts: whether the largest residual is a quarter pixel or more; else null."
    )
    bound: BoundReport | None = Field(
        None, description="The part's bound over the scene's time range (null in reports without one)."
    )
    series: Series
    repair: RepairReport | None = Field(
        None, description="What --repair did, for a part it moved (null without --repair or when not needed)."
    )


class ConstraintReport(_Out):
    """One constraint of the scene; figures are those of its worst part."""

    name: str
    kind: str
    verdict: Verdict
    headline: str = Field(
        description="The part the figures are from: the worst in an animator's unit (px, degrees, % of A₀), "
        "else the worst."
    )
    max_residual: float
    worst_frame: int
    frame_residual: float
    worst_t: float
    worst_between: KeyReport | None
    tolerance: float
    unit: str
    visible: bool | None = Field(None, description="The headline part's visible.")
    parts: list[PartReport]


class Summary(_Out):
    """Counts of verdicts."""

    total: int
    guaranteed: int
    observed: int
    repaired: int = Field(
        0, description="Constraints whose violated parts --repair brought within tolerance."
    )
    violated: int
    broken_at_keys: int = Field(alias="broken-at-keys")


class Report(_Out):
    """``report.json``: every constraint's verdict, criteria and measured residuals."""

    model_config = ConfigDict(
        title="inbetween constraint report", json_schema_extra={"$id": "report.schema.json"}
    )

    inbetween_report: Literal[1] = 1
    scene: str = Field(description="The scene file, as given on the command line.")
    scene_sha256: str = Field(
        pattern="^[0-9a-f]{64}$",
        description="SHA-256 of the scene's content and the tool version: the same scene "
        "however its path is spelled; `report merge` refuses shards whose hashes differ.",
    )
    frames: tuple[int, int] = Field(description="First and last frame measured.")
    canvas: tuple[int, int] | None = Field(None, description="Canvas width and height, in px.")
    fps: float = Field(gt=0, description="Frames per second of the scene (timing.fps).")
    samples: int = Field(description="Extra times measured between consecutive drawings.")
    shard: str | None = Field(
        None,
        pattern="^[1-9][0-9]*/[1-9][0-9]*$",
        description="K/N when this is the partial report of shard K of N.",
    )
    summary: Summary
    constraints: list[ConstraintReport]


def clean(x: float) -> float:
    """A measured number without its arithmetic noise: 12 significant digits (``0.0008``)."""
    return float(f"{x:.12g}") if math.isfinite(x) else x


def _visible(unit: str, residual: float) -> bool | None:
    return residual >= VISIBLE_PX if unit == "px" else None


def _worst_frame(series: Series) -> tuple[int, float]:
    """The earliest frame with the largest residual (NaN the largest), and that residual."""
    best = -1
    for i, r in enumerate(series.residual):
        if best < 0 or (
            not math.isnan(series.residual[best]) and (r > series.residual[best] or math.isnan(r))
        ):
            best = i
    return (series.frames[best], series.residual[best]) if best >= 0 else (0, 0.0)


def part_report(p: PartResult) -> PartReport:
    """Report of one part."""
    frames = [] if p.frame_numbers is None else [int(f) for f in p.frame_numbers]
    series = Series(frames=frames, residual=[clean(float(r)) for r in p.frame_residuals][: len(frames)])
    worst_frame, frame_residual = _worst_frame(series) if frames else (p.worst_frame, clean(p.frame_residual))
    max_residual = clean(p.max_residual)
    return PartReport(
        label=p.label,
        kind=p.kind,
        verdict=p.verdict,
        criteria={
            k: CriterionReport(
                ok=p.criteria[k].ok,
                reason=p.criteria[k].reason,
                detail=p.criteria[k].detail,
                fix=p.criteria[k].fix,
            )
            for k in CRITERIA
        },
        max_residual=max_residual,
        worst_frame=worst_frame,
        frame_residual=frame_residual,
        worst_t=p.worst_t,
        worst_between=None if p.between_t is None else KeyReport(t=p.between_t, residual=max_residual),
        worst_key=KeyReport(t=p.worst_key_t, residual=clean(p.worst_key_residual)),
        tolerance=clean(p.tolerance),
        unit=p.unit,
        note=p.note or None,
        visible=_visible(p.unit, max_residual),
        bound=None
        if p.bound is None
        else BoundReport(
            value=clean(p.bound.value), t=p.bound.t, exact=p.bound.exact, t0=p.span[0], t1=p.span[1]
        ),
        series=series,
        repair=None
        if p.repair is None
        else RepairReport(
            max_correction=clean(p.repair.max_correction),
            frame=p.repair.frame,
            residual_after=max(series.residual, default=0.0),
            moves=[] if p.moves is None else [clean(float(m)) for m in p.moves][: len(frames)],
            failed=p.repair.failed or None,
        ),
    )


def _decided(p: PartReport) -> float:
    """The residual a part's verdict is decided on: its exact bound when it has one."""
    if p.bound is not None and p.bound.exact:
        return max(p.max_residual, p.bound.value)
    return p.max_residual


def merge_bounds(bounds: list[BoundReport | None]) -> BoundReport | None:
    """The shards' bounds as one run's: the largest value (earliest on ties), exact if all are."""
    given = [b for b in bounds if b is not None]
    if not given:
        return None
    best = max(given, key=lambda b: (b.value, -b.t))
    return best.model_copy(update={"exact": all(b.exact for b in given)})


def bound_text(p: PartReport) -> str | None:
    """``stays within A₀ ± 0.2 % of A₀ for every t in [0, 48]`` (exact bounds only)."""
    b = p.bound
    if b is None or not b.exact:
        return None
    eps = f"{_g(b.value)} {p.unit}"
    every = f"for every t in [{b.t0:g}, {b.t1:g}] (largest at t={b.t:g})"
    if p.kind == "area":
        return f"stays within A₀ ± {eps} {every}"
    if p.kind == "point":
        return f"within {eps} of each other {every}"
    if p.kind == "distance":
        return f"stays within δ ± {eps} {every}"
    if p.kind == "derivative":
        return f"derivatives within {eps} of each other {every}"
    return f"residual within {eps} {every}"


def repair_text(p: PartReport) -> str | None:
    """``moved CVs by up to 23.6 px (frame 39); after: 0.005 % of A₀ at most`` (``--repair`` only)."""
    r = p.repair
    if r is None:
        return None
    moved = f"moved CVs by up to {_g(r.max_correction)} px (frame {r.frame})"
    if r.failed:
        return f"{moved}, not enough: {r.failed}"
    return f"{moved}; after: {_g(r.residual_after)} {p.unit} at most on the frames"


def constraint_report(
    base: ConstraintReport | None, parts: list[PartReport], **fields: object
) -> ConstraintReport:
    """A constraint's report: its verdict from its parts, its figures from the headline part."""
    top = headline(parts)
    values = {
        "verdict": combine(q.verdict for q in parts),
        "headline": top.label,
        "max_residual": top.max_residual,
        "worst_frame": top.worst_frame,
        "frame_residual": top.frame_residual,
        "worst_t": top.worst_t,
        "worst_between": top.worst_between,
        "tolerance": top.tolerance,
        "unit": top.unit,
        "visible": top.visible,
        "parts": parts,
    }
    if base is not None:
        return base.model_copy(update=values)
    return ConstraintReport(**fields, **values)


def summarize(verdicts: list[str]) -> Summary:
    """Counts of each verdict."""
    return Summary(
        total=len(verdicts),
        guaranteed=verdicts.count("guaranteed"),
        observed=verdicts.count("observed"),
        repaired=verdicts.count("repaired"),
        violated=verdicts.count("violated"),
        broken_at_keys=verdicts.count("broken-at-keys"),
    )


def build_report(
    scene: str,
    frames: tuple[int, int],
    samples: int,
    results: list[ConstraintResult],
    shard: str | None = None,
    *,
    fps: float,
    scene_sha256: str,
    canvas: tuple[int, int] | None = None,
) -> Report:
    """The report of a checked scene (``shard`` is ``"K/N"`` for one shard's part)."""
    constraints = [
        constraint_report(None, [part_report(p) for p in r.parts], name=r.name, kind=r.kind) for r in results
    ]
    return Report(
        scene=scene,
        scene_sha256=scene_sha256,
        frames=frames,
        canvas=canvas,
        fps=fps,
        samples=samples,
        shard=shard,
        summary=summarize([c.verdict for c in constraints]),
        constraints=constraints,
    )


def to_json(report: Report) -> str:
    """``report.json`` text (stable key order, one trailing newline)."""
    return json.dumps(report.model_dump(mode="json", by_alias=True), indent=2, ensure_ascii=False) + "\n"


def summary_line(s: Summary) -> str:
    """``3 constraints: 1 guaranteed, 1 observed, 1 violated, 0 broken-at-keys``."""
    noun = "constraint" if s.total == 1 else "constraints"
    repaired = f"{s.repaired} repaired, " if s.repaired else ""
    return f"{s.total} {noun}: {s.guaranteed} guaranteed, {s.observed} observed, {repaired}{s.violated} violated, {s.broken_at_keys} broken-at-keys"


def _g(x: float) -> str:
    return f"{x:.3g}"


def first_failure(p: PartReport) -> str | None:
    """The reason of the first failing criterion, if any."""
    for name in CRITERIA:
        c = p.criteria[name]
        if not c.ok:
            return f"{name}: {c.reason}"
    return None


def failures(p: PartReport) -> list[tuple[str, str, str | None, str | None]]:
    """Every failing criterion: ``(name, reason, detail, fix)``, in :data:`CRITERIA` order."""
    return [
        (n, p.criteria[n].reason, p.criteria[n].detail, p.criteria[n].fix)
        for n in CRITERIA
        if not p.criteria[n].ok
    ]


def verdict_text(
    verdict: str, visible: bool | None, residual: float, unit: str, canvas: Sequence[int] | None
) -> str:
    """``violated``, or ``violated, not visible at 640×480: 0.03 px`` under a quarter pixel."""
    if verdict == "violated" and visible is False and canvas is not None:
        return f"violated, not visible at {canvas[0]}×{canvas[1]}: {_g(residual)} {unit}"
    return verdict


def frame_ranges(series: Series, tolerance: float, unit: str) -> list[str]:
    """Runs of consecutive frames over tolerance: ``frames 9–18, worst 14: 19.4 px``."""
    runs: list[list[int]] = []
    for i, (f, r) in enumerate(zip(series.frames, series.residual, strict=True)):
        if not r <= tolerance:
            if runs and series.frames[runs[-1][-1]] == f - 1:
                runs[-1].append(i)
            else:
                runs.append([i])
    out = []
    for run in runs:
        top = run[0]
        for i in run:
            if series.residual[i] > series.residual[top]:
                top = i
        lo, hi = series.frames[run[0]], series.frames[run[-1]]
        shown = f"{_g(series.residual[top])} {unit}"
        if lo == hi:
            out.append(f"frame {lo}: {shown}")
        else:
            out.append(f"frames {lo}–{hi}, worst {series.frames[top]}: {shown}")
    return out


def where_text(p: PartReport | ConstraintReport) -> str:
    """``19.4 px at frame 14``, and ``, 19.5 px between frames at t=13.75`` when a sample is worse."""
    text = f"{_g(p.frame_residual)} {p.unit} at frame {p.worst_frame}"
    if p.worst_between is not None:
        text += f", worst between frames: {_g(p.worst_between.residual)} {p.unit} at t={p.worst_between.t:g}"
    return text


def to_markdown(report: Report) -> str:
    """``report.md``: a summary table, then every constraint with its parts, criteria and fixes."""
    lines = [
        f"# Constraint report: {report.scene}",
        "",
        f"Frames {report.frames[0]}–{report.frames[1]} at {report.fps:g} fps, "
        f"{report.samples} extra samples between drawings"
        + (f"; shard {report.shard} of the job." if report.shard else "."),
        "",
        f"**{summary_line(report.summary)}**",
        "",
    ]
    if report.constraints:
        lines += [
            "| constraint | kind | verdict | max residual | worst frame | tolerance |",
            "|---|---|---|---|---|---|",
        ]
        for c in report.constraints:
            shown = verdict_text(c.verdict, c.visible, c.max_residual, c.unit, report.canvas)
            lines.append(
                f"| {c.name} | {c.kind} | {shown} | {_g(c.max_residual)} {c.unit} | {c.worst_frame} | {_g(c.tolerance)} {c.unit} |"
            )
        lines.append("")
    for c in report.constraints:
        shown = verdict_text(c.verdict, c.visible, c.max_residual, c.unit, report.canvas)
        lines += [f"## {c.name} ({c.kind}): {shown}", ""]
        for p in c.parts:
            note = f"; {p.note}" if p.note else ""
            lines.append(
                f"- **{p.label}**: {verdict_text(p.verdict, p.visible, p.max_residual, p.unit, report.canvas)}; "
                f"{where_text(p)}; "
                f"worst key t={p.worst_key.t:g}: {_g(p.worst_key.residual)}; tolerance {_g(p.tolerance)} {p.unit}{note}"
            )
            bounded = bound_text(p)
            if bounded:
                lines.append(f"  - exact bound: {bounded}")
            repaired = repair_text(p)
            if repaired:
                lines.append(f"  - repair: {repaired}")
            over = frame_ranges(p.series, p.tolerance, p.unit)
            if over:
                lines.append(f"  - over tolerance: {'; '.join(over)}")
            for name in CRITERIA:
                crit = p.criteria[name]
                lines.append(f"  - {'pass' if crit.ok else 'FAIL'} {name}: {crit.reason}")
                if crit.detail:
                    lines.append(f"    - {crit.detail}")
                if crit.fix and not crit.ok:
                    lines.append(f"    - fix: {crit.fix}")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def report_schema_text() -> str:
    """``report.json``'s JSON Schema as stable, indented text (``make schemas``)."""
    schema = Report.model_json_schema(by_alias=True)
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def shard_of(report: Report) -> tuple[int, int] | None:
    """``(K, N)`` of a shard's partial report, else ``None``."""
    if report.shard is None:
        return None
    k, _, n = report.shard.partition("/")
    return int(k), int(n)


def _which(report: Report) -> str:
    """``shard 2/3 (frames 16-31)`` or ``frames 0-48``: a report among those merged."""
    span = f"frames {report.frames[0]}-{report.frames[1]}"
    return f"shard {report.shard} ({span})" if report.shard else span


def _same_scene(reports: list[Report]) -> None:
    """Refuse reports of different scenes (by content hash), fps or samples."""
    first = reports[0]
    for r in reports[1:]:
        if r.scene_sha256 != first.scene_sha256:
            raise ValueError(
                f"{_which(first)} and {_which(r)} were measured on different scenes "
                f"(scene_sha256 {first.scene_sha256[:12]}... and {r.scene_sha256[:12]}...): "
                "was the scene edited between shards, or rendered by another version?"
            )
        if r.fps != first.fps or r.samples != first.samples:
            raise ValueError(
                f"{_which(first)} and {_which(r)} differ in fps or samples "
                f"({first.fps:g} fps, {first.samples} samples and {r.fps:g} fps, {r.samples} samples)"
            )


def _all_shards(reports: list[Report]) -> None:
    """Refuse shards of N without all N of them, or with one given twice."""
    given: dict[int, list[int]] = {}
    for r in reports:
        kn = shard_of(r)
        if kn is not None:
            given.setdefault(kn[1], []).append(kn[0])
    problems = []
    for n, ks in sorted(given.items()):
        twice = sorted({k for k in ks if ks.count(k) > 1})
        missing = [k for k in range(1, n + 1) if k not in ks]
        for which, what in ((twice, "given twice"), (missing, "missing")):
            if which:
                listed = ", ".join(f"{k}/{n}" for k in which)
                problems.append(
                    f"shards {listed} are {what}" if len(which) > 1 else f"shard {listed} is {what}"
                )
    if problems:
        raise ValueError("; ".join(problems))


def merge(reports: list[Report]) -> Report:
    """Combine the reports of shards (or frame ranges) into the report of one run.

    The shards must be of the same scene (the same ``scene_sha256``, however the path
    was spelled) and constraints, with the same fps and samples; shard reports
    (``shard`` K/N) must come with all N of their shards, each once; and the frame
    ranges must tile a range without gaps or overlaps. The merged report names the
    scene as the first shard does. Criteria and the
    worst keys do not depend on the frames measured; each part's largest residual is
    the largest of the shards' (the earliest on ties, as in one run), and verdicts and
    the summary are decided again from those.

    Raises
    ------
    ValueError
        The reports do not fit together.
    """
    if not reports:
        raise ValueError("no reports to merge")
    _same_scene(reports)
    _all_shards(reports)
    ordered = sorted(reports, key=lambda r: r.frames[0])
    first = ordered[0]
    for prev, cur in zip(ordered, ordered[1:], strict=False):
        if cur.frames[0] != prev.frames[1] + 1:
            gap = "overlap" if cur.frames[0] <= prev.frames[1] else "leave a gap"
            raise ValueError(
                f"frames {prev.frames[0]}-{prev.frames[1]} and {cur.frames[0]}-{cur.frames[1]} {gap}"
            )
    for r in ordered[1:]:
        if [(c.name, c.kind, [p.label for p in c.parts]) for c in r.constraints] != [
            (c.name, c.kind, [p.label for p in c.parts]) for c in first.constraints
        ]:
            raise ValueError("reports of different constraints (was the scene changed between shards?)")
    constraints = []
    for ci, c in enumerate(first.constraints):
        parts = []
        for pi, p in enumerate(c.parts):
            candidates = [r.constraints[ci].parts[pi] for r in ordered]
            best = max(candidates, key=lambda q: (q.max_residual, -q.worst_t))
            series = Series(
                frames=[f for q in candidates for f in q.series.frames],
                residual=[v for q in candidates for v in q.series.residual],
            )
            worst_frame, frame_residual = _worst_frame(series) if series.frames else (best.worst_frame, 0.0)
            merged = p.model_copy(
                update={
                    "max_residual": best.max_residual,
                    "worst_frame": worst_frame,
                    "frame_residual": frame_residual,
                    "worst_t": best.worst_t,
                    "worst_between": best.worst_between,
                    "visible": best.visible,
                    "bound": merge_bounds([q.bound for q in candidates]),
                    "series": series,
                }
            )
            verdict = decide(merged.criteria, _decided(merged), merged.tolerance)
            repairs = [q.repair for q in candidates if q.repair is not None]
            if repairs:  # every shard repaired the whole range: the same moves; the frames' residuals
                after = max(r.residual_after for r in repairs)
                failed = next((r.failed for r in repairs if r.failed), None)
                moves = [m for r in repairs for m in r.moves]
                fix = repairs[0].model_copy(
                    update={"residual_after": after, "failed": failed, "moves": moves}
                )
                merged = merged.model_copy(update={"repair": fix})
                if failed is None and after <= merged.tolerance and verdict != "broken-at-keys":
                    verdict = "repaired"
            parts.append(merged.model_copy(update={"verdict": verdict}))
        constraints.append(constraint_report(c, parts))
    return Report(
        scene=first.scene,
        scene_sha256=first.scene_sha256,
        frames=(ordered[0].frames[0], ordered[-1].frames[1]),
        canvas=first.canvas,
        fps=first.fps,
        samples=first.samples,
        summary=summarize([c.verdict for c in constraints]),
        constraints=constraints,
    )
