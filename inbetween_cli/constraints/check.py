"""The checker: the association criteria, then detection, then a verdict per part.

For every primitive part (:mod:`.kinds`), the four criteria of :mod:`.criteria`
decide whether the inbetweening theorem (docs/theory.md; Hardock 1989, §5.6)
guarantees it; detection (:mod:`.detect`) measures its residual on every output
frame and at sample times between; :func:`~.verdict.decide` turns both into its
verdict (``guaranteed``, ``observed``, ``violated``, ``broken-at-keys``), and the
constraint's verdict is the worst of its parts'.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import criteria, snapping, words
from .bounds import Bound, part_bound
from .criteria import Criterion
from .detect import DETECT_BLOCK, detect
from .evaluate import Evaluator, sample_times
from .kinds import Part
from .parts import ConstraintSpec
from .repair import PartRepair, repair
from .verdict import CRITERIA, VERDICTS, combine, decide, worst
from .words import track_differences

__all__ = [
    "CRITERIA",
    "DETECT_BLOCK",
    "VERDICTS",
    "Checker",
    "ConstraintResult",
    "Criterion",
    "PartResult",
    "combine",
    "sample_times",
    "track_differences",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PartResult:
    """Checker and detection outcome of one primitive part.

    ``frame_residuals`` (F,) and ``positions`` (F, 2) or ``None`` are per output frame,
    for the overlay; ``frame_numbers`` (F,) are those frames. ``worst_frame`` is the
    output frame with the largest residual (the earliest among equals) and
    ``frame_residual`` its residual; ``max_residual`` at ``worst_t`` is the largest over
    frames and the samples between them, and ``between_t`` is ``worst_t`` when that is
    a sample between frames (else ``None``). ``note`` is what the headline needs
    besides the number (an area's ``A₀``). ``bound`` is the largest residual over the
    scene's whole time range (:mod:`.bounds`): exact where the part's residuals are
    polynomials in time, else the sampled maximum (``exact`` false); ``span`` is that
    range ``(t₀, t₁)``. ``repair`` is what ``--repair`` did for the part (:mod:`.repair`),
    or ``None``; ``moves`` (F,) its largest CV move at each output frame, in px.
    """

    label: str
    kind: str
    verdict: str
    criteria: dict[str, Criterion]
    tolerance: float
    unit: str
    max_residual: float
    worst_t: float
    worst_frame: int
    worst_key_t: float
    worst_key_residual: float
    frame_residuals: Array
    positions: Array | None
    frame_residual: float = 0.0
    between_t: float | None = None
    frame_numbers: NDArray[np.int64] | None = None
    note: str = ""
    bound: Bound | None = None
    span: tuple[float, float] = (0.0, 0.0)
    repair: PartRepair | None = None
    moves: Array | None = None


@dataclass(frozen=True)
class ConstraintResult:
    """One constraint: its parts and the worst of their verdicts."""

    index: int
    name: str
    kind: str
    verdict: str
    parts: tuple[PartResult, ...]

    @property
    def worst(self) -> PartResult:
        """The part with the worst verdict, then the largest residual relative to its tolerance."""
        return worst(self.parts)


@dataclass(frozen=True)
class Judged:
    """A part's inferred parameters, its four criteria and its worst key ``(t, residual)``."""

    params: Any
    criteria: dict[str, Criterion]
    key_t: float
    key_residual: float


class Checker(Evaluator):
    """Checks and measures the constraints of one compiled scene (see :class:`~.evaluate.Evaluator`)."""

    def judge(self, part: Part[Any]) -> Judged:
        """Inferred parameters, the four criteria, and the worst key."""
        params = part.params(self)
        keys, t_key, key_res = criteria.keys(self, part, params)
        unique = criteria.unique(self, part)
        judged = {
            "linear": criteria.linear(self, part, params),
            "keys": keys,
            "conformity": criteria.conformity(self, part),
            "unique": unique,
        }
        return Judged(params, judged, t_key, key_res)

    def check_many(self, specs: list[ConstraintSpec] | tuple[ConstraintSpec, ...]) -> list[ConstraintResult]:
        """Check every part of every constraint; detection runs once over all of them."""
        parts = [p for spec in specs for p in spec.parts]
        judged = [self.judge(p) for p in parts]
        self.tracks.clear()  # the criteria are decided; detection does not need the weights
        detected = detect(self, parts, [j.params for j in judged])
        fixes = self.snap_fixes(parts, judged)
        results: list[PartResult] = []
        drawn = set(self.frame_times.tolist())
        for part, j, d, crits in zip(parts, judged, detected, fixes, strict=True):
            max_res, worst_t, worst_frame = 0.0, j.key_t, int(self.frames[0]) if self.n_frames else 0
            frame_res, between = 0.0, None
            if d.at >= 0:
                max_res, worst_t = d.top, float(self.detect[d.at])
                if worst_t not in drawn:
                    between = worst_t
            bound: Bound | None
            corrected = any(self.rig.curves[c].correction is not None for c in part.curves)
            if corrected and not all(c.ok for c in crits.values()):
                bound = None  # repaired CVs are no polynomials in time: the sampled maximum
            elif all(c.ok for c in crits.values()):
                # The theorem makes the residual identically 0 on the whole range: what is
                # measured is round-off, and the bound is exact without its polynomials
                # (which would cost ~0.05 s a part: 100 attachments would take 6x the check).
                bound = Bound(max_res, worst_t, True)
            else:
                bound = part_bound(self, part, j.params, self.span)
            if bound is None:
                bound = Bound(max_res, worst_t, False)
            elif not max_res <= bound.value:  # the sampled maximum above the bound: round-off
                bound = Bound(max_res, worst_t, True)
            if self.n_frames:
                i = int(np.argmax(d.frame_residuals))  # the earliest among equals (or the first NaN)
                worst_frame, frame_res = int(self.frames[i]), float(d.frame_residuals[i])
            results.append(
                PartResult(
                    part.label,
                    part.kind,
                    decide(crits, max(max_res, bound.value) if bound.exact else max_res, part.tolerance),
                    crits,
                    part.tolerance,
                    part.unit,
                    max_res,
                    worst_t,
                    worst_frame,
                    j.key_t,
                    j.key_residual,
                    d.frame_residuals,
                    d.positions if d.at >= 0 else None,
                    frame_res,
                    between,
                    self.frames,
                    part.note(j.params),
                    bound,
                    self.span,
                )
            )
        out, k = [], 0
        for spec in specs:
            mine = tuple(results[k : k + len(spec.parts)])
            k += len(spec.parts)
            out.append(
                ConstraintResult(spec.index, spec.name, spec.kind, combine(m.verdict for m in mine), mine)
            )
        return out

    def check_repaired(
        self,
        specs: list[ConstraintSpec] | tuple[ConstraintSpec, ...],
        frames: NDArray[np.int64],
        frame_times: Array,
    ) -> tuple[list[ConstraintResult], Checker]:
        """Check, repair the violated parts (:mod:`.repair`) over ``frames``, and check again.

        ``frames`` and ``frame_times`` are the scene's whole frame range (repair solves
        every drawing in time order, so any part of it renders the same bytes). A
        violated part within tolerance on every output frame after repair is
        ``repaired``, its figures those of the frames (the drawings repair moved);
        one that is not stays ``violated``. Returns the results and the checker of
        the repaired rig (``self`` when nothing needed repair).
        """
        results = self.check_many(specs)
        parts = [p for spec in specs for p in spec.parts]
        verdicts = [p.verdict for r in results for p in r.parts]
        params = [p.params(self) for p in parts]
        done = repair(self, parts, params, verdicts, frames, frame_times)
        if not done.parts:
            return results, self
        again = Checker(
            done.rig, self.frames, self.frame_times, self.samples, self.scale_floor, self.scene_times
        )
        results = again.check_many(specs)
        out, k = [], 0
        for r in results:
            mine = []
            for p in r.parts:
                fixed = done.parts.get(k)
                k += 1
                if fixed is None:
                    mine.append(p)
                    continue
                moves = fixed.at(self.frame_times)
                if p.verdict == "violated" and (fixed.failed or not self.n_frames):
                    mine.append(replace(p, repair=fixed, moves=moves))
                    continue
                i = int(np.argmax(p.frame_residuals)) if self.n_frames else 0
                top = float(p.frame_residuals[i]) if self.n_frames else 0.0
                t = float(self.frame_times[i]) if self.n_frames else p.worst_t
                verdict = "repaired" if top <= p.tolerance and p.verdict != "broken-at-keys" else p.verdict
                mine.append(
                    replace(
                        p,
                        verdict=verdict,
                        max_residual=top,
                        worst_t=t,
                        between_t=None,
                        bound=Bound(top, t, False),
                        repair=fixed,
                        moves=moves,
                    )
                )
            out.append(replace(r, verdict=combine(m.verdict for m in mine), parts=tuple(mine)))
        return out, again

    def snap_fixes(self, parts: list[Part[Any]], judged: list[Judged]) -> list[dict[str, Criterion]]:
        """Each part's criteria, with a failing ``keys`` criterion's fix saying what snap moves.

        Snap (:mod:`.snapping`) runs once, on every snappable part, only when a part
        fails at a key; the fix names the CVs it moves on the part's ``a`` curve at the
        failing key (or the largest move on that curve).
        """
        failing = [i for i, j in enumerate(judged) if not j.criteria["keys"].ok]
        if not failing:
            return [j.criteria for j in judged]
        movable = snapping.snappable(self, parts)
        params = {id(p): j.params for p, j in zip(parts, judged, strict=True)}
        _, moves = snapping.snap_rig(self, movable, {id(p): params[id(p)] for p in movable})
        out = [j.criteria for j in judged]
        for i in failing:
            part, j = parts[i], judged[i]
            if not any(p is part for p in movable):
                continue
            curve = part.a.curve  # type: ignore[attr-defined]  # snappable parts are pair parts
            mine = [m for m in moves if m.curve == curve]
            at = [m for m in mine if m.t == j.key_t] or sorted(mine, key=lambda m: -m.largest)[:1]
            if at:
                m = at[0]
                fix = words.fix_snap(curve, m.indices, m.largest, m.t)
                keys = replace(j.criteria["keys"], fix=fix)
                out[i] = {**j.criteria, "keys": keys}
        return out

    def check(self, spec: ConstraintSpec) -> ConstraintResult:
        """Check every part of a constraint."""
        return self.check_many([spec])[0]
