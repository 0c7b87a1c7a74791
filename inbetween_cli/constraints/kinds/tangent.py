"""Pieces shared by the kinds made of tangents (derivative, angle): floors and zero tangents."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..words import at_t, fmt
from .base import PairPart

if TYPE_CHECKING:
    from ..evaluate import Evaluator

Array = NDArray[np.float64]


def tangent_floor(ev: Evaluator, part: PairPart[Any], order: int) -> float:
    """Magnitude below which a derivative counts as zero in relative residuals.

    ``floor = max(s · max_keys(|a^(k)|, |b^(k)|), 1e-300)`` with ``s`` the evaluator's
    ``scale_floor``: round-off, not signal.
    """
    keys = ev.key_index(part.curves)
    size = max(
        float(np.linalg.norm(ev.side(part.a, order, keys), axis=1).max()),
        float(np.linalg.norm(ev.side(part.b, order, keys), axis=1).max()),
    )
    return max(ev.scale_floor * size, 1e-300)


def zero_tangent_note(
    ev: Evaluator,
    part: PairPart[Any],
    idx: Array,
    order: int,
    floor: float,
    sigma: float,
    inferred: bool,
    why: str,
) -> str:
    """Why a tangent or angle part fails at a key when a tangent is zero, else ``""``.

    A zero tangent (no longer than the relative floor, a billionth of the longest
    at the keys; coincident CVs make one) has no direction: an angle with it counts
    as π, and ``a' = σ b'`` holds only if the other side is zero too. A scale σ
    inferred at a first key where a tangent is zero is 0 (or 1), which the later
    keys then fail.

    Parameters
    ----------
    idx : ndarray, shape (1,)
        The failing key's index into ``ev.times``.
    why : str
        What a zero tangent means for this kind.
    inferred : bool
        Whether σ was inferred at the first key (and may be wrong because of it).
    """
    what = "tangent" if order == 1 else f"derivative of order {order}"
    # where CVs coincide exactly, rounding leaves about 1e-14 of the coordinates
    size = max(float(np.abs(ev.rig.curves[n].keys).max()) for n in part.curves)
    zero = max(floor, 1e-9 * max(size, 1.0))

    def zeros(at: Array) -> str:
        found = [w.text for w in (part.a, part.b) if float(np.linalg.norm(ev.side(w, order, at)[0])) <= zero]
        if not found:
            return ""
        if len(found) > 1:
            return f"the {what}s of {' and '.join(found)} are zero at {at_t(float(ev.times[at][0]))}"
        return f"the {what} of {found[0]} is zero at {at_t(float(ev.times[at][0]))}"

    here = zeros(idx)
    if here:
        return f"; {here} (coincident CVs?), so {why}"
    there = zeros(ev.first_key(part.curves)) if inferred else ""
    if there:
        return (
            f"; σ = {fmt(sigma)} was inferred at the first key, where {there} (coincident CVs?);"
            " give scale: or move those CVs apart"
        )
    return ""
