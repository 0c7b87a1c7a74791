"""Verdicts: the one function that decides a part's verdict, and the one verdict order.

A part is ``guaranteed`` when the four association criteria hold (the inbetweening
theorem, docs/theory.md) and nothing measured exceeds its tolerance; ``observed`` when
a criterion fails but every measured residual is within tolerance; ``repaired`` when
it was violated and ``--repair`` brought it within tolerance on every output frame
(:mod:`.repair`); ``violated`` when a residual exceeds its tolerance;
``broken-at-keys`` when it already fails at a key, whatever else holds.
The checker (:mod:`.check`) and ``inbetween report merge`` (:mod:`..report`) both
decide with :func:`decide` and rank with :data:`VERDICTS`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Literal, Protocol, TypeVar, get_args

Verdict = Literal["guaranteed", "observed", "repaired", "violated", "broken-at-keys"]
#: Verdicts from best to worst: the order every comparison of verdicts uses.
VERDICTS: tuple[Verdict, ...] = get_args(Verdict)
#: The association criteria, in the order they are reported.
CRITERIA = ("linear", "keys", "conformity", "unique")


class Passes(Protocol):
    """Anything with an ``ok`` flag: a checker criterion or a report's criterion."""

    @property
    def ok(self) -> bool:
        """Whether the criterion holds."""
        ...


class Measured(Protocol):
    """A part's verdict, largest residual and tolerance (a checker result or a report)."""

    @property
    def verdict(self) -> str:
        """The part's verdict."""
        ...

    @property
    def max_residual(self) -> float:
        """Largest residual measured."""
        ...

    @property
    def tolerance(self) -> float:
        """Tolerance of the residual."""
        ...


M = TypeVar("M", bound=Measured)


def decide(criteria: Mapping[str, Passes], max_residual: float, tolerance: float) -> Verdict:
    """A part's verdict from its criteria and its largest measured residual.

    Parameters
    ----------
    criteria : mapping of str to criterion
        The four criteria of :data:`CRITERIA` (``keys`` among them).
    max_residual : float
        Largest residual over the measured times (0 when none was measured; NaN
        counts as beyond tolerance).
    tolerance : float

    Returns
    -------
    str
        ``broken-at-keys`` if ``keys`` fails; else ``guaranteed`` if every criterion
        holds and ``max_residual <= tolerance``; else ``observed`` if within
        tolerance; else ``violated``.
    """
    if not criteria["keys"].ok:
        return "broken-at-keys"
    within = max_residual <= tolerance
    if within and all(c.ok for c in criteria.values()):
        return "guaranteed"
    return "observed" if within else "violated"


def combine(verdicts: Iterable[str]) -> Verdict:
    """The worst verdict (broken-at-keys > violated > repaired > observed > guaranteed); ``guaranteed`` when none."""
    found = [v for v in verdicts]
    worst = max(found, key=VERDICTS.index) if found else "guaranteed"
    return VERDICTS[VERDICTS.index(worst)]


def severity(part: Measured) -> tuple[int, float]:
    """Sort key of a part's badness: verdict rank, then residual relative to tolerance."""
    return VERDICTS.index(part.verdict), part.max_residual / part.tolerance


def worst(parts: Iterable[M]) -> M:
    """The worst part by :func:`severity` (the first among equals)."""
    return max(parts, key=severity)


class Unitful(Measured, Protocol):
    """A measured part with a unit."""

    @property
    def unit(self) -> str:
        """Unit of the residual."""
        ...


U = TypeVar("U", bound=Unitful)

#: Units an animator reads a constraint in (a relative tangent ratio is detail).
ANIMATOR_UNITS = ("px", "degrees", "% of A₀")


def headline(parts: Iterable[U]) -> U:
    """The part a constraint's figures are from: the worst in :data:`ANIMATOR_UNITS`, else the worst.

    An ``attach`` is headed by its point's gap in px, not by its tangent's ratio.
    """
    found = list(parts)
    readable = [p for p in found if p.unit in ANIMATOR_UNITS]
    return worst(readable or found)
