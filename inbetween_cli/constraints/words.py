"""The checker's words: number formats and the reasons of the criteria every kind shares.

Every criterion has a plain ``reason`` an animator reads (what holds or fails, in the
scene's words: curves, keys, px, degrees), a ``detail`` with the math behind it (the
formula, the linear map, the support CVs, the citation of docs/theory.md) and, when it
fails, a ``fix``. The words of a kind's own ``linear`` criterion and its labels live
with the kind (:mod:`.kinds`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..geom.trajectory import Track
from ..scene.model import SegmentParam


def fmt(x: float) -> str:
    """A measured number in three significant digits: ``0.0123``."""
    return f"{x:.3g}"


def at_t(t: float) -> str:
    """A time as the scene writes it: ``t=24``."""
    return f"t={t:g}"


def param_text(at: object) -> str:
    """A curve parameter as the scene writes it: ``1.5``, ``end``, ``segment 2 u=0.25``."""
    if isinstance(at, SegmentParam):
        return f"segment {at.segment} u={at.u:g}"
    if isinstance(at, (int, float)):
        return f"{float(at):g}"
    return str(at)


#: The citation of docs/theory.md for a constraint that is not a linear map.
NOT_LINEAR = 'docs/theory.md, "What is not a linear map"'
#: The citation of docs/theory.md for the four criteria.
CRITERIA_SECTION = 'docs/theory.md, "The association criteria"'
#: The citation of docs/theory.md for clamped.
CLAMPED_SECTION = 'docs/theory.md, "Why `clamped` breaks the guarantee"'


def and_list(names: tuple[str, ...] | list[str]) -> str:
    """``nose``, ``nose and head``, ``a, b and c``."""
    names = list(names)
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


def primed(text: str) -> str:
    """``nose' at start`` from ``nose at start``: the derivative at a point, for labels."""
    return text.replace(" at ", "' at ", 1)


# --- keys ---------------------------------------------------------------------------------


def keys_hold(curves: tuple[str, ...], t: float, residual: float, unit: str) -> str:
    """Criterion 2 holds (the numbers are in :func:`keys_detail`)."""
    return f"holds at every key of {and_list(curves)}"


def keys_fail(t: float, residual: float, unit: str, tolerance: float) -> str:
    """Criterion 2 fails at the key ``t``: by how much, in the part's unit."""
    return f"fails at the key {at_t(t)}: off by {fmt(residual)} {unit}, more than the tolerance {fmt(tolerance)} {unit}"


def keys_detail(t: float, residual: float, unit: str, tolerance: float) -> str:
    """Criterion 2's math: the worst key's residual against the tolerance."""
    if residual <= tolerance:
        return f"worst key {at_t(t)}: residual {fmt(residual)} {unit} ≤ tolerance {fmt(tolerance)} {unit}"
    return (
        f"worst key {at_t(t)}: residual {fmt(residual)} {unit} > tolerance {fmt(tolerance)} {unit}; the "
        f"theorem needs the constraint at every key ({CRITERIA_SECTION})"
    )


# --- linear (shared parts) ------------------------------------------------------------------


def moving_parameter(curve: str, text: str) -> str:
    """Criterion 1 fails: a parameter of ``curve`` moves between keys (``text``: ``nose at (...)``)."""
    return (
        f"the parameter of {curve} moves between keys {text.split(' at ', 1)[1]}: interpolation keeps "
        "an attachment at a fixed parameter only"
    )


def moving_detail(curve: str) -> str:
    """Criterion 1's math for a moving parameter."""
    return (
        f"the basis row of {curve} changes with t: not one fixed linear map A x = b of the CVs ({NOT_LINEAR})"
    )


def weights_sum(text: str, deviation: float) -> str:
    """An affine map holds: every frame's weights sum to one."""
    return f"{text}: kept by interpolation, since every frame's weights sum to one"


def weights_sum_detail(detail: str | None, deviation: float) -> str:
    """An affine map's math when it holds (extension A)."""
    lead = f"{detail}; " if detail else ""
    return f"{lead}Σ_λ α_λ(t) = 1 on every frame, within {fmt(deviation)} (extension A)"


