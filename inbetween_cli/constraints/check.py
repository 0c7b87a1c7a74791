"""The association-criteria checker (avoidance) and per-frame detection.

For every primitive part (see :mod:`.parts`) four criteria decide whether the
inbetweening theorem (thesis §5.6, THEORY.md §4) guarantees it:

1. ``linear``: it is a linear map equality ``A x = b`` of the CVs; affine (``b ≠ 0``)
   only counts when every frame's weights sum to one (extension A, checked
   numerically); angle and distance count when their restricted forms hold at
   every key.
2. ``keys``: it holds at every key of the curves involved, within tolerance.
3. ``conformity``: the curves involved are interpolated with the same weights
   (extension B: only the support matters, and all CVs of a curve share its track).
4. ``unique``: each involved interpolation is linear in the data (superposition on
   random data) and unique (condition number of a global system), judged by what it
   does, not by its name (extension C).

Detection measures every part's residual on every output frame and at extra sample
times between frames, vectorized over times; guaranteed parts are measured too.

Verdicts: ``guaranteed`` (all four hold), ``observed`` (not guaranteed but within
tolerance on every frame and sample), ``violated``, ``broken-at-keys``.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from math import degrees as to_degrees
from math import radians

import numpy as np
from numpy.typing import NDArray

from ..geom import shapes, trajectory
from ..geom.bezier import flatten
from ..geom.linmap import support
from ..geom.trajectory import Track
from ..timeline import Rig
from .parts import ConstraintSpec, Part, Where
from .verdict import CRITERIA, VERDICTS, combine, decide, worst

__all__ = ["CRITERIA", "VERDICTS", "Checker", "ConstraintResult", "PartResult", "combine", "sample_times"]

Array = NDArray[np.float64]
#: Two curves' weights agree when they differ by less than this (weights are O(1)).
CONFORMITY_EPS = 1e-12
#: Superposition error, relative to the data, below which a method counts as linear.
LINEARITY_EPS = 1e-9
#: A global system with a larger condition number is treated as singular: solving
#: it loses more than 10 of the 16 significant digits.
MAX_CONDITION = 1e10
#: Measured times per block in detection: bounds memory (block × CVs of the scene).
DETECT_BLOCK = 256
#: Tracks whose measured weights are kept (least recently used dropped): each is
#: (probe times × keys), and the probe holds every drawing time of the scene, so an
#: unbounded cache would grow with frames × tracks.
WEIGHTS_CACHE = 32
#: Area references smaller than this fraction of the curve's squared extent (and
#: than this many square scene units) count as zero (see :meth:`Checker.params`).
AREA_FLOOR = 1e-9
#: Points sampled per segment to measure inclusion.
INCLUSION_SAMPLES = 16


@dataclass(frozen=True)
class Criterion:
    """One criterion's outcome and a reason a user can act on."""

    ok: bool
    reason: str


