"""The ``values`` and ``depth`` resource limits hold for JSON scenes as they do for YAML."""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest
import yaml

from inbetween_cli.errors import SceneError
from inbetween_cli.limits import DEFAULT
from inbetween_cli.scene.load import read_scene
from inbetween_cli.scene.source import SourceError, _json_bounds, _json_over_limit, parse
from tests.conftest import invoke

SAMPLE = Path(__file__).resolve().parents[2] / "samples" / "walk-cycle.json"


def _as_yaml(data: object) -> str:
    class Dumper(yaml.SafeDumper):
        pass

    def flow(dumper: yaml.SafeDumper, value: list[object]) -> yaml.Node:
        return dumper.represent_sequence(
            "tag:yaml.org,2002:seq", value, flow_style=all(not isinstance(v, dict) for v in value)
        )

    Dumper.add_representer(list, flow)
    return yaml.dump(data, Dumper=Dumper, sort_keys=False, width=1 << 30)


def _refusal(path: str, text: str, limit: str) -> str:
    with pytest.raises(SceneError) as info:
        read_scene(path, text, DEFAULT.with_overrides([limit]))
    [problem] = info.value.problems
    return str(problem)


@pytest.mark.parametrize("limit", ["values=5", "depth=2"])
def test_cli_refuses_a_json_scene_past_a_limit(limit: str) -> None:
    result = invoke("validate", SAMPLE, "--limit", limit)
    assert result.exit_code == 2
    name = limit.partition("=")[0]
    assert f"--limit {name}=N" in result.stderr
    assert f"{SAMPLE}:" in result.stderr


def test_json_refusal_is_located_at_the_value_past_the_limit() -> None:
    text = '{\n  "inbetween": 1,\n  "canvas": {"width": 64, "height": 48}\n}\n'
    # values in document order: the root, 1, canvas, 64, 48 (keys are not values)
    with pytest.raises(SourceError) as info:
        parse(text, "json", max_nodes=4)
    assert (info.value.line, info.value.column) == (3, 37)
    assert info.value.message == "the document has more than 4 values; raise it with --limit values=N"
    with pytest.raises(SourceError) as info:
        parse(text, "json", max_depth=1)
    assert (info.value.line, info.value.column) == (3, 23)  # 64: two containers around it
    assert info.value.message == "nested deeper than 1 levels; raise it with --limit depth=N"
    assert parse(text, "json", max_nodes=5, max_depth=2).data["canvas"]["height"] == 48


@pytest.mark.parametrize("limit", ["values=5", "values=200", "depth=2", "depth=6", "depth=7"])
def test_json_and_yaml_agree_on_the_limits(limit: str) -> None:
    """The same scene as JSON and as YAML passes or fails each limit alike."""
    text = SAMPLE.read_text(encoding="utf-8")
    as_yaml = _as_yaml(json.loads(text))
    outcomes = []
    for path, body in (("scene.json", text), ("scene.yaml", as_yaml)):
        try:
            read_scene(path, body, DEFAULT.with_overrides([limit]))
        except SceneError as err:
            [problem] = err.problems
            outcomes.append(f"--limit {limit.partition('=')[0]}=N" in problem.message)
        else:
            outcomes.append(None)
    assert outcomes[0] == outcomes[1], limit
    if limit != "depth=7":  # the scene's numbers sit inside 7 containers
        assert outcomes[0] is True


def test_json_refusal_names_no_path_but_a_position() -> None:
    line = _refusal("scene.json", SAMPLE.read_text(encoding="utf-8"), "depth=2")
    assert line.startswith("scene.json:5:")
    assert line.endswith("nested deeper than 2 levels; raise it with --limit depth=N")


def _random_json(rng: random.Random, depth: int) -> object:
    pick = rng.random()
    if depth <= 0 or pick < 0.35:
        return rng.choice([1, -2.5, "a,b", 'q"[{', "\\", "x\\\\", "[]", None, True, "é"])
    if pick < 0.65:
        return [_random_json(rng, depth - 1) for _ in range(rng.randint(0, 3))]
    ends = ["", "[", "\\\\", ","]
    return {f"k{i}" + rng.choice(ends): _random_json(rng, depth - 1) for i in range(rng.randint(0, 3))}


def _exact(data: object, depth: int = 0) -> tuple[int, int]:
    """(values, deepest value's depth), the plain recursive way."""
    if isinstance(data, dict):
        data = list(data.values())
    if isinstance(data, list):
        counts = [_exact(v, depth + 1) for v in data]
        return 1 + sum(c for c, _ in counts), max([depth] + [d for _, d in counts])
    return 1, depth


def test_cheap_bounds_never_undercount() -> None:
    """The text bounds are at least the exact counts, whatever strings and escapes hold."""
    rng = random.Random(7)
    for _ in range(400):
        data = _random_json(rng, 6)
        for text in (json.dumps(data), json.dumps(data, indent=1, ensure_ascii=False)):
            values, depth = _exact(data)
            bound_values, bound_depth = _json_bounds(text)
            assert bound_values >= values and bound_depth >= depth, text
            assert _json_over_limit(data, values, depth) is None
            if values > 1:
                assert _json_over_limit(data, values - 1, depth) is not None
            if depth > 0:
                assert _json_over_limit(data, values, depth - 1) is not None
