"""Part kinds, one module each, and the registry that maps kind names to them.

Importing this package registers every built-in kind (see :mod:`.base`).
"""

from __future__ import annotations

from . import angle, area, coincide, contact, derivative, distance, inclusion, point, side
from .angle import AnglePart
from .area import AreaPart
from .base import PART_KINDS, SCENE_KINDS, LinearMap, NoParams, PairPart, Part, expands, register
from .coincide import CoincidePart
from .contact import ContactPart, ContactTangentPart
from .derivative import DerivativePart
from .distance import DistancePart
from .inclusion import InclusionPart, InsidePart, OutsidePart
from .point import PointPart
from .side import AbovePart, BelowPart, SidePart

__all__ = [
    "PART_KINDS",
    "SCENE_KINDS",
    "AbovePart",
    "BelowPart",
    "ContactPart",
    "ContactTangentPart",
    "AnglePart",
    "AreaPart",
    "CoincidePart",
    "DerivativePart",
    "DistancePart",
    "InclusionPart",
    "InsidePart",
    "LinearMap",
    "NoParams",
    "OutsidePart",
    "PairPart",
    "Part",
    "PointPart",
    "SidePart",
    "angle",
    "area",
    "coincide",
    "contact",
    "derivative",
    "distance",
    "expands",
    "inclusion",
    "point",
    "register",
    "side",
]
