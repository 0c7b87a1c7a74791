"""The checker's words: number formats and the reasons of the criteria every kind shares.

Reasons say what holds or fails and what to act on. The reasons of a kind's own
``linear`` criterion and its labels live with the kind (:mod:`.kinds`).
"""

from __future__ import annotations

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


def primed(text: str) -> str:
    """``nose' at start`` from ``nose at start``: the derivative at a point, for labels."""
    return text.replace(" at ", "' at ", 1)


# --- keys ---------------------------------------------------------------------------------


def keys_hold(curves: tuple[str, ...], t: float, residual: float, unit: str) -> str:
    """Criterion 2 holds: the worst key and its residual."""
    return f"holds at every key of {', '.join(curves)} (worst {at_t(t)}: {fmt(residual)} {unit})"


def keys_fail(t: float, residual: float, unit: str, tolerance: float) -> str:
    """Criterion 2 fails at the key ``t``."""
    return f"fails at the key {at_t(t)}: residual {fmt(residual)} {unit} > tolerance {fmt(tolerance)}"


# --- linear (shared parts) ------------------------------------------------------------------


def moving_parameter(curve: str, text: str) -> str:
    """Criterion 1 fails: a parameter of ``curve`` moves between keys (``text``: ``nose at (...)``)."""
    return f'the parameter of {curve} moves between keys {text.split(" at ", 1)[1]}: not one fixed linear map (docs/theory.md, "What is not a linear map")'


def weights_sum(text: str, deviation: float) -> str:
    """An affine map holds: every frame's weights sum to one."""
    return f"{text}; every frame's weights sum to one (within {fmt(deviation)})"


def weights_do_not_sum(text: str, curve: str, deviation: float) -> str:
    """An affine map fails: ``curve``'s weights do not sum to one (extension A)."""
    return f"{text}, but the weights of {curve} do not sum to one (off by {fmt(deviation)}), so the offset is not kept (extension A)"


# --- conformity -----------------------------------------------------------------------------


def one_curve(name: str) -> str:
    """Criterion 3 holds trivially: one curve."""
    return f"one curve ({name}): its CVs share one trajectory"


def none_moves(names: tuple[str, ...]) -> str:
    """Criterion 3 holds: every curve has one key."""
    return f"{' and '.join(names)} each have one key: none of them moves"


def static_but_unsummed(static: str, moving: str, deviation: float) -> str:
    """Criterion 3 fails: a curve that does not move, another whose weights do not sum to one."""
    return (
        f"{static} has one key (it does not move), but the weights of {moving} do not sum "
        f"to one (off by {fmt(deviation)}), so {moving} does not stay on it"
    )


def static_note(static: list[str], moving: list[str]) -> str:
    """Which curves have one key, and that the others' weights sum to one."""
    held = ", ".join(static)
    return (
        f"{held} {'has' if len(static) == 1 else 'have'} one key and {', '.join(moving)}'s weights sum to one"
    )


def static_conformal(note: str) -> str:
    """Criterion 3 holds: one moving curve, the rest static (extension A)."""
    return f"{note}: a curve that does not move is conformal with it (extension A)"


def same_weights(names: tuple[str, ...], support: str, note: str) -> str:
    """Criterion 3 holds: equal weights."""
    also = f"; {note}" if note else ""
    return f"{' and '.join(names)} interpolate their CVs with the same weights (support: {support}){also}"


def different_weights(reasons: list[str], diff: float, support: str) -> str:
    """Criterion 3 fails: why the tracks differ (or by how much their weights do)."""
    shown = reasons or [f"their weights differ by up to {fmt(diff)}"]
    return "; ".join(shown) + f" (support: {support})"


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


# --- unique -------------------------------------------------------------------------------


def not_superposable(name: str, method: str, error: float) -> str:
    """Criterion 4 fails: the method is not linear in the data."""
    return f"{name} uses {method}: superposition on random data fails by {fmt(error)}, so its trajectories are not linear in the data"


def ill_conditioned(name: str, method: str, cond: float, limit: float) -> str:
    """Criterion 4 fails: the global system is (numerically) singular."""
    return f"{name} uses {method}: its global system is ill-conditioned (condition number {fmt(cond)} > {fmt(limit)}); keys too close in time"


def linear_and_unique(name: str, method: str, error: float, cond: float | None) -> str:
    """Criterion 4 holds (with the condition number of a global system, when there is one)."""
    extra = f", condition number {fmt(cond)}" if cond is not None else ""
    return f"{name} uses {method}: linear in the data (superposition error {fmt(error)}) and unique{extra}"