def weights_do_not_sum(text: str, curve: str, deviation: float) -> str:
    """An affine map fails: ``curve``'s weights do not sum to one (extension A)."""
    return f"{text}, but the weights of {curve} do not sum to one (off by {fmt(deviation)}), so the offset is not kept"


def weights_do_not_sum_detail(detail: str | None, curve: str, deviation: float) -> str:
    """An affine map's math when ``curve``'s weights do not sum to one."""
    lead = f"{detail}; " if detail else ""
    return (
        f"{lead}Σ_λ α_λ(t) of {curve} is off 1 by {fmt(deviation)}: an affine map is kept only "
        "when the weights sum to one (extension A)"
    )


# --- conformity -----------------------------------------------------------------------------


def one_curve(name: str) -> str:
    """Criterion 3 holds trivially: one curve."""
    return f"one curve ({name}): all its CVs move with the same timing"


#: Criterion 3's math for one curve.
ONE_CURVE_DETAIL = "its CVs share one trajectory: the same weights α_λ(t) for every CV"


def none_moves(names: tuple[str, ...]) -> str:
    """Criterion 3 holds: every curve has one key."""
    return f"{' and '.join(names)} each have one key: none of them moves"


def static_but_unsummed(static: str, moving: str, deviation: float) -> str:
    """Criterion 3 fails: a curve that does not move, another whose weights do not sum to one."""
    return (
        f"{static} has one key (it does not move), but the interpolation of {moving} does not keep "
        f"a still point still, so {moving} does not stay on it"
    )


def static_but_unsummed_detail(moving: str, deviation: float) -> str:
    """Criterion 3's math: the moving curve's weights do not sum to one (extension A)."""
    return f"the weights of {moving} do not sum to one (off by {fmt(deviation)}), so b − A_S x_S is not kept (extension A)"


def static_note(static: list[str], moving: list[str]) -> str:
    """Which curves have one key (they do not move)."""
    return f"{and_list(static)} {'has' if len(static) == 1 else 'have'} one key (it does not move)"


def static_note_detail(moving: list[str]) -> str:
    """The math of a static curve: the moving curves' weights sum to one (extension A)."""
    return f"the weights of {and_list(moving)} sum to one: a curve with one key is conformal with any such track (extension A)"


def static_conformal(note: str) -> str:
    """Criterion 3 holds: one moving curve, the rest static (extension A)."""
    return f"{note}: a curve that does not move is conformal with the one that does"


def same_weights(
    names: tuple[str, ...], support: str, note: str, sources: dict[str, str | None] | None = None
) -> str:
    """Criterion 3 holds: equal weights (by construction when ``sources`` says one curve's timing is shared).

    ``sources`` maps each curve to the curve whose timing it takes (``timing_of``), or ``None``.
    """
    also = f"; {note}" if note else ""
    lead, how = "", ""
    takers = [n for n in names if sources and sources.get(n)]
    roots = {(sources or {}).get(n) or n for n in names}
    if takers and len(roots) == 1:
        one = len(takers) == 1
        takes = "takes its" if one else "take their"
        lead = f"{' and '.join(takers)} {takes} timing from {roots.pop()} (timing_of), so "
        how = " by construction"
    return f"{lead}{' and '.join(names)} interpolate their CVs with the same weights{how}{also}"


def same_weights_detail(support: str, note: str = "") -> str:
    """Criterion 3's math when it holds: the support CVs (and the static curves' extension A)."""
    return f"equal weights α_λ(t) on the support: {support}" + (f"; {note}" if note else "")


def different_weights(reasons: list[str], diff: float, support: str) -> str:
    """Criterion 3 fails: why the tracks differ, in the scene's fields."""
    return "; ".join(reasons or ["their timing differs"])


def different_weights_detail(diff: float, support: str) -> str:
    """Criterion 3's math when it fails: how far the weights are apart, on which CVs."""
    return f"their weights α_λ(t) differ by up to {fmt(diff)}; support: {support}"


