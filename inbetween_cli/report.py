"""The constraint report: a pydantic model (``schemas/report.schema.json``), JSON and Markdown.

Built from :class:`~.constraints.check.ConstraintResult` objects; no I/O here.
"""

from __future__ import annotations

import json
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from .constraints.check import ConstraintResult, PartResult
from .constraints.verdict import CRITERIA, Verdict, combine, decide, worst


class _Out(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class CriterionReport(_Out):
    """One association criterion: pass or fail, and why."""

    ok: bool
    reason: str


class KeyReport(_Out):
    """The key where the residual is largest."""

    t: float
    residual: float


class PartReport(_Out):
    """A primitive part of a constraint."""

    label: str
    kind: str
    verdict: Verdict
    criteria: dict[str, CriterionReport] = Field(description="linear, keys, conformity, unique.")
    max_residual: float = Field(description="Largest residual over frames and samples.")
    worst_frame: int
    worst_t: float = Field(description="Time of the largest residual (a frame or a sample).")
    worst_key: KeyReport
    tolerance: float
    unit: str


class ConstraintReport(_Out):
    """One constraint of the scene; figures are those of its worst part."""

    name: str
    kind: str
    verdict: Verdict
    max_residual: float
    worst_frame: int
    worst_t: float
    tolerance: float
    unit: str
    parts: list[PartReport]


class Summary(_Out):
    """Counts of verdicts."""

    total: int
    guaranteed: int
    observed: int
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
    fps: float = Field(gt=0, description="Frames per second of the scene (timing.fps).")
    samples: int = Field(description="Extra times measured between consecutive drawings.")
    shard: str | None = Field(
        None,
        pattern="^[1-9][0-9]*/[1-9][0-9]*$",
        description="K/N when this is the partial report of shard K of N.",
    )
    summary: Summary
    constraints: list[ConstraintReport]


def part_report(p: PartResult) -> PartReport:
    """Report of one part."""
    return PartReport(
        label=p.label,
        kind=p.kind,
        verdict=p.verdict,
        criteria={k: CriterionReport(ok=p.criteria[k].ok, reason=p.criteria[k].reason) for k in CRITERIA},
        max_residual=p.max_residual,
        worst_frame=p.worst_frame,
        worst_t=p.worst_t,
        worst_key=KeyReport(t=p.worst_key_t, residual=p.worst_key_residual),
        tolerance=p.tolerance,
        unit=p.unit,
    )


def summarize(verdicts: list[str]) -> Summary:
    """Counts of each verdict."""
    return Summary(
        total=len(verdicts),
        guaranteed=verdicts.count("guaranteed"),
        observed=verdicts.count("observed"),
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
) -> Report:
    """The report of a checked scene (``shard`` is ``"K/N"`` for one shard's part)."""
    constraints = []
    for r in results:
        worst = r.worst
        constraints.append(
            ConstraintReport(
                name=r.name,
                kind=r.kind,
                verdict=r.verdict,
                max_residual=worst.max_residual,
                worst_frame=worst.worst_frame,
                worst_t=worst.worst_t,
                tolerance=worst.tolerance,
                unit=worst.unit,
                parts=[part_report(p) for p in r.parts],
            )
        )
    return Report(
        scene=scene,
        scene_sha256=scene_sha256,
        frames=frames,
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
    return f"{s.total} {noun}: {s.guaranteed} guaranteed, {s.observed} observed, {s.violated} violated, {s.broken_at_keys} broken-at-keys"


def _g(x: float) -> str:
    return f"{x:.3g}"


def first_failure(p: PartReport) -> str | None:
    """The reason of the first failing criterion, if any."""
    for name in CRITERIA:
        c = p.criteria[name]
        if not c.ok:
            return f"{name}: {c.reason}"
    return None


def to_markdown(report: Report) -> str:
    """``report.md``: a summary table, then every constraint with its parts and criteria."""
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
            lines.append(
                f"| {c.name} | {c.kind} | {c.verdict} | {_g(c.max_residual)} {c.unit} | {c.worst_frame} | {_g(c.tolerance)} |"
            )
        lines.append("")
    for c in report.constraints:
        lines += [f"## {c.name} ({c.kind}): {c.verdict}", ""]
        for p in c.parts:
            lines.append(
                f"- **{p.label}**: {p.verdict}; max {_g(p.max_residual)} {p.unit} at frame {p.worst_frame} "
                f"(t={p.worst_t:g}); worst key t={p.worst_key.t:g}: {_g(p.worst_key.residual)}; tolerance {_g(p.tolerance)}"
            )
            for name in CRITERIA:
                crit = p.criteria[name]
                lines.append(f"  - {'pass' if crit.ok else 'FAIL'} {name}: {crit.reason}")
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
            merged = p.model_copy(
                update={
                    "max_residual": best.max_residual,
                    "worst_frame": best.worst_frame,
                    "worst_t": best.worst_t,
                }
            )
            verdict = decide(merged.criteria, merged.max_residual, merged.tolerance)
            parts.append(merged.model_copy(update={"verdict": verdict}))
        bad = worst(parts)
        constraints.append(
            c.model_copy(
                update={
                    "verdict": combine(q.verdict for q in parts),
                    "max_residual": bad.max_residual,
                    "worst_frame": bad.worst_frame,
                    "worst_t": bad.worst_t,
                    "tolerance": bad.tolerance,
                    "unit": bad.unit,
                    "parts": parts,
                }
            )
        )
    return Report(
        scene=first.scene,
        scene_sha256=first.scene_sha256,
        frames=(ordered[0].frames[0], ordered[-1].frames[1]),
        fps=first.fps,
        samples=first.samples,
        summary=summarize([c.verdict for c in constraints]),
        constraints=constraints,
    )
