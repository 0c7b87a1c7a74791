"""Repair (``--repair``): detection, then the least change of each frame's CVs (Hardock 1989, §7.1).

The theorem guarantees the parts it can; the others are measured. Where a measured part
(an area, a distance, an angle, a moving attachment, inside/outside, contact, above/below)
is ``violated``, :func:`repair` moves the CVs of every drawing it fails on by the least
amount that brings it within tolerance, and leaves the keys as drawn.

For each drawing time ``t`` (not a key time) and each group of curves tied together by
constraints, with ``x₀`` the interpolated CVs of the group (flattened, shape (n,)):

- **What does not move stays still.** A curve drawn the same at every key (a floor, a
  ceiling, a pivot; one key is enough) is not moved: its CVs are held like the ties below.
- **The guaranteed parts stay exact.** Each guaranteed linear part is an affine map
  ``A x = τ`` of the CVs (:meth:`~.kinds.base.Part.linear_map`) that ``x₀`` already
  satisfies; the correction is taken in the null space of the stacked ``A``,
  ``x = x₀ + N z`` with ``N`` (n, f) an orthonormal basis (SVD), so ``A x = τ`` keeps
  holding to round-off and the theorem's guarantee survives the repair.
- **The least change.** With ``r(x)`` the residuals of the group's measured parts and
  ``g`` their goals (:data:`GOAL` × the tolerance for the violated parts; for the others,
  that or their residual before repair, whichever is larger, so repairing one part never
  breaks another), the correction solves ``min |z|`` subject to ``r(x₀ + N z) ≤ g``, by
  Gauss–Newton on the active parts (those above their goal, kept active once they are):
  ``z ← J⁺ (J z − (v − v*))``, with ``v`` each active part's residual as a vector where
  it is one (a gap between points: :meth:`~.kinds.base.Part.repair_residual`; its target
  ``v*`` is ``v`` scaled onto the goal's sphere) or its scalar residual (target: the
  goal), ``J = ∂v/∂z`` by central differences (of ``r²`` for a scalar ``r``: smooth
  where ``r`` has its kink at 0) and ``J⁺`` the minimum-norm least-squares solution, halving a step that makes the excess
  ``Σ max(r − g, 0)²`` grow. Aiming at half the tolerance makes the correction start from
  zero where a part starts to exceed it, so it grows continuously in time (no popping).
- **Convergence test.** A drawing is done when the step is below :data:`STEP_TOL` × the
  group's size and every active residual is within :data:`GOAL_SLACK` of its goal, or
  after :data:`MAX_STEPS` steps; it is repaired when every part ends within tolerance.
- **Smooth in time.** Drawings are solved in time order, each warm-started from the
  previous drawing's ``z``, and the corrections are piecewise linear in time between
  drawings (:class:`~inbetween_cli.timeline.Correction`), zero at every key.

Repair runs over the whole frame range of the scene, whatever part of it is rendered,
so frames, shards and ``--jobs`` give the same bytes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..timeline import Correction, Rig
from .evaluate import Evaluator
from .kinds import Part

Array = NDArray[np.float64]

#: The residual a repair aims at, as a fraction of the part's tolerance.
GOAL = 0.5
#: A residual within this fraction of its tolerance above its goal counts as on it.
GOAL_SLACK = 1e-3
#: Gauss–Newton steps per drawing, at most.
MAX_STEPS = 50
#: A step shorter than this times the curves' size ends the iteration.
STEP_TOL = 1e-10
#: Central-difference step, as a fraction of the curves' size.
DIFF_STEP = 1e-6
#: Halvings of a step that makes the excess grow.
HALVINGS = 8
#: Singular values below this fraction of the largest are zero (the null space's rank).
RANK_TOL = 1e-10


@dataclass(frozen=True, eq=False)
class PartRepair:
    """What repair did for one violated part.

    Attributes
    ----------
    max_correction : float
        Largest move of one CV of the part's curves over every frame, in px.
    frame : int
        The first frame showing that move.
    failed : str
        Empty when every frame ends within tolerance; else why not, in plain words.
    times, moves : ndarray, shape (T,)
        The largest move of one CV of the part's curves at each drawing time repair
        solved (zero at keys and where nothing needed it), in px.
    """

    max_correction: float
    frame: int
    failed: str = ""
    times: Array = field(default_factory=lambda: np.zeros(0))
    moves: Array = field(default_factory=lambda: np.zeros(0))

    def at(self, t: Array) -> Array:
        """The largest move at drawing times ``t`` (m,), linear between the times solved; px."""
        if self.times.shape[0] == 0:
            return np.zeros(np.shape(t))
        return np.interp(t, self.times, self.moves, left=0.0, right=0.0)


@dataclass(frozen=True)
class Repair:
    """The repaired rig and, by index into the parts given, what was done for each violated one."""

    rig: Rig
    parts: dict[int, PartRepair]


def repair(
    ev: Evaluator,
    parts: Sequence[Part[Any]],
    params: Sequence[Any],
    verdicts: Sequence[str],
    frames: NDArray[np.int64],
    frame_times: Array,
) -> Repair:
    """Repair the ``violated`` parts on every drawing of ``frames`` (the scene's whole range).

    Parameters
    ----------
    ev : Evaluator
        The checked scene (its parts' ``params`` were inferred on it).
    parts, params, verdicts : sequences of equal length
        Every part, its inferred parameters and its verdict before repair.
    frames : ndarray of int, shape (F,)
    frame_times : ndarray, shape (F,)
        Frame numbers and their drawing times.

    Returns
    -------
    Repair
        ``ev.rig`` with a :class:`~inbetween_cli.timeline.Correction` on every curve
        repair moved, and a :class:`PartRepair` for every violated part.
    """
    targets = [i for i, v in enumerate(verdicts) if v == "violated"]
    if not targets:
        return Repair(ev.rig, {})
    fixed = {}
    for i, v in enumerate(verdicts):
        if v == "guaranteed":
            m = parts[i].linear_map(ev, params[i])
            if m is not None:
                fixed[i] = m
    measured = [i for i, v in enumerate(verdicts) if v in ("observed", "violated")]
    names = list(ev.rig.curves)
    group = {n: n for n in names}

    def root(n: str) -> str:
        while group[n] != n:
            n = group[n]
        return n

    for i in [*measured, *fixed]:
        cs = parts[i].curves
        for c in cs[1:]:
            group[root(c)] = root(cs[0])
    keys = {t for c in ev.rig.curves.values() for t in c.track.times}
    drawn = np.unique(frame_times)
    lo, hi = (float(drawn[0]), float(drawn[-1])) if drawn.size else (0.0, 0.0)
    times = np.unique(np.concatenate([drawn, [t for t in keys if lo <= t <= hi]]))
    deltas = {n: np.zeros((times.shape[0], *ev.rig.curves[n].keys.shape[1:])) for n in names}
    failed: dict[int, str] = {}
    for top in dict.fromkeys(root(parts[i].curves[0]) for i in targets):
        curves = [n for n in names if root(n) == top]
        mine = [i for i in measured if root(parts[i].curves[0]) == top]
        ties = [fixed[i] for i in fixed if root(parts[i].curves[0]) == top]
        solver = _Group(ev, curves, [parts[i] for i in mine], [params[i] for i in mine], ties)
        violated = np.array([verdicts[i] == "violated" for i in mine])
        z = np.zeros(solver.free)
        for ti, t in enumerate(times.tolist()):
            if t in keys:
                z = np.zeros(solver.free)
                continue
            z, why = solver.solve(float(t), z, violated)
            for n, d in solver.split(solver.basis @ z).items():
                deltas[n][ti] = d
            if why:
                frame = int(frames[frame_times == t].min())
                for i, bad in zip(mine, why, strict=True):
                    if bad and i not in failed and verdicts[i] == "violated":
                        failed[i] = f"at frame {frame}, {bad}"
    moved = {n: d for n, d in deltas.items() if np.any(d)}
    rig = Rig(
        {
            n: replace(c, correction=Correction(times, moved[n])) if n in moved else c
            for n, c in ev.rig.curves.items()
        }
    )
    out: dict[int, PartRepair] = {}
    for i in targets:
        size = np.zeros(times.shape[0])
        for n in parts[i].curves:
            size = np.maximum(size, np.linalg.norm(deltas[n], axis=2).max(axis=1, initial=0.0))
        w = int(np.argmax(size))
        t = float(times[w])
        shown = frames[frame_times == t]
        frame = int(shown.min()) if shown.size else int(frames[np.searchsorted(frame_times, t) - 1])
        out[i] = PartRepair(float(size[w]), frame, failed.get(i, ""), times, size)
    return Repair(rig, out)


class _Group:
    """The curves tied together by constraints, and the least change of their CVs at one time."""

    def __init__(
        self, ev: Evaluator, curves: list[str], parts: list[Part[Any]], params: list[Any], ties: list[Any]
    ) -> None:
        self.ev, self.curves, self.parts, self.params = ev, curves, parts, params
        self.shapes = [ev.rig.curves[n].keys.shape[1:] for n in curves]
        self.offsets = np.concatenate([[0], np.cumsum([a * b for a, b in self.shapes])]).astype(int)
        size = int(self.offsets[-1])
        rows = []
        for tie in ties:
            block = np.zeros((tie.offset.size, size))
            for curve, r, m in tie.terms:
                j = curves.index(curve)
                block[:, self.offsets[j] : self.offsets[j + 1]] += np.kron(r, m)
            rows.append(block)
        # a curve drawn the same at every key (a floor, a pivot) is held still: its CVs are
        # no variables at all, and the ties on them constrain the others
        moves = np.ones(size, dtype=bool)
        for j, n in enumerate(curves):
            keys = ev.rig.curves[n].keys
            if np.all(keys == keys[0]):
                moves[self.offsets[j] : self.offsets[j + 1]] = False
        inner = np.eye(int(moves.sum()))
        if rows:
            _, s, vt = np.linalg.svd(np.concatenate(rows)[:, moves])
            rank = int(np.sum(s > RANK_TOL * s[0])) if s.size and s[0] > 0 else 0
            inner = vt[rank:].T
        #: Orthonormal basis (n, f) of the CV moves that keep every guaranteed part exact.
        self.basis = np.zeros((size, inner.shape[1]))
        self.basis[moves] = inner
        self.free = self.basis.shape[1]
        keys = np.concatenate([ev.rig.curves[n].keys.reshape(-1) for n in curves])
        self.scale = max(float(np.ptp(keys)) if keys.size else 0.0, 1.0)
        self.tol = np.array([p.tolerance for p in parts])
        #: Whether each part's residual is a vector (:meth:`~.kinds.base.Part.repair_residual`).
        self.vector = [False] * len(parts)

    def split(self, x: Array) -> dict[str, Array]:
        """Flat CVs (n,) or (m, n) → ``{curve: (n_c, dim)}`` or ``(m, n_c, dim)``."""
        out = {}
        for j, n in enumerate(self.curves):
            piece = x[..., self.offsets[j] : self.offsets[j + 1]]
            out[n] = piece.reshape(*x.shape[:-1], *self.shapes[j])
        return out

    def measure(self, t: float, xs: Array) -> list[Array]:
        """Each part's residual vector for each row of ``xs`` (m, n): shapes (m, k_i).

        A part's :meth:`~.kinds.base.Part.repair_residual`, or its scalar residual as a
        column; :attr:`vector` says which.
        """
        probe, idx = self.ev.probe(t, self.split(xs))
        out, vector = [], []
        for p, q in zip(self.parts, self.params, strict=True):
            v = p.repair_residual(probe, idx, q)
            vector.append(v is not None)
            out.append(v if v is not None else p.residual(probe, idx, q)[:, None])
        self.vector = vector
        return out

    def residuals(self, t: float, xs: Array) -> Array:
        """Residuals of the group's parts for each row of ``xs`` (m, n); shape (m, P)."""
        return np.stack([np.linalg.norm(v, axis=1) for v in self.measure(t, xs)], axis=1)

    def linearise(
        self, vs: list[Array], z: Array, active: NDArray[np.bool_], goal: Array, h: float
    ) -> tuple[Array, Array]:
        """``(J, J z − (v − v*))`` of the active parts at the trial rows ``vs`` (``1 + 2f`` rows each).

        A vector part's target ``v*`` is ``v`` scaled onto the sphere of its goal; a scalar
        part's is its goal, its row ``∂r = ∂(r²) / 2r``: ``r²`` is smooth where ``r`` (an
        absolute value) has its kink at 0, so its central differences stay exact however
        close ``r`` is to 0.
        """
        f = self.free
        rows, want = [], []
        for i in np.flatnonzero(active):
            v = vs[i]
            if self.vector[i]:
                jac = ((v[1 : f + 1] - v[f + 1 :]) / (2 * h)).T  # (k, f)
                size = float(np.linalg.norm(v[0]))
                target = v[0] * (goal[i] / size) if size > 0 else v[0]
                rows.append(jac)
                want.append(jac @ z + (target - v[0]))
            else:
                r = float(v[0, 0])
                sq = v[:, 0] ** 2
                jac = ((sq[1 : f + 1] - sq[f + 1 :]) / (4 * h * r))[None, :] if r > 0 else np.zeros((1, f))
                rows.append(jac)
                want.append(jac @ z + (goal[i] - r))
        return np.concatenate(rows), np.concatenate(want)

    def solve(self, t: float, z: Array, violated: NDArray[np.bool_]) -> tuple[Array, list[str] | None]:
        """The least correction ``z`` (f,) at time ``t``, warm-started from ``z``; and why parts fail.

        Returns ``(z, None)`` when every part ends within tolerance, else ``(z, why)``
        with ``why[k]`` empty for the parts that hold.
        """
        x0 = np.concatenate([self.ev.rig.curves[n].cvs(np.array([t]))[0].reshape(-1) for n in self.curves])
        r0 = self.residuals(t, x0[None])[0]
        goal = np.where(violated, GOAL * self.tol, np.maximum(GOAL * self.tol, r0))
        active = r0 > goal
        if not active.any():
            return np.zeros(self.free), None  # nothing to hold: no correction is the least one
        if self.free == 0:
            return z, self._why(r0, "the guaranteed constraints leave its curves no freedom")
        n = self.basis
        h = DIFF_STEP * self.scale
        for _ in range(MAX_STEPS):
            x = x0 + n @ z
            vs = self.measure(t, np.concatenate([x[None], x + h * n.T, x - h * n.T]))
            r = np.array([np.linalg.norm(v[0]) for v in vs])  # the first row is x itself
            active |= r > goal
            jac, want = self.linearise(vs, z, active, goal, h)
            pinv = np.linalg.pinv(jac, rcond=RANK_TOL)
            reach = pinv @ (want - jac @ z)  # the least move onto the linearised goals
            shrink = -(z - pinv @ (jac @ z))  # toward the least correction, along them
            excess = float(np.sum(np.maximum(r - goal, 0.0) ** 2))
            slack = float(np.sum((GOAL_SLACK * self.tol) ** 2))
            step, r_new = reach, r
            for k in range(2 * HALVINGS):
                # first the whole step, then less of the move along the goals, then less of both
                a, b = (1.0, 0.5**k) if k < HALVINGS else (0.5 ** (k - HALVINGS + 1), 0.0)
                step = a * reach + b * shrink
                r_new = self.residuals(t, (x0 + n @ (z + step))[None])[0]
                worse = float(np.sum(np.maximum(r_new - goal, 0.0) ** 2))
                if np.all(np.isfinite(r_new)) and worse <= max(excess, slack):
                    break
            z = z + step
            r = r_new
            on_goal = np.all(r[active] <= goal[active] + GOAL_SLACK * self.tol[active])
            if np.linalg.norm(step) <= STEP_TOL * self.scale and on_goal:
                break
        if np.all(r <= self.tol):
            return z, None
        return z, self._why(r, f"the least change found in {MAX_STEPS} Gauss–Newton steps leaves it at")

    def _why(self, r: Array, lead: str) -> list[str]:
        """Per part: empty when within tolerance, else ``lead`` and its residual."""
        out = []
        for p, value, tol in zip(self.parts, r, self.tol, strict=True):
            if value <= tol:
                out.append("")
            elif lead.endswith("at"):
                out.append(f"{lead} {value:.3g} {p.unit} (tolerance {tol:g})")
            else:
                out.append(f"{lead} (left at {value:.3g} {p.unit}, tolerance {tol:g})")
        return out
