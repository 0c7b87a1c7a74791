"""samples/balloon.yaml: the animated surface sample shows what its description says."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from inbetween_cli.scene.load import read_scene
from inbetween_cli.surface import frames

BALLOON = Path(__file__).resolve().parents[2] / "samples" / "balloon.yaml"


def test_the_balloon_ties_and_measures() -> None:
    result = frames.build(read_scene(BALLOON), ".obj", samples=2)
    verdicts = {r.name: r.verdict for r in result.ties}
    assert verdicts == {
        "string-on-knot": "guaranteed",
        "equator-on-balloon": "guaranteed",
        "band-on-balloon": "violated",
    }
    band = result.ties[2]
    assert band.criteria["keys"].ok and not band.criteria["conformity"].ok
    assert band.max_residual > 1.0  # visibly off the surface between keys
    assert all(r.max_residual == 0.0 for r in result.ties[:2])  # the theorem: exact here
    m = result.measures["balloon"]
    assert m.volume is not None and result.frames.tolist() == list(range(49))
    # blown up: the volume grows about 80 times from the first key to the last
    assert 50 < m.volume[-1] / m.volume[0] < 120 and np.all(np.diff(m.volume) > 0)
    assert np.all(m.area_error < 1e-3 * m.area)
