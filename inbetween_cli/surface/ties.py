"""Ties between a surface and a curve at fixed parameters, judged by the four criteria.

A tie is a linear map of the CVs (thesis §7.5):

``point``
    ``S(u, v) = c(p)``: the row ``B_u(u) ⊗ B_v(v)`` times the surface's CVs minus the
    curve's basis row at ``p`` times its CVs, a 3-vector.
``iso``
    The iso-line ``u = u_0`` is the curve: ``(B_u(u_0) ⊗ I) P_S - P_c``, one 3-vector
    per CV of the curve (``v = v_0``: ``(I ⊗ B_v(v_0)) P_S - P_c``); at ``start`` or
    ``end`` of an open direction it is the patch's boundary curve.

The residual is the largest distance over those vectors. As for curves
(:mod:`inbetween_cli.constraints.criteria`), the tie is **guaranteed** on every frame
when

1. ``linear``: it is a linear map of the CVs at fixed parameters (always, here);
2. ``keys``: it holds at every key time of the surface and of the curve;
3. ``conformity``: the surface and the curve are interpolated with the same weights
   (``W(t)`` equal within :data:`~inbetween_cli.constraints.criteria.CONFORMITY_EPS`
   at every key and output time);
4. ``unique``: both interpolations are linear in the data (superposition on random
   data) and unique (the condition number of a ``natural`` system).

The verdict is decided by :func:`inbetween_cli.constraints.verdict.decide` from those
criteria and the largest residual measured on the output frames.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..constraints.criteria import CONFORMITY_EPS, LINEARITY_EPS, MAX_CONDITION, Criterion
from ..constraints.verdict import CRITERIA, Verdict, decide
from ..geom import trajectory
from ..geom.trajectory import Track
from ..scene.model import PatchIso, PatchPoint
from ..scene.rules import resolve_param
from ..scene.surfaces import iso_value
from ..timeline import CurveRig
from .animated import PatchRig

Array = NDArray[np.float64]


@dataclass(frozen=True)
class TieMap:
    """``residual = A_s @ P_s - A_c @ P_c`` (rows of 3-vectors).

    Attributes
    ----------
    surface : ndarray, shape (r, R C)
    curve : ndarray, shape (r, n)
    text : str
        What the map says, for the report.
    """

    surface: Array
    curve: Array
    text: str

    def residual(self, surface_cvs: Array, curve_cvs: Array) -> Array:
        """Largest distance per time; ``surface_cvs`` (m, R, C, 3), ``curve_cvs`` (m, n, 3) → (m,)."""
        m = surface_cvs.shape[0]
        a = np.einsum("ps,msd->mpd", self.surface, surface_cvs.reshape(m, -1, 3))
        b = np.einsum("pn,mnd->mpd", self.curve, curve_cvs)
        out: Array = np.max(np.linalg.norm(a - b, axis=2), axis=1)
        return out


def tie_map(rig: PatchRig, curve: CurveRig, tie: PatchPoint | PatchIso) -> TieMap:
    """The linear map of a checked tie."""
    basis = rig.basis
    if isinstance(tie, PatchPoint):
        u = iso_value(tie.uv[0], basis.u.segments)
        v = iso_value(tie.uv[1], basis.v.segments)
        seg, local = resolve_param(tie.at, curve.basis.segments)
        row = curve.basis.matrix(np.array([seg]), np.array([local]))
        return TieMap(
            basis.point_rows(np.array([u]), np.array([v])),
            row,
            f"S({u:g}, {v:g}) = {curve.name}({seg + local:g})",
        )
    n = curve.basis.count
    if tie.u is not None:
        u0 = iso_value(tie.u, basis.u.segments)
        return TieMap(basis.iso_u(u0), np.eye(n), f"the iso-line u = {u0:g} is {curve.name}, CV for CV")
    assert tie.v is not None
    v0 = iso_value(tie.v, basis.v.segments)
    row = basis.v.at(np.array([v0]))[0]
    return TieMap(
        np.kron(np.eye(basis.u.count), row[None, :]),
        np.eye(n),
        f"the iso-line v = {v0:g} is {curve.name}, CV for CV",
    )


@dataclass(frozen=True)
class TieResult:
    """A tie's criteria, verdict and residuals.

    Attributes
    ----------
    name : str
    surface, curve : str
    text : str
    criteria : dict of str to Criterion
    verdict : str
    max_residual, tolerance : float
    worst_time : float
        Output time of the largest residual.
    """

    name: str
    surface: str
    curve: str
    text: str
    criteria: dict[str, Criterion]
    verdict: Verdict
    max_residual: float
    tolerance: float
    worst_time: float


def _unique(track: Track, who: str) -> Criterion:
    """Criterion 4 for one track: superposition on fixed random data, and the condition number."""
    if track.method not in trajectory.LINEAR_METHODS:
        return Criterion(False, f"{who}'s {track.method} interpolation is not linear in the data", "use tcb")
    rng = np.random.default_rng(0)
    k = len(track.times)
    a, b = rng.standard_normal((k, 3)), rng.standard_normal((k, 3))
    t = np.linspace(track.times[0], track.times[-1], 17)
    err = np.abs(
        trajectory.interpolate(track, a + b, t)
        - trajectory.interpolate(track, a, t)
        - trajectory.interpolate(track, b, t)
    )
    if float(np.max(err)) > LINEARITY_EPS * 10.0:
        return Criterion(False, f"superposition fails for {who}'s interpolation", "use tcb")
    if track.method == "natural" and k > 2:
        cond = trajectory.condition_number(track)
        if not cond <= MAX_CONDITION:
            return Criterion(
                False, f"{who}'s natural system is singular (condition {cond:.3g})", "move keys apart"
            )
    return Criterion(True, f"{who}: {track.method} is linear and unique")


def _conformity(a: Track, b: Track, names: tuple[str, str], t: Array) -> Criterion:
    if a == b:
        return Criterion(True, f"{names[0]} and {names[1]} share one track")
    fix = f"give {names[1]} the key times, parameters and interpolation of {names[0]}"
    if len(a.times) != len(b.times):
        return Criterion(
            False, f"{names[0]} has {len(a.times)} keys, {names[1]} {len(b.times)}: different weights", fix
        )
    if a.method == "clamped" or b.method == "clamped":
        return Criterion(False, "clamped interpolation has no weights", fix)
    dev = float(np.max(np.abs(trajectory.weights(a, t) - trajectory.weights(b, t))))
    if dev <= CONFORMITY_EPS:
        return Criterion(True, f"the weights of {names[0]} and {names[1]} agree within {dev:.3g}")
    return Criterion(False, f"the weights of {names[0]} and {names[1]} differ by up to {dev:.3g}", fix)


def check_tie(
    index: int,
    rig: PatchRig,
    curve: CurveRig,
    tie: PatchPoint | PatchIso,
    times: Array,
    tolerance: float,
) -> TieResult:
    """Judge one tie on the output ``times`` (frames, shape (m,))."""
    tmap = tie_map(rig, curve, tie)
    tol = float(tie.tolerance) if tie.tolerance is not None else tolerance
    key_times = np.unique(np.array(rig.track.times + curve.track.times, dtype=np.float64))
    at_keys = tmap.residual(rig.cvs(key_times), curve.cvs(key_times))
    worst_key = int(np.argmax(at_keys))
    keys_ok = bool(at_keys[worst_key] <= tol)
    keys = Criterion(
        keys_ok,
        f"holds at every key within {at_keys[worst_key]:.3g}"
        if keys_ok
        else f"off by {at_keys[worst_key]:.3g} at the key t={key_times[worst_key]:g}",
        None if keys_ok else "move the keys onto the tie",
    )
    names = (rig.name, curve.name)
    all_times = np.unique(np.concatenate([key_times, times]))
    criteria = {
        "linear": Criterion(True, f"{tmap.text}: a linear map of the CVs at fixed parameters"),
        "keys": keys,
        "conformity": _conformity(rig.track, curve.track, names, all_times),
        "unique": _both(_unique(rig.track, rig.name), _unique(curve.track, curve.name)),
    }
    assert tuple(criteria) == CRITERIA
    res = tmap.residual(rig.cvs(times), curve.cvs(times)) if times.size else np.zeros(1)
    worst = int(np.argmax(res))
    max_residual = float(res[worst])
    name = tie.name or f"{rig.name}-{tie.kind}-{index}"
    return TieResult(
        name,
        rig.name,
        curve.name,
        tmap.text,
        criteria,
        decide(criteria, max_residual, tol),
        max_residual,
        tol,
        float(times[worst]) if times.size else float("nan"),
    )


def _both(a: Criterion, b: Criterion) -> Criterion:
    if not a.ok:
        return a
    if not b.ok:
        return b
    return Criterion(True, f"{a.reason}; {b.reason}")
