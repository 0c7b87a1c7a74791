"""The generators of ``samples/``: one module per sample, over shared shapes and text.

Each sample module's docstring is the sample's description (the opening comment of a
YAML sample, the ``description`` field of a JSON one), its ``text()`` writes the rest
of the file, and ``SNAP`` says whether the keys are then snapped onto the scene's
linear constraints with the code of ``inbetween snap`` (drawn at three decimals, then
snapped: the full-precision numbers are the CVs it moved). ``make samples`` writes
them all; ``tests/test_samples.py`` fails when a committed sample is not what its
generator makes.
"""

from __future__ import annotations

import importlib
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent.parent
SAMPLES_DIR = ROOT / "samples"

#: sample file → its generator module (in ``tools/samples/``).
SAMPLES: dict[str, str] = {
    "mickey.yaml": "mickey",
    "mickey-b1.yaml": "mickey_b1",
    "clamped.yaml": "clamped",
    "tcb-mismatch.yaml": "tcb_mismatch",
    "fillet.yaml": "fillet",
    "t-junction.yaml": "t_junction",
    "intersection.yaml": "intersection",
    "two-point-loop.yaml": "two_point_loop",
    "join.yaml": "join",
    "angle-distance.yaml": "angle_distance",
    "angle-distance-free.yaml": "angle_distance_free",
    "bouncing-ball.yaml": "bouncing_ball",
    "gallery.yaml": "gallery",
    "walk-cycle.json": "walk_cycle",
    "lantern-cycle.yaml": "lantern_cycle",
    "vase.yaml": "vase",
    "branch-tube.yaml": "branch_tube",
    "balloon.yaml": "balloon",
    "coincide.yaml": "coincide",
    "pendulum.yaml": "pendulum",
    "mickey-contact.yaml": "mickey_contact",
    "ball-floor.yaml": "ball_floor",
}


def generator(name: str) -> ModuleType:
    """The module that generates sample file ``name``."""
    return importlib.import_module(f"{__name__}.{SAMPLES[name]}")


def generate(name: str) -> str:
    """The text of ``samples/<name>`` as its generator makes it (snapped where it says so)."""
    from .text import comment

    module = generator(name)
    body: str = module.text()
    if name.endswith(".json"):
        return body
    source = f"tools/samples/{SAMPLES[name]}.py"
    text = comment(module.__doc__, source) + body
    return snapped(SAMPLES_DIR / name, text) if module.SNAP else text


def snapped(path: Path, text: str) -> str:
    """``text`` with its keys snapped onto its linear constraints (``inbetween snap``)."""
    from inbetween_cli.scene.load import read_scene
    from inbetween_cli.snap import rewrite, snap_keys

    loaded = read_scene(path, text)
    keys, _ = snap_keys(loaded.scene)
    out: str = rewrite(text, loaded.source, loaded.scene, keys)
    return out
