"""Mickey's head and nose (Hardock 1989, Fig. 1.2, constraint form B.2).

The head is a closed cubic Bézier (4 segments, parameter 0..4); the nose is an open
cubic Bézier bulb. In every key the nose starts ON the head at the fixed head
parameter 1.5 and leaves along it: nose(0) = head(1.5), nose'(0) = 0.5 · head'(1.5);
its end rests on head(1.25). Each key is a rotation of the first about the head's
centre (0°, +35°, -25°). Both curves share key times and TCB parameters, so the
inbetweens stay attached and tangent, while the head's enclosed area shrinks and
grows (area is not a linear constraint).

Expected verdicts: nose-on-head (attach: point + tangent) guaranteed, with residuals
at round-off level on every frame; head-area violated (linear: an area is quadratic
in the CVs): interpolated CVs of a rotation cut the corners, and the area drops by
about a quarter between the keys. Compare mickey-b1.yaml (Fig. 1.3) and clamped.yaml.
"""

from __future__ import annotations

import numpy as np

from .shapes import Array, attached, on_curve, oval, rotate
from .text import Key, curve_lines, key, scene_text

SNAP = False
CENTRE = np.array([270.0, 250.0])
RX, RY = 118.0, 104.0
ANGLES = {0: 0.0, 24: 35.0, 48: -25.0}  # key time → rotation in degrees (y down: clockwise)
SIGMA = 0.5
U_ATTACH = 1.5
#: The nose bulb in the attachment frame: a along head'(u) (down the head's front at
#: 1.5), b along the outward normal. CVs 0, 1 and 6 are overwritten by the attachments.
NOSE_LOCAL = np.array([[0, 0], [0, 0], [40, 95], [5, 95], [-30, 95], [-46, 30], [0, 0]], dtype=np.float64)
TCB = {24: ", tension: 0.2, continuity: 0, bias: -0.1"}
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 640, height: 480, background: "#ffffff"}',
    "timing:",
    "  fps: 24",
    "  frames: [0, 48]",
    "  on: 1",
    "interpolation:",
    "  method: tcb",
    "  ends: natural",
]


def snap_head(head: Array) -> Array:
    """Round to thousandths, nudging CVs 3 and 6 so that the attachment at 1.5 is exact.

    ``head(1.5) = (P3 + 3 P4 + 3 P5 + P6)/8`` and ``head'(1.5)/6 = (P6 + P5 - P4 - P3)/8``
    are whole thousandths when both sums (in thousandths) are multiples of 8; CVs 3 and
    6 move by at most 0.004 to get there.
    """
    milli = np.round(head * 1000).astype(np.int64)
    for c in range(2):
        best = None
        for d3 in range(-4, 5):
            for d6 in range(-4, 5):
                p3, p4, p5, p6 = milli[3, c] + d3, milli[4, c], milli[5, c], milli[6, c] + d6
                if (p3 + 3 * p4 + 3 * p5 + p6) % 8 == 0 and (p6 + p5 - p4 - p3) % 8 == 0:
                    cost = d3 * d3 + d6 * d6
                    if best is None or cost < best[0]:
                        best = (cost, d3, d6)
        assert best is not None
        milli[3, c] += best[1]
        milli[6, c] += best[2]
    out: Array = milli / 1000.0
    return out


def exact_heads() -> list[Array]:
    """The head's keys as drawn: rotations of the ellipse about :data:`CENTRE`."""
    base = oval(CENTRE, RX, RY, -135)
    return [rotate(base, deg, CENTRE) for deg in ANGLES.values()]


def heads() -> list[Array]:
    """The head's keys, rounded with an exact attachment at 1.5 (:func:`snap_head`)."""
    return [snap_head(h) for h in exact_heads()]


def nose(head: Array, u: float, frame: Array | None = None) -> Array:
    """The nose's CVs: attached at ``head(u)`` (point, tangent σ = 1/2), its end on ``head(u - 1/4)``.

    The bulb is laid out in the tangent frame of ``frame`` (default ``head``).
    """
    cvs = attached(head, u, NOSE_LOCAL, SIGMA, frame=frame)
    cvs[6] = on_curve(head, u - 0.25, closed=True)
    return cvs


def attachment_error(hs: list[Array], noses: list[Array]) -> float:
    """Largest attachment error over the keys (point and tangent)."""
    err = 0.0
    for h, n in zip(hs, noses, strict=True):
        err = max(err, float(np.abs(on_curve(n, 0.0) - on_curve(h, U_ATTACH, True)).max()))
        err = max(
            err, float(np.abs(on_curve(n, 0.0, order=1) - SIGMA * on_curve(h, U_ATTACH, True, 1)).max())
        )
    return err


def head_lines(hs: list[Array]) -> list[str]:
    """The head curve of mickey.yaml and mickey-b1.yaml."""
    return curve_lines(
        "head",
        [
            "basis: bezier",
            "degree: 3",
            "closed: true",
            'style: {stroke: "#222222", width: 3, fill: "#f4d3b0"}',
        ],
        [key(t, h, TCB.get(t, "")) for t, h in zip(ANGLES, hs, strict=True)],
    )


def nose_lines(keys: list[Key]) -> list[str]:
    """The nose curve of mickey.yaml and mickey-b1.yaml."""
    return curve_lines(
        "nose",
        ["basis: bezier", 'style: {stroke: "#222222", width: 3}', "interpolation: {method: tcb}"],
        keys,
    )


def text() -> str:
    """The scene, after its opening comment.

    The noses' bulbs are laid out on the unrounded heads and rounded to thousandths;
    their first two CVs, ``head(1.5)`` and ``head(1.5) + head'(1.5)/6`` of the rounded
    head, are whole thousandths already (:func:`snap_head`), so the attachment is exact.
    """
    hs = heads()
    noses = [np.round(nose(h, U_ATTACH, e), 3) for h, e in zip(hs, exact_heads(), strict=True)]
    err = attachment_error(hs, noses)
    assert err < 1e-9, err
    return scene_text(
        [head_lines(hs), nose_lines([key(t, n, TCB.get(t, "")) for t, n in zip(ANGLES, noses, strict=True)])],
        [
            "{name: nose-on-head, kind: attach, a: {curve: nose, at: start}, b: {curve: head, at: 1.5}}",
            "{name: head-area, kind: area, curve: head}",
        ],
        fields=FIELDS,
    )
