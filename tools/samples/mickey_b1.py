"""Mickey's nose problem (Hardock 1989, Fig. 1.3, constraint form B.1).

The drawing of mickey.yaml, but the nose sits at a different head parameter in each
key (head 1.5 at t=0, 0.9 at t=24, 1.2 at t=48). Every key is drawn attached and
tangent, yet the constraint is not one fixed linear map: in the inbetweens the head's
point moves along the head while the nose's start follows its own trajectory, and
the curves fly apart. The nose's first two CVs are written at full precision so that
the keys hold exactly (snap leaves parameter-varying constraints alone).

Expected verdict: nose-on-head violated (linear: the parameter of head moves
between keys).
"""

from __future__ import annotations

from . import mickey
from .text import key, scene_text

SNAP = False
PARAMS = {0: 1.5, 24: 0.9, 48: 1.2}


def text() -> str:
    """The scene, after its opening comment."""
    heads = mickey.heads()
    noses = [mickey.nose(h, PARAMS[t]) for t, h in zip(mickey.ANGLES, heads, strict=True)]
    keys = [key(t, n, mickey.TCB.get(t, ""), (0, 1)) for t, n in zip(mickey.ANGLES, noses, strict=True)]
    return scene_text(
        [mickey.head_lines(heads), mickey.nose_lines(keys)],
        [
            "{name: nose-on-head, kind: attach, a: {curve: nose, at: start}, "
            "b: {curve: head, at: {0: 1.5, 24: 0.9, 48: 1.2}}}"
        ],
    )
