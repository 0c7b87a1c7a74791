"""A curve with one key does not move: it is conformal with any track whose weights sum to one."""

from __future__ import annotations

import numpy as np
import pytest

from inbetween_cli.constraints.check import Checker
from inbetween_cli.constraints.parts import expand
from inbetween_cli.scene.model import Scene
from inbetween_cli.timeline import compile_scene, drawing_times, frame_numbers


def scene(method: str = "tcb") -> Scene:
    return Scene.model_validate(
        {
            "inbetween": 1,
            "canvas": {"width": 200, "height": 200},
            "timing": {"frames": [0, 24]},
            "interpolation": {"method": method},
            "curves": {
                "floor": {"basis": "polyline", "keys": [{"t": 0, "cvs": [[0, 150], [200, 150]]}]},
                "leg": {
                    "basis": "polyline",
                    "keys": [
                        {"t": 0, "cvs": [[50, 150], [60, 50]]},
                        {"t": 12, "cvs": [[50, 150], [90, 60]], "tension": 0.3, "bias": -0.4},
                        {"t": 24, "cvs": [[50, 150], [40, 50]]},
                    ],
                },
            },
            "constraints": [
                {
                    "name": "foot",
                    "kind": "point",
                    "a": {"curve": "leg", "at": "start"},
                    "b": {"curve": "floor", "at": 0.25},
                }
            ],
        }
    )


def check(s: Scene):  # type: ignore[no-untyped-def]
    frames = frame_numbers(s.timing)
    checker = Checker(compile_scene(s), frames, drawing_times(s.timing, frames))
    return checker.check_many(expand(s))[0].parts[0]


@pytest.mark.parametrize("method", ["linear", "catmull-rom", "tcb", "natural", "step"])
def test_static_curve_is_conformal_with_a_moving_one(method: str) -> None:
    part = check(scene(method))
    assert part.criteria["conformity"].ok, part.criteria["conformity"].reason
    assert "floor has one key" in part.criteria["conformity"].reason
    assert part.verdict == "guaranteed"
    assert part.max_residual < 1e-9


def test_static_curve_needs_weights_summing_to_one(monkeypatch: pytest.MonkeyPatch) -> None:
    from inbetween_cli.geom import trajectory

    real = trajectory.interpolate

    def leaky(track, keys, t):  # type: ignore[no-untyped-def]
        out = real(track, keys, t)
        return out * 0.9 if len(track.times) > 1 else out  # weights sum to 0.9

    monkeypatch.setattr(trajectory, "interpolate", leaky)
    part = check(scene())
    reason = part.criteria["conformity"].reason
    assert not part.criteria["conformity"].ok
    assert "floor has one key" in reason and "does not keep a still point still" in reason
    assert "do not sum to one (off by 0.1)" in (part.criteria["conformity"].detail or "")
    assert part.verdict != "guaranteed"
    assert np.isfinite(part.max_residual)
