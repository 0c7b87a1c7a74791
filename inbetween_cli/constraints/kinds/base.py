"""What a part kind is: the base class every kind derives from, and the kind registry.

A *part* is a primitive constraint (docs/theory.md, "constraints"); its class (its
*kind*) knows, in one place:

- its residual at measured times (:meth:`Part.residual`), in :attr:`Part.unit`;
- the quantities it infers from the first key, as a frozen dataclass
  (:meth:`Part.params`);
- whether it is a linear map of the CVs, and why (:meth:`Part.linear`);
- why it fails at a key, when it can say more than the number (:meth:`Part.key_note`);
- where ``inbetween snap`` moves its ``a`` side (:meth:`Part.snappable`,
  :meth:`Part.prepare_snap`, :meth:`Part.snap_target`);
- the linear map of the CVs it is, when it is one (:meth:`Part.linear_map`): what
  ``--repair`` keeps exact while it moves a frame's CVs;
- its largest residual over continuous time, when it has an exact one
  (:meth:`Part.bound`, with the polynomials of :mod:`..bounds`);
- its words: its label, and the reasons of its ``linear`` criterion;
- what the review overlay draws for it (:attr:`Part.glyph`).

The checker, detection, snap and the report ask the kind, never its name. A kind
registers itself with :func:`register`, and the scene constraints it is made from
with :func:`expands`; adding a kind is one module.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar, Generic, TypeVar

import numpy as np
from numpy.typing import NDArray

from ..where import Where

if TYPE_CHECKING:
    from ...timeline import Rig
    from ..bounds import Bound
    from ..criteria import Criterion
    from ..evaluate import Evaluator
    from ..parts import Builder

Array = NDArray[np.float64]

#: How close (relative) the keys must be to an angle's or distance's restricted form
#: for snap to impose that form (making the part linear, hence guaranteed); farther
#: away, snap only makes the value hold in each key.
RESTRICTED_NEAR = 1e-2


@dataclass(frozen=True, eq=False)
class LinearMap:
    """A part as an affine map of the CVs: ``Σ_i R_i X_i M_iᵀ = τ``.

    Attributes
    ----------
    terms : tuple of (curve, R, M)
        ``R`` shape (k, n) (basis rows on the curve's CVs ``X``, shape (n, dim)) and
        ``M`` shape (dim, dim) (a coefficient on the coordinates, e.g. ``−σ Rot(φ)``).
    offset : ndarray, shape (k, dim)
        ``τ``; zero for a linear map.
    """

    terms: tuple[tuple[str, Array, Array], ...]
    offset: Array


@dataclass(frozen=True)
class NoParams:
    """The parameters of a kind that infers nothing from the keys."""


P = TypeVar("P")


@dataclass(frozen=True, kw_only=True)
class Part(Generic[P]):
    """A primitive constraint; subclasses are the kinds.

    Attributes
    ----------
    kind : str (class)
        The name in the report (``point``, ``derivative``, ...).
    unit : str (class)
        Unit of the residual and the tolerance.
    glyph : str (class)
        What the review overlay draws for it: ``tint`` (its curve tinted, and its
        value; the default), ``ends`` (both points, and the gap between them),
        ``directions`` (both derivatives as arrows from ``a``'s point, and the angle
        between them) or ``closest`` (the closest points of its two curves).
    label : str
        As a user reads it: ``point: nose at end = head at 1.5``.
    tolerance : float
    """

    kind: ClassVar[str]
    unit: ClassVar[str]
    glyph: ClassVar[str] = "tint"
    label: str
    tolerance: float

    # --- what it involves ---------------------------------------------------------------

    @property
    def curves(self) -> tuple[str, ...]:
        """Curves involved, without repeats."""
        raise NotImplementedError

    @property
    def sides(self) -> tuple[tuple[Where, int], ...]:
        """The points it compares and the derivative order at each (none for whole curves)."""
        return ()

    @property
    def marker(self) -> Where | None:
        """The point drawn in the overlay (the ``a`` side), or ``None``."""
        return None

    @property
    def moving(self) -> bool:
        """Whether a parameter changes between keys."""
        return any(w.moving is not None for w, _ in self.sides)

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """Tolerance when the scene gives none (or one in another unit)."""
        raise NotImplementedError

    # --- measuring ----------------------------------------------------------------------

    def params(self, ev: Evaluator) -> P:
        """Quantities inferred from the first key (σ, φ, τ, δ, A₀, floors)."""
        raise NotImplementedError

    def residual(self, ev: Evaluator, idx: slice | Array, params: P) -> Array:
        """Residual at ``ev.times[idx]``; shape (m,), in :attr:`unit`, 0 when it holds exactly."""
        raise NotImplementedError

    def repair_residual(self, ev: Evaluator, idx: slice | Array, params: P) -> Array | None:
        """The residual as a vector whose norm is :meth:`residual`; shape (m, k), or ``None``.

        ``--repair`` drives the vector toward the ball of its goal: a gap between two
        points is a smooth vector, where its length has a kink at 0 and turns with the
        gap's direction. The rows of ``idx`` are the solver's small moves of its first
        row: the norm must be the residual on the first row and agree with it to first
        order on the others (a kind may hold what it finds on the first row, such as
        closest points, for the rest). ``None``: the scalar residual is all there is.
        """
        return None

    # --- criteria and their words -------------------------------------------------------

    def linear(self, ev: Evaluator, params: P) -> Criterion:
        """Criterion 1 at fixed parameters: whether it is a linear (or affine) map ``A x = b`` of the CVs."""
        raise NotImplementedError

    def key_note(self, ev: Evaluator, idx: Array, params: P) -> str:
        """More on why it fails at the key ``ev.times[idx]`` (``"; ..."``), or ``""``."""
        return ""

    def note(self, params: P) -> str:
        """What the headline needs besides the residual (``A₀ = 1.23e+04 px²``), or ``""``."""
        return ""

    def linear_map(self, ev: Evaluator, params: P) -> LinearMap | None:
        """The affine map of the CVs the part is at fixed parameters, or ``None`` (not one).

        Asked only of parts whose ``linear`` criterion holds: ``--repair`` moves CVs
        inside the null space of these maps, so a guaranteed part stays exact.
        """
        return None

    def bound(self, ev: Evaluator, params: P, span: tuple[float, float]) -> Bound | None:
        """Its exact largest residual over the times ``span = (t₀, t₁)``, or ``None`` (none).

        ``None``, the default, makes the checker report the sampled maximum
        (``exact: false``). Asked by :func:`~..bounds.part_bound` only when
        ``t₀ < t₁`` and every curve of the part is on a linear method (its CVs are
        polynomials in ``t`` between keys); a kind whose residual comes from such
        polynomials gives where it peaks on each piece to :func:`~..bounds.exact_bound`.
        """
        return None

    # --- snap ---------------------------------------------------------------------------

    def snappable(self, rig: Rig) -> bool:
        """Whether ``inbetween snap`` moves keys to make it hold."""
        return False

    def prepare_snap(self, ev: Evaluator, params: P) -> object:
        """What :meth:`snap_target` needs, decided once from the keys as written."""
        return params

    def snap_target(self, plan: object, rig: Rig, t: float) -> tuple[Array, Array]:
        """``(row, target)`` at key time ``t``: the ``a`` side ``row @ X`` must equal ``target``.

        ``row`` has shape (n,) (basis row on the ``a`` curve's CVs ``X``, shape (n, dim)),
        ``target`` shape (dim,), computed from the ``b`` side in ``rig``.
        """
        raise NotImplementedError


@dataclass(frozen=True, kw_only=True)
class PairPart(Part[P]):
    """A part between a point (or derivative) ``a`` and one ``b`` on curves.

    ``a`` is the side ``inbetween snap`` moves; ``order`` the derivative order at both.
    The overlay draws both ends (:attr:`Part.glyph`) unless the kind says otherwise.
    """

    glyph = "ends"
    a: Where
    b: Where
    order: int = 0

    @property
    def curves(self) -> tuple[str, ...]:
        """``a``'s and ``b``'s curves, without repeats."""
        return tuple(dict.fromkeys((self.a.curve, self.b.curve)))

    @property
    def sides(self) -> tuple[tuple[Where, int], ...]:
        """``a`` and ``b``, each at :attr:`order`."""
        return ((self.a, self.order), (self.b, self.order))

    @property
    def marker(self) -> Where | None:
        """The ``a`` side."""
        return self.a

    def snappable(self, rig: Rig) -> bool:
        """Linear kinds snap at fixed parameters (a moving one is no fixed map)."""
        return not self.moving

    def pair_map(self, ev: Evaluator, matrix: Array | None, offset: Array | None) -> LinearMap | None:
        """``a^(k) − M b^(k) = τ`` as a :class:`LinearMap` (``M`` identity, ``τ`` zero when ``None``).

        ``None`` when a side moves (no fixed map).
        """
        if self.moving:
            return None
        a, b = self.a, self.b
        basis_a, basis_b = ev.rig.curves[a.curve].basis, ev.rig.curves[b.curve].basis
        dim = ev.rig.curves[a.curve].dim
        row_a = basis_a.matrix(np.array([a.seg]), np.array([a.local]), self.order)
        row_b = basis_b.matrix(np.array([b.seg]), np.array([b.local]), self.order)
        m = np.eye(dim) if matrix is None else np.asarray(matrix, dtype=np.float64)
        tau = np.zeros((1, dim)) if offset is None else np.asarray(offset, dtype=np.float64).reshape(1, dim)
        return LinearMap(((a.curve, row_a, np.eye(dim)), (b.curve, row_b, -m)), tau)

    def snap_sides(self, rig: Rig, t: float) -> tuple[Array, Array]:
        """``(row, eb)`` at time ``t``: ``a``'s basis row (n,) and ``b``'s value (dim,)."""
        a, b = self.a, self.b
        time = np.array([t])
        row = a.rows(rig.curves[a.curve].basis, time, self.order)[0]
        eb = (b.rows(rig.curves[b.curve].basis, time, self.order) @ rig.curves[b.curve].cvs(time)[0])[0]
        return row, eb


def mapped(matrix: tuple[tuple[float, ...], ...] | None, eb: Array) -> Array:
    """Rows of ``eb`` (m, dim) mapped by ``M`` (dim, dim): ``eb @ Mᵀ``, or ``eb`` when no matrix.

    Written as an ``einsum`` so each row's result does not depend on the others (BLAS
    may block rows differently by count).
    """
    if matrix is None:
        return eb
    return np.einsum("md,ed->me", eb, np.array(matrix, dtype=np.float64))


# --- the registry -----------------------------------------------------------------------

#: Part kinds by name.
PART_KINDS: dict[str, type[Part[Any]]] = {}
#: A scene constraint's expansion into parts: ``(builder, constraint) -> parts``.
Expander = Callable[["Builder", Any], Iterable[Part[Any]]]
#: Expansions by the scene's ``kind:`` name.
SCENE_KINDS: dict[str, Expander] = {}

K = TypeVar("K", bound=type[Part[Any]])


def register(cls: K) -> K:
    """Class decorator: make ``cls`` the part kind named ``cls.kind``.

    Raises
    ------
    ValueError
        Another class already has that name.
    """
    known = PART_KINDS.get(cls.kind)
    if known is not None and known is not cls:
        raise ValueError(f"part kind {cls.kind!r} is already {known.__qualname__}")
    PART_KINDS[cls.kind] = cls
    return cls


def expands(*names: str) -> Callable[[Expander], Expander]:
    """Decorator: ``fn(builder, constraint)`` expands the scene constraints of these kinds.

    Raises
    ------
    ValueError
        A name already has another expansion.
    """

    def deco(fn: Expander) -> Expander:
        for name in names:
            known = SCENE_KINDS.get(name)
            if known is not None and known is not fn:
                raise ValueError(f"scene constraint kind {name!r} already expands with {known.__qualname__}")
            SCENE_KINDS[name] = fn
        return fn

    return deco