@dataclass(frozen=True)
class TrackDifference:
    """One way two tracks differ: ``what`` is method, ends, period, key (``a_has``) or a parameter name."""

    what: str
    t: float = 0.0
    a_value: Any = None
    b_value: Any = None
    a_has: bool = False


PARAMETERS = ("tension", "continuity", "bias", "ease_in", "ease_out")


def differences(ta: Track, tb: Track) -> list[TrackDifference]:
    """Every difference between two tracks, in the order the words give them."""
    out = []
    if ta.method != tb.method:
        out.append(TrackDifference("method", a_value=ta.method, b_value=tb.method))
    if ta.ends != tb.ends:
        out.append(TrackDifference("ends", a_value=ta.ends, b_value=tb.ends))
    elif ta.period != tb.period:
        out.append(TrackDifference("period", a_value=ta.period, b_value=tb.period))
    sa, sb = set(ta.times), set(tb.times)
    out += [TrackDifference("key", t, a_has=True) for t in sorted(sa - sb)]
    out += [TrackDifference("key", t, a_has=False) for t in sorted(sb - sa)]
    for name in PARAMETERS:
        pa, pb = ta.param(name), tb.param(name)
        for t in sorted(sa & sb):
            va, vb = pa[ta.times.index(t)], pb[tb.times.index(t)]
            if va != vb:
                out.append(TrackDifference(name, t, va, vb))
    return out


def track_differences(a: str, ta: Track, b: str, tb: Track) -> list[str]:
    """Why two tracks differ, in words a user can act on."""
    out = []
    for d in differences(ta, tb):
        if d.what == "method":
            out.append(f"{a} uses {d.a_value}, {b} uses {d.b_value}")
        elif d.what == "ends":
            out.append(f"{a} has {d.a_value} ends, {b} has {d.b_value} ends")
        elif d.what == "period":
            out.append(f"{a} loops every {d.a_value:g} frames, {b} every {d.b_value:g}")
        elif d.what == "key":
            has, lacks = (a, b) if d.a_has else (b, a)
            out.append(f"{has} has a key at t={d.t:g} that {lacks} lacks")
        else:
            out.append(
                f"{a} and {b} have different {d.what.replace('_', '-')} at t={d.t:g} ({d.a_value:g} vs {d.b_value:g})"
            )
    return out


# --- unique -------------------------------------------------------------------------------


def not_superposable(name: str, method: str, error: float) -> str:
    """Criterion 4 fails: the method is not linear in the data."""
    return (
        f"{name} uses {method}: its in-betweens are not a fixed mix of the keys, so what holds at "
        "the keys can fail between them"
    )


def not_superposable_detail(error: float, method: str = "") -> str:
    """Criterion 4's math: superposition fails (``clamped`` cites why)."""
    cite = CLAMPED_SECTION if method == "clamped" else "extension C"
    return f"superposition on random data fails by {fmt(error)}: the trajectories are not linear in the data ({cite})"


def ill_conditioned(name: str, method: str, cond: float, limit: float) -> str:
    """Criterion 4 fails: the global system is (numerically) singular."""
    return f"{name} uses {method}: its keys are too close in time for one well-defined spline"


def ill_conditioned_detail(cond: float, limit: float) -> str:
    """Criterion 4's math: the condition number of the global system."""
    return f"the global system is ill-conditioned (condition number {fmt(cond)} > {fmt(limit)}): not unique in floating point"


def linear_and_unique(name: str, method: str, error: float, cond: float | None) -> str:
    """Criterion 4 holds (the numbers are in :func:`linear_and_unique_detail`)."""
    return linear_and_unique_all([name], method)


def linear_and_unique_all(names: list[str], method: str) -> str:
    """Criterion 4 holds for every curve of ``names``, which all use ``method``."""
    uses, their = ("uses", "its") if len(names) == 1 else ("use", "their")
    return f"{and_list(names)} {uses} {method}: {their} in-betweens are one fixed mix of the keys"


def linear_and_unique_detail(name: str, error: float, cond: float | None) -> str:
    """Criterion 4's math when it holds: superposition error, and the condition number of a global system."""
    extra = f", condition number {fmt(cond)}" if cond is not None else ""
    return f"{name}: linear in the data (superposition error {fmt(error)}) and unique{extra}"