@dataclass(frozen=True)
class PartResult:
    """Checker and detection outcome of one primitive part.

    ``frame_residuals`` (F,) and ``positions`` (F, 2) or ``None`` are per output frame,
    for the overlay.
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
        """The part with the largest residual relative to its tolerance."""
        return worst(self.parts)


def sample_times(frame_times: Array, samples: int, scene_times: Array | None = None) -> Array:
    """``samples`` equally spaced times after each distinct drawing, before the next one.

    The next drawing is taken from ``scene_times`` (the drawings of the scene's whole
    frame range) when given, so the samples of a sub-range or shard are exactly those
    a full run measures after the same drawings.
    """
    distinct = np.unique(frame_times)
    every = np.unique(scene_times) if scene_times is not None else distinct
    if samples <= 0 or distinct.shape[0] == 0:
        return np.zeros(0)
    nxt = np.searchsorted(every, distinct, side="right")
    has_next = nxt < every.shape[0]
    lo = distinct[has_next][:, None]
    hi = every[nxt[has_next]][:, None]
    frac = np.arange(1, samples + 1) / (samples + 1)
    return (lo + (hi - lo) * frac).reshape(-1)


def _fmt(x: float) -> str:
    return f"{x:.3g}"


def _t(t: float) -> str:
    return f"t={t:g}"


class Checker:
    """Checks and measures the constraints of one compiled scene.

    Parameters
    ----------
    rig : Rig
    frames : ndarray of int, shape (F,)
        Output frame numbers.
    frame_times : ndarray, shape (F,)
        Drawing time of each output frame.
    samples : int
        Extra times measured between consecutive drawings.
    scale_floor : float
        Derivative magnitudes below this fraction of the largest one at the keys count
        as zero in relative residuals (round-off, not signal).
    scene_times : ndarray, optional
        Drawing times of the scene's whole frame range. The criteria are judged on
        these (and the keys), never on the sub-range being rendered, so a shard's
        verdicts and reasons are those of a full run.
    """

    def __init__(
        self,
        rig: Rig,
        frames: NDArray[np.int64],
        frame_times: Array,
        samples: int = 3,
        scale_floor: float = 1e-9,
        scene_times: Array | None = None,
    ) -> None:
        self.rig = rig
        self.frames = np.asarray(frames, dtype=np.int64)
        self.frame_times = np.asarray(frame_times, dtype=np.float64)
        whole = self.frame_times if scene_times is None else np.asarray(scene_times, dtype=np.float64)
        self.extra = sample_times(self.frame_times, samples, whole)
        key_times = sorted({t for c in rig.curves.values() for t in c.track.times})
        self.key_times = np.array(key_times, dtype=np.float64)
        #: Measured times, sorted: the drawings of the output frames and the samples.
        self.detect = np.unique(np.concatenate([self.frame_times, self.extra]))
        self.n_detect = self.detect.shape[0]
        self.frame_index = np.searchsorted(self.detect, self.frame_times)
        self.times = np.concatenate([self.detect, self.key_times])
        self.n_frames = self.frame_times.shape[0]
        #: CVs at the key times (small); CVs at measured times are made a block at a time.
        self.key_cvs = rig.cvs(self.key_times)
        self._block: tuple[int, int, dict[str, Array]] | None = None
        self.scale_floor = scale_floor
        self._weights: OrderedDict[Track, Array] = OrderedDict()
        self._superposition: dict[Track, float] = {}
        self._rows: dict[tuple[str, int, float, int], Array] = {}
        span = np.concatenate([whole, self.key_times])
        self.probe = np.unique(np.concatenate([span, np.linspace(span.min(), span.max(), 97)]))

    def frame_showing(self, t: float) -> int:
        """The first output frame showing the latest drawing at or before ``t``."""
        before = self.frame_times <= t
        if not before.any():
            return int(self.frames[0])
        latest = self.frame_times[before].max()
        return int(self.frames[self.frame_times == latest].min())

    # --- evaluation --------------------------------------------------------------------

    def side(self, where: Where, order: int, idx: slice | Array) -> Array:
        """Point (order 0) or derivative of ``where`` at ``self.times[idx]``; (m, dim)."""
        t = self.times[idx]
        basis = self.rig.curves[where.curve].basis
        cvs = self.cvs_at(where.curve, idx)
        if where.moving is None:
            key = (where.curve, int(where.seg), float(where.local), order)
            row = self._rows.get(key)
            if row is None:  # a fixed parameter: the same row at every time
                row = self._rows[key] = basis.matrix(np.array([where.seg]), np.array([where.local]), order)[0]
            return np.einsum("n,mnd->md", row, cvs)
        return np.einsum("mn,mnd->md", where.rows(basis, t, order), cvs)

    def cvs_at(self, curve: str, idx: slice | Array) -> Array:
        """CVs of ``curve`` at ``self.times[idx]``: key times, or the current detection block."""
        if isinstance(idx, slice):
            assert self._block is not None and (idx.start, idx.stop) == self._block[:2]
            return self._block[2][curve]
        idx = np.asarray(idx)
        if idx.size and idx.min() >= self.n_detect:
            return self.key_cvs[curve][idx - self.n_detect]
        return self.rig.cvs(self.times[idx])[curve]

    def key_index(self, curves: tuple[str, ...]) -> Array:
        """Indices into ``self.times`` of the union of the curves' key times."""
        wanted = sorted({t for name in curves for t in self.rig.curves[name].track.times})
        return self.n_detect + np.searchsorted(self.key_times, wanted)

    def first_key(self, part: Part) -> Array:
        """Index (length-1 array) of the earliest key time of the part's curves."""
        return self.key_index(part.curves)[:1]

    # --- part parameters inferred from the first key -------------------------------------

    def sigma(self, part: Part) -> float:
        """``σ`` of a derivative part: given, or least squares at the first key."""
        if part.scale is not None:
            return float(part.scale)
        i = self.first_key(part)
        ea = self.side(part.a, part.order, i)[0]  # type: ignore[arg-type]
        eb = self._mapped(part, self.side(part.b, part.order, i))[0]  # type: ignore[arg-type]
        denom = float(eb @ eb)
        return float(ea @ eb) / denom if denom > 0 else 1.0

    def _mapped(self, part: Part, eb: Array) -> Array:
        if part.matrix is None:
            return eb
        return np.einsum("md,ed->me", eb, np.array(part.matrix, dtype=np.float64))  # row-stable, not BLAS

    # --- residuals ---------------------------------------------------------------------

    def residual(self, part: Part, idx: slice | Array, params: dict[str, object]) -> Array:
        """Residual of ``part`` at ``self.times[idx]``; shape (m,), in ``part.unit``."""
        kind = part.kind
        if kind == "point":
            ea = self.side(part.a, 0, idx)  # type: ignore[arg-type]
            target = self._mapped(part, self.side(part.b, 0, idx))  # type: ignore[arg-type]
            if part.offset is not None:
                target = target + np.array(part.offset)
            return np.linalg.norm(ea - target, axis=1)
        if kind == "derivative":
            ea = self.side(part.a, part.order, idx)  # type: ignore[arg-type]
            eb = float(params["sigma"]) * self._mapped(part, self.side(part.b, part.order, idx))  # type: ignore[arg-type]
            size = np.maximum(
                np.maximum(np.linalg.norm(ea, axis=1), np.linalg.norm(eb, axis=1)), float(params["floor"])
            )
            return np.linalg.norm(ea - eb, axis=1) / size
        if kind == "angle":
            ea = self.side(part.a, 1, idx)  # type: ignore[arg-type]
            eb = self.side(part.b, 1, idx)  # type: ignore[arg-type]
            angle = shapes.unsigned_angle(ea, eb)
            return np.nan_to_num(np.abs(angle - radians(float(part.degrees))), nan=np.pi)  # type: ignore[arg-type]
        if kind == "distance":
            gap = np.linalg.norm(self.side(part.a, 0, idx) - self.side(part.b, 0, idx), axis=1)  # type: ignore[arg-type]
            return np.abs(gap - float(params["value"]))  # type: ignore[arg-type]
        if kind == "area":
            rig = self.rig.curves[part.curve]  # type: ignore[index]
            area = np.abs(shapes.signed_area(rig.basis, self.cvs_at(part.curve, idx)))  # type: ignore[index]
            target = float(params["value"])  # type: ignore[arg-type]
            return np.abs(area - target) / max(target, float(params["floor"]))  # type: ignore[arg-type]
        if kind in ("inside", "outside"):
            return self._inclusion(part, idx)
        raise ValueError(kind)  # pragma: no cover

    def _outline(self, name: str, cvs: Array, per_segment: int) -> Array:
        basis = self.rig.curves[name].basis
        u = np.linspace(0.0, basis.segments, basis.segments * per_segment + 1)
        return np.einsum("qn,mnd->mqd", basis.at(u), cvs[..., :2])

    def _inclusion(self, part: Part, idx: slice | Array) -> Array:
        pts = self._outline(part.curve, self.cvs_at(part.curve, idx), INCLUSION_SAMPLES)  # type: ignore[arg-type, index]
        of_rig = self.rig.curves[part.of]  # type: ignore[index]
        pieces = np.einsum("rn,mnd->mrd", of_rig.basis.bezier_pieces, self.cvs_at(part.of, idx)[..., :2])  # type: ignore[index]
        d1 = of_rig.basis.degree + 1
        out = np.empty(pts.shape[0])
        for i in range(pts.shape[0]):  # one polygon per frame; points vectorized
            polygon = flatten(pieces[i].reshape(-1, d1, 2), 0.05)[:-1]
            out[i] = shapes.penetration(pts[i], polygon, part.kind == "inside")
        return out

    # --- criteria ----------------------------------------------------------------------

    def measured_weights(self, track: Track) -> Array:
        """What the method does to unit data: ``interpolate(track, I)`` at the probe times."""
        found = self._weights.get(track)
        if found is None:
            found = self._probe(track)
        self._weights.move_to_end(track)
        return found

    def superposition_error(self, track: Track) -> float:
        """``max |f(αx + βy) − (α f(x) + β f(y))|`` at the probe times on random data."""
        if track not in self._superposition:
            self._probe(track)
        return self._superposition[track]

    def _probe(self, track: Track) -> Array:
        """Measure a track at the probe times: its weights and its superposition error.

        The unit data and the three random data sets are columns of one matrix,
        interpolated at once: every method acts on each column alone (``clamped``
        too), so this is the same as four calls.
        """
        rng = np.random.default_rng(1989)
        k = len(track.times)
        x, y = rng.normal(size=(k, 4)), rng.normal(size=(k, 4))
        alpha, beta = 0.7, -1.3
        data = np.concatenate([np.eye(k), alpha * x + beta * y, x, y], axis=1)
        values = trajectory.interpolate(track, data, self.probe)
        lhs, fx, fy = values[:, k : k + 4], values[:, k + 4 : k + 8], values[:, k + 8 :]
        error = float(np.max(np.abs(lhs - (alpha * fx + beta * fy)))) if lhs.size else 0.0
        self._superposition[track] = error
        weights = self._weights[track] = values[:, :k].copy()  # not a view: keep k columns only
        while len(self._weights) > WEIGHTS_CACHE:
            self._weights.popitem(last=False)
        return weights

    def linearity(self, name: str) -> Criterion:
        """Criterion 4 for one curve's track."""
        track = self.rig.curves[name].track
        error = self.superposition_error(track)  # computed once per track
        if not np.isfinite(error) or error > LINEARITY_EPS:
            return Criterion(
                False,
                f"{name} uses {track.method}: superposition on random data fails by {_fmt(error)}, so its trajectories are not linear in the data",
            )
        cond = trajectory.condition_number(track)
        if cond > MAX_CONDITION:
            return Criterion(
                False,
                f"{name} uses {track.method}: its global system is ill-conditioned (condition number {_fmt(cond)} > {_fmt(MAX_CONDITION)}); keys too close in time",
            )
        extra = f", condition number {_fmt(cond)}" if track.method == "natural" else ""
        return Criterion(
            True,
            f"{name} uses {track.method}: linear in the data (superposition error {_fmt(error)}) and unique{extra}",
        )

    def conformity(self, part: Part) -> Criterion:
        """Criterion 3: equal weights for the curves involved."""
        names = part.curves
        if len(names) == 1:
            return Criterion(True, f"one curve ({names[0]}): its CVs share one trajectory")
        # A curve with one key does not move. With x_S constant and the moving side's
        # weights summing to one, A_R x_R(t) = Σ α_λ A_R x_R,λ = Σ α_λ (b - A_S x_S) =
        # b - A_S x_S: conformal with any such track (extension A).
        static = [n for n in names if len(self.rig.curves[n].track.times) == 1]
        moving = [n for n in names if n not in static]
        sums_note = ""
        if static:
            if not moving:
                return Criterion(True, f"{' and '.join(names)} each have one key: none of them moves")
            for n in moving:
                dev = float(np.max(np.abs(self.measured_weights(self.rig.curves[n].track).sum(axis=1) - 1.0)))
                if dev > CONFORMITY_EPS:
                    return Criterion(
                        False,
                        f"{static[0]} has one key (it does not move), but the weights of {n} do not sum "
                        f"to one (off by {_fmt(dev)}), so {n} does not stay on it",
                    )
            held = ", ".join(static)
            sums_note = f"{held} {'has' if len(static) == 1 else 'have'} one key and {', '.join(moving)}'s weights sum to one"
            if len(moving) == 1:
                return Criterion(
                    True, f"{sums_note}: a curve that does not move is conformal with it (extension A)"
                )
            names = tuple(moving)
        tracks = [self.rig.curves[n].track for n in names]
        union = sorted({t for tr in tracks for t in tr.times})
        expanded = []
        for tr in tracks:
            w = self.measured_weights(tr)
            full = np.zeros((w.shape[0], len(union)))
            full[:, [union.index(t) for t in tr.times]] = w
            expanded.append(full)
        diff = max(float(np.max(np.abs(e - expanded[0]))) for e in expanded[1:])
        sup = self._support_text(part)
        if diff <= CONFORMITY_EPS:
            also = f"; {sums_note}" if sums_note else ""
            return Criterion(
                True,
                f"{' and '.join(names)} interpolate their CVs with the same weights (support: {sup}){also}",
            )
        reasons = []
        for other in names[1:]:
            reasons += track_differences(
                names[0], self.rig.curves[names[0]].track, other, self.rig.curves[other].track
            )
        if not reasons:
            reasons = [f"their weights differ by up to {_fmt(diff)}"]
        return Criterion(False, "; ".join(reasons) + f" (support: {sup})")

    def _support_text(self, part: Part) -> str:
        out = []
        for w, order in ((part.a, part.order), (part.b, part.order)):
            if w is None:
                continue
            basis = self.rig.curves[w.curve].basis
            t0 = np.array([self.rig.curves[w.curve].track.times[0]])
            idx = support(w.rows(basis, t0, order)[0])
            out.append(f"{w.curve} CVs {', '.join(str(i) for i in idx)}")
        if not out:
            return ", ".join(f"all CVs of {n}" for n in part.curves)
        return "; ".join(out)

    def linear_criterion(self, part: Part, params: dict[str, object]) -> Criterion:
        """Criterion 1."""
        if part.moving:
            moving = next(w for w in (part.a, part.b) if w is not None and w.moving is not None)
            return Criterion(
                False,
                f"the parameter of {moving.curve} moves between keys {moving.text.split(' at ', 1)[1]}: not one fixed linear map (thesis eq. B.1)",
            )
        if part.kind == "area":
            return Criterion(False, "an area is quadratic in the CVs, not a linear map (thesis §4.11)")
        if part.kind in ("inside", "outside"):
            return Criterion(
                False,
                "inclusion is an inequality over every point of the curve, not a linear map (thesis §4.9)",
            )
        keys = self.key_index(part.curves)
        if part.kind == "angle":
            dim = self.rig.curves[part.a.curve].dim  # type: ignore[union-attr]
            if dim != 2:
                return Criterion(
                    False,
                    "an angle between 3D tangents is not a linear map; only the 2D restricted form a' = σ·Rot(φ)·b' is checked",
                )
            ea = self.side(part.a, 1, keys)  # type: ignore[arg-type]
            eb = self.side(part.b, 1, keys)  # type: ignore[arg-type]
            phi, sigma = float(params["phi"]), float(params["sigma"])  # type: ignore[arg-type]
            target = sigma * eb @ shapes.rotation(phi).T
            size = np.maximum(
                np.maximum(np.linalg.norm(ea, axis=1), np.linalg.norm(target, axis=1)), float(params["floor"])
            )
            r = np.linalg.norm(ea - target, axis=1) / size
            worst = int(np.argmax(r))
            form = f"a' = σ·Rot(φ)·b' with σ={_fmt(sigma)}, φ={_fmt(to_degrees(phi))}° from the first key"
            if r[worst] <= part.tolerance:
                return Criterion(True, f"restricted form {form} holds at every key: a linear map")
            return Criterion(
                False,
                f"an angle is not a linear map, and its restricted form {form} fails at {_t(self.times[keys][worst])} (rotation or magnitude ratio changes; relative error {_fmt(r[worst])})",
            )
        if part.kind == "distance":
            gap = self.side(part.a, 0, keys) - self.side(part.b, 0, keys)  # type: ignore[arg-type]
            tau = np.asarray(params["offset"])
            r = np.linalg.norm(gap - tau, axis=1)
            worst = int(np.argmax(r))
            shown = ", ".join(_fmt(v) for v in tau)
            if r[worst] <= part.tolerance:
                return self._affine(
                    part, f"restricted form a = b + τ with τ = ({shown}) holds at every key: an affine map"
                )
            return Criterion(
                False,
                f"a distance is not a linear map, and its restricted form a = b + τ (τ = ({shown}) from the first key) fails at {_t(self.times[keys][worst])} by {_fmt(r[worst])}: the offset vector changes",
            )
        if part.offset is not None and any(v != 0 for v in part.offset):
            return self._affine(part, "a transform with translation: an affine map A x = b, b ≠ 0")
        what = (
            "point equality"
            if part.kind == "point"
            else ("tangent equality" if part.order == 1 else f"equality of derivatives of order {part.order}")
        )
        return Criterion(True, f"{what} at fixed parameters is a linear map of the CVs (A x = 0)")

    def _affine(self, part: Part, text: str) -> Criterion:
        worst, name = 0.0, ""
        for n in part.curves:
            w = self.measured_weights(self.rig.curves[n].track)
            dev = float(np.max(np.abs(w.sum(axis=1) - 1.0))) if w.size else 0.0
            if dev > worst or not name:
                worst, name = dev, n
        if worst <= CONFORMITY_EPS:
            return Criterion(True, f"{text}; every frame's weights sum to one (within {_fmt(worst)})")
        return Criterion(
            False,
            f"{text}, but the weights of {name} do not sum to one (off by {_fmt(worst)}), so the offset is not kept (extension A)",
        )

    # --- putting it together -----------------------------------------------------------

    def params(self, part: Part) -> dict[str, object]:
        """Quantities inferred from the first key: σ, rotation φ, offset τ, value δ or A₀."""
        i = self.first_key(part)
        out: dict[str, object] = {}
        if part.kind in ("derivative", "angle"):
            keys = self.key_index(part.curves)
            order = part.order if part.kind == "derivative" else 1
            size = max(
                float(np.linalg.norm(self.side(part.a, order, keys), axis=1).max()),  # type: ignore[arg-type]
                float(np.linalg.norm(self.side(part.b, order, keys), axis=1).max()),  # type: ignore[arg-type]
            )
            out["floor"] = max(self.scale_floor * size, 1e-300)
        if part.kind == "derivative":
            out["sigma"] = self.sigma(part)
        elif part.kind == "angle":
            ea, eb = self.side(part.a, 1, i), self.side(part.b, 1, i)  # type: ignore[arg-type]
            if ea.shape[1] == 2:
                out["phi"] = float(shapes.signed_angle(ea, eb)[0])
            nb = float(np.linalg.norm(eb))
            out["sigma"] = float(np.linalg.norm(ea)) / nb if nb > 0 else 1.0
        elif part.kind == "distance":
            gap = (self.side(part.a, 0, i) - self.side(part.b, 0, i))[0]  # type: ignore[arg-type]
            length = float(np.linalg.norm(gap))
            value = float(part.value) if part.value is not None else length
            out["value"] = value
            out["offset"] = gap if part.value is None or length == 0 else gap * (value / length)
        elif part.kind == "area":
            # a reference area below a billionth of the curve's squared extent (a curve
            # collapsed to a point, a figure-eight whose lobes cancel) counts as zero:
            # the residual is then relative to that floor, not to rounding noise
            keys = self.rig.curves[part.curve].keys[..., :2]  # type: ignore[index]
            extent = float(np.ptp(keys.reshape(-1, 2), axis=0).max()) if keys.size else 0.0
            out["floor"] = AREA_FLOOR * max(extent * extent, 1.0)
            if part.value is not None:
                out["value"] = float(part.value)
            else:
                out["value"] = float(
                    abs(shapes.signed_area(self.rig.curves[part.curve].basis, self.cvs_at(part.curve, i))[0])
                )  # type: ignore[index]
        return out

    def _zero_tangent(self, part: Part, idx: Array, params: dict[str, object]) -> str:
        """Why a tangent or angle part fails at a key when a tangent is zero, else ``""``.

        A zero tangent (no longer than the relative floor, a billionth of the longest
        at the keys; coincident CVs make one) has no direction: an angle with it counts
        as π, and ``a' = σ b'`` holds only if the other side is zero too. A scale σ
        inferred at a first key where a tangent is zero is 0 (or 1), which the later
        keys then fail.
        """
        if part.kind not in ("angle", "derivative"):
            return ""
        order = 1 if part.kind == "angle" else part.order
        what = "tangent" if order == 1 else f"derivative of order {order}"
        # where CVs coincide exactly, rounding leaves about 1e-14 of the coordinates
        size = max(float(np.abs(self.rig.curves[n].keys).max()) for n in part.curves)
        floor = max(float(params["floor"]), 1e-9 * max(size, 1.0))  # type: ignore[arg-type]

        def zeros(at: Array) -> str:
            found = [
                w.text
                for w in (part.a, part.b)
                if w is not None and float(np.linalg.norm(self.side(w, order, at)[0])) <= floor  # type: ignore[arg-type]
            ]
            if not found:
                return ""
            if len(found) > 1:
                return f"the {what}s of {' and '.join(found)} are zero at {_t(float(self.times[at][0]))}"
            return f"the {what} of {found[0]} is zero at {_t(float(self.times[at][0]))}"

        here = zeros(idx)
        if here:
            why = (
                "no angle is defined there (it counts as π)"
                if part.kind == "angle"
                else "it has no direction"
            )
            return f"; {here} (coincident CVs?), so {why}"
        first = self.first_key(part)
        inferred = part.scale is None or part.kind == "angle"
        there = zeros(first) if inferred else ""
        if there:
            return (
                f"; σ = {_fmt(float(params['sigma']))} was inferred at the first key, where {there} (coincident CVs?);"
                " give scale: or move those CVs apart"
            )
        return ""

    def judge(self, part: Part) -> tuple[dict[str, object], dict[str, Criterion], float, float]:
        """Inferred parameters, the four criteria, and the worst key (time, residual)."""
        params = self.params(part)
        keys = self.key_index(part.curves)
        key_res = self.residual(part, keys, params)
        kw = int(np.argmax(key_res))
        key_ok = bool(key_res[kw] <= part.tolerance)
        t_key = float(self.times[keys][kw])
        if key_ok:
            keys_c = Criterion(
                True,
                f"holds at every key of {', '.join(part.curves)} (worst {_t(t_key)}: {_fmt(key_res[kw])} {part.unit})",
            )
        else:
            keys_c = Criterion(
                False,
                f"fails at the key {_t(t_key)}: residual {_fmt(key_res[kw])} {part.unit} > tolerance {_fmt(part.tolerance)}"
                + self._zero_tangent(part, keys[kw : kw + 1], params),
            )
        unique = [self.linearity(n) for n in part.curves]
        bad = [c for c in unique if not c.ok]
        criteria = {
            "linear": self.linear_criterion(part, params),
            "keys": keys_c,
            "conformity": self.conformity(part),
            "unique": bad[0] if bad else Criterion(True, "; ".join(c.reason for c in unique)),
        }
        return params, criteria, t_key, float(key_res[kw])

    def detect_parts(
        self, parts: list[Part], params: list[dict[str, object]]
    ) -> list[tuple[float, int, Array, Array | None]]:
        """Detection over every measured time, for many parts at once.

        For each part: the largest residual, the index (into :attr:`detect`) of the
        earliest time where it occurs (``-1`` when nothing was measured), the residual
        at each output frame (F,) and the ``a``-side position at each output frame
        (F, 2), or ``None``.

        Times are taken in blocks of :data:`DETECT_BLOCK`: the CVs of one block are
        computed once for all parts, only the running maximum and the output frames'
        values are kept, so memory does not grow with the number of times measured.
        """
        best = [(-np.inf, -1) for _ in parts]
        frame_res = [np.zeros(self.n_frames) for _ in parts]
        frame_pos: list[Array | None] = [
            np.zeros((self.n_frames, 2)) if p.a is not None else None for p in parts
        ]
        for start in range(0, self.n_detect, DETECT_BLOCK):
            stop = min(start + DETECT_BLOCK, self.n_detect)
            block = slice(start, stop)
            shown = (self.frame_index >= start) & (self.frame_index < stop)  # frames in this block
            local = self.frame_index[shown] - start
            self._block = (start, stop, self.rig.cvs(self.times[start:stop]))
            for i, part in enumerate(parts):
                r = self.residual(part, block, params[i])
                w = int(np.argmax(r))  # the earliest among equal maxima (the first NaN, if any)
                top, at = best[i]
                if not np.isnan(top) and (r[w] > top or np.isnan(r[w])):  # later blocks: strictly
                    best[i] = (float(r[w]), start + w)
                frame_res[i][shown] = r[local]
                where = frame_pos[i]
                if where is not None:
                    where[shown] = self.side(part.a, 0, block)[local, :2]  # type: ignore[arg-type]
        self._block = None
        return [(top, at, fr, fp) for (top, at), fr, fp in zip(best, frame_res, frame_pos, strict=True)]

    def check_many(self, specs: list[ConstraintSpec] | tuple[ConstraintSpec, ...]) -> list[ConstraintResult]:
        """Check every part of every constraint; detection runs once over all of them."""
        parts = [p for spec in specs for p in spec.parts]
        judged = [self.judge(p) for p in parts]
        self._weights.clear()  # the criteria are decided; detection does not need them
        detected = self.detect_parts(parts, [j[0] for j in judged])
        results: list[PartResult] = []
        for part, (_, criteria, t_key, key_res), (top, at, frame_res, where) in zip(
            parts, judged, detected, strict=True
        ):
            max_res, worst_t, worst_frame = 0.0, t_key, int(self.frames[0]) if self.n_frames else 0
            if at >= 0:
                max_res, worst_t = top, float(self.detect[at])
                worst_frame = self.frame_showing(worst_t)
            verdict = decide(criteria, max_res, part.tolerance)
            results.append(
                PartResult(
                    part.label,
                    part.kind,
                    verdict,
                    criteria,
                    part.tolerance,
                    part.unit,
                    max_res,
                    worst_t,
                    worst_frame,
                    t_key,
                    key_res,
                    frame_res,
                    where if at >= 0 else None,
                )
            )
        out, k = [], 0
        for spec in specs:
            mine = tuple(results[k : k + len(spec.parts)])
            k += len(spec.parts)
            out.append(
                ConstraintResult(spec.index, spec.name, spec.kind, combine([m.verdict for m in mine]), mine)
            )
        return out

    def check(self, spec: ConstraintSpec) -> ConstraintResult:
        """Check every part of a constraint."""
        return self.check_many([spec])[0]


def track_differences(a: str, ta: Track, b: str, tb: Track) -> list[str]:
    """Why two tracks differ, in words a user can act on."""
    out = []
    if ta.method != tb.method:
        out.append(f"{a} uses {ta.method}, {b} uses {tb.method}")
    if ta.ends != tb.ends:
        out.append(f"{a} has {ta.ends} ends, {b} has {tb.ends} ends")
    sa, sb = set(ta.times), set(tb.times)
    for t in sorted(sa - sb):
        out.append(f"{a} has a key at t={t:g} that {b} lacks")
    for t in sorted(sb - sa):
        out.append(f"{b} has a key at t={t:g} that {a} lacks")
    for name in ("tension", "continuity", "bias", "ease_in", "ease_out"):
        pa, pb = ta.param(name), tb.param(name)
        for t in sorted(sa & sb):
            va, vb = pa[ta.times.index(t)], pb[tb.times.index(t)]
            if va != vb:
                out.append(
                    f"{a} and {b} have different {name.replace('_', '-')} at t={t:g} ({va:g} vs {vb:g})"
                )
    return out