# --- fixes: what to do when a criterion fails ---------------------------------------------

#: Methods that are linear in the data and keep weights summing to one.
LINEAR_METHODS = ("tcb", "catmull-rom", "natural", "linear")
#: A moving parameter: no fixed linear map.
FIX_MOVING = "attach at a fixed parameter"
#: Conformity fails but no single field differs (cannot happen for tracks that differ).
FIX_SAME_TRACK = "give both curves the same key times, method, ends and T/C/B/ease values"
#: What the quadratic kinds say: the theorem does not cover them.
FIX_QUADRATIC = "cannot be guaranteed by the theorem: it is quadratic in the CVs; it is only measured"
#: Inclusion: an inequality.
FIX_INEQUALITY = (
    "cannot be guaranteed by the theorem: it is an inequality, not a linear map; it is only measured"
)


def px(x: float) -> str:
    """A distance in pixels: ``0.36 px``."""
    return f"{fmt(x)} px"


def fix_snap(curve: str, indices: tuple[int, ...], largest: float, t: float) -> str:
    """Criterion 2's fix: what ``inbetween snap`` moves."""
    what = f"CV {indices[0]}" if len(indices) == 1 else "CVs " + ", ".join(str(i) for i in indices)
    return f"run `inbetween snap` (moves {curve}'s {what} by up to {px(largest)} at {at_t(t)})"


def fix_keys_unsnappable(curves: tuple[str, ...], t: float, kind: str) -> str:
    """Criterion 2's fix when ``inbetween snap`` does not move this kind (or nothing moves)."""
    if kind in ("point", "derivative", "angle", "distance"):
        return f"run `inbetween snap`, or redraw {' and '.join(curves)} at {at_t(t)} so it holds"
    return f"redraw {' and '.join(curves)} at {at_t(t)} so it holds (`inbetween snap` does not move {kind} constraints)"


def fix_weights(curve: str, method: str) -> str:
    """An affine map's weights do not sum to one."""
    return f"use tcb for {curve} (it uses {method}): its weights sum to one"


def fix_nonlinear(method: str) -> str:
    """Criterion 4's fix for a method that is not linear in the data."""
    return f"use tcb or catmull-rom: {method} is not linear in the data"


def fix_ill_conditioned(curve: str) -> str:
    """Criterion 4's fix for a singular global system."""
    return f"move {curve}'s keys farther apart in time, or use tcb (no global system)"


def conformity_fixes(
    a: str, ta: Track, b: str, tb: Track, superposition: Callable[[Track], float]
) -> list[str]:
    """What makes two tracks equal, ``a``'s side (the dependent one) first.

    ``superposition(track) -> float`` is the measured superposition error (a method
    that fails it is the one to change).
    """
    out = []
    for d in differences(ta, tb):
        if d.what == "method":
            bad_a, bad_b = superposition(ta) > 1e-9, superposition(tb) > 1e-9
            if bad_a and not bad_b:
                out.append(f"use {tb.method} for both ({a} uses {ta.method})")
            elif bad_b and not bad_a:
                out.append(f"use {ta.method} for both ({b} uses {tb.method})")
            elif bad_a and bad_b:
                out.append(f"use tcb for both ({a} uses {ta.method}, {b} uses {tb.method})")
            else:
                out.append(f"use {tb.method} for both ({a} uses {ta.method})")
        elif d.what == "ends":
            out.append(f"use {tb.ends} ends for both ({a} has {ta.ends} ends)")
        elif d.what == "period":
            out.append(f"use period: {tb.period:g} for both ({a} loops every {ta.period:g} frames)")
        elif d.what == "key":
            lacks = b if d.a_has else a
            out.append(
                f"add a key to {lacks} at {at_t(d.t)} (`inbetween fix` inserts {lacks}'s own drawing there)"
            )
        else:
            out.append(f"set {d.what} {d.b_value:g} on {a}'s key at {at_t(d.t)}, or {d.a_value:g} on {b}'s")
    return out
