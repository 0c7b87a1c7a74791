"""Load a scene file into a validated :class:`~.model.Scene`, or raise located problems.

Every problem becomes one :class:`~inbetween_cli.errors.Problem` naming file, line,
column and field path, e.g.
``scene.yaml:14:9: curves.nose.keys[2].cvs: expected 7 control vertices as at t=0, got 6``.
"""

from __future__ import annotations

import difflib
import os
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

from pydantic import TypeAdapter, ValidationError
from pydantic_core import ErrorDetails

from ..errors import Problem, SceneError
from ..limits import DEFAULT, Limits, exceeded
from . import rules
from .model import Constraint, Curve, Interpolation, Scene, Timing
from .source import Path, Source, SourceError, parse

#: Largest scene file read, in bytes (``--limit file-size=N``).
MAX_FILE_BYTES = DEFAULT.file_size


@dataclass(frozen=True)
class LoadedScene:
    """A validated scene with where it came from."""

    path: str
    scene: Scene
    source: Source


def format_path(path: Path) -> str:
    """``("curves", "nose", "keys", 2)`` → ``curves.nose.keys[2]``."""
    out = ""
    for part in path:
        if isinstance(part, float):  # a key time of a moving parameter: 24, not 24.0
            part = f"{part:g}"
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


def _data_path(data: Any, loc: tuple[Any, ...]) -> Path:
    """Keep the parts of a pydantic ``loc`` that index into the data (drops union tags)."""
    out: list[str | int] = []
    here = data
    for part in loc:
        if isinstance(here, dict) and part in here:
            out.append(part)
            here = here[part]
        elif isinstance(here, list) and isinstance(part, int) and 0 <= part < len(here):
            out.append(part)
            here = here[part]
    return tuple(out)


def _message(err: ErrorDetails) -> str:
    kind = err["type"]
    value = err.get("input")
    shown = repr(value) if not isinstance(value, (dict, list)) else type(value).__name__
    if kind in ("float_type", "float_parsing", "int_type", "int_parsing"):
        what = "a whole number" if kind.startswith("int") else "a number"
        return f"expected {what}, got {shown}"
    if kind == "int_from_float":
        return f"expected a whole number, got {shown}"
    if kind == "finite_number":
        return f"expected a finite number, got {shown}"
    ctx = err.get("ctx", {})
    bounds = {
        "greater_than_equal": ("at least", "ge"),
        "greater_than": ("more than", "gt"),
        "less_than_equal": ("at most", "le"),
        "less_than": ("less than", "lt"),
    }
    if kind in bounds:
        words, key = bounds[kind]
        return f"expected a number {words} {ctx.get(key)}, got {shown}"
    if kind in ("too_short", "too_long"):
        words = "at least" if kind == "too_short" else "at most"
        limit = ctx.get("min_length" if kind == "too_short" else "max_length")
        return f"expected {words} {limit} item{'s' if limit != 1 else ''}, got {ctx.get('actual_length')}"
    if kind == "missing":
        return "required field is missing"
    if kind == "literal_error":
        expected = err.get("ctx", {}).get("expected", "")
        options = [o.strip().strip("'") for o in expected.replace(" or ", ", ").split(",")]
        close = difflib.get_close_matches(str(value), options, n=1, cutoff=0.5)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        return f"{shown} is not allowed; expected {expected}{hint}"
    if kind == "union_tag_invalid":
        ctx = err.get("ctx", {})
        options = [o.strip().strip("'") for o in ctx.get("expected_tags", "").split(",")]
        close = difflib.get_close_matches(str(ctx.get("tag")), options, n=1, cutoff=0.5)
        hint = f"did you mean {close[0]!r}?" if close else "expected one of " + ", ".join(options)
        return f"unknown constraint kind {ctx.get('tag')!r}; {hint}"
    if kind == "union_tag_not_found":
        return "a constraint needs a kind (point, tangent, attach, ...)"
    if kind in ("list_type", "tuple_type"):
        return f"expected a list, got {shown}"
    if kind in ("dict_type", "model_type", "model_attributes_type"):
        return f"expected a mapping of fields, got {shown}"
    if kind == "bool_type" or kind == "bool_parsing":
        return f"expected true or false, got {shown}"
    if kind == "string_type":
        return f"expected a string, got {shown}"
    if kind == "string_pattern_mismatch":
        return f"{shown} is not a valid name: use letters, digits, '_', '-' and '.', starting with a letter or '_'"
    return str(err["msg"])


def validate(data: Any, source: Source, file: str) -> Scene:
    """Validate parsed data; raise :class:`SceneError` with every located problem.

    Curves with ``timing_of`` get the other curve's key times, parameters and
    interpolation first (:func:`.rules.resolve_timing`), so the validated model carries
    them like any curve's.
    """
    if not isinstance(data, dict):
        raise SceneError(
            [Problem(file, 1, 1, "", "a scene file is a mapping with inbetween, canvas, timing and curves")]
        )
    curves_data, timing_problems, claimed = rules.resolve_timing(data.get("curves"))
    if claimed:
        data = {**data, "curves": curves_data}
    timing_found = [
        Problem(file, *source.locate(path), format_path(path), msg) for path, msg in timing_problems
    ]
    try:
        scene = Scene.model_validate(data)
    except ValidationError as err:
        problems: list[Problem] = list(timing_found)
        seen: set[str] = {p.path for p in problems}
        for e in err.errors():
            path = _data_path(data, e["loc"])
            if rules.hidden_by_timing(
                tuple(path) + ((e["loc"][-1],) if e["type"] == "missing" else ()),
                e["type"] == "missing",
                claimed,
            ):
                continue
            key = bool(e["loc"]) and e["loc"][-1] == "[key]"  # a bad mapping key: point at the key
            if e["type"] == "unknown_field":
                path = path + (e["ctx"]["field"],)
                key = True
            elif e["type"] == "missing":
                # point at the mapping that lacks it, name the missing field
                path = path + (e["loc"][-1],)
            elif e["type"] == "union_tag_invalid":
                path = path + ("kind",)  # the wrong value is the discriminator's
            name = format_path(path)
            if name in seen:
                continue
            seen.add(name)
            line, col = source.locate(path, key=key)
            problems.append(Problem(file, line, col, name, _message(e)))
        for path, msg in _partial_rules(data):  # the parts that validated may have problems too
            name = format_path(path)
            if name not in seen:
                seen.add(name)
                problems.append(Problem(file, *source.locate(path), name, msg))
        raise SceneError(_in_file_order(problems)) from None
    curves, found, refined = refine_curves(scene.curves)
    if refined:
        scene = scene.model_copy(update={"curves": curves})
        scene._refined = refined
    failed = frozenset(str(path[1]) for path, _ in found)
    found += rules.check_parts(scene, scene.timing, list(enumerate(scene.constraints)), failed)
    if found or timing_found:
        raise SceneError(
            _in_file_order(
                timing_found
                + [Problem(file, *source.locate(path), format_path(path), msg) for path, msg in found]
            )
        )
    return scene


def refine_curves(
    curves: dict[str, Curve],
) -> tuple[dict[str, Curve], list[tuple[Path, str]], dict[str, tuple[Any, ...]]]:
    """Apply ``correspond: refine`` (:func:`.rules.refine_curve`) to every curve that has it.

    Curves with problems of their own are left for :func:`.rules.check` to report.

    Returns
    -------
    curves : dict
        Every curve, refined where asked.
    problems : list of (path, message)
        Keys that cannot be refined (``curves.NAME.keys[i].cvs``).
    refined : dict
        ``{name: (KeyChange per key)}`` of the refined curves.
    """
    out = dict(curves)
    problems: list[tuple[Path, str]] = []
    refined: dict[str, tuple[Any, ...]] = {}
    for name, curve in curves.items():
        if curve.correspond != "refine" or rules.check_curve(name, curve):
            continue
        try:
            out[name], refined[name] = rules.refine_curve(name, curve)
        except ValueError as err:
            text = str(err)
            head, _, rest = text.partition(": ")
            index = head[4:] if head.startswith("key ") else ""
            if index.isdigit() and int(index) < len(curve.keys):
                problems.append(
                    (("curves", name, "keys", int(index), "cvs"), f"cannot refine this key: {rest}")
                )
            else:
                problems.append((("curves", name, "correspond"), f"cannot refine the keys: {text}"))
    return out, problems, refined


def refinements(scene: Scene) -> dict[str, tuple[Any, ...]]:
    """What ``correspond: refine`` did to each curve of a loaded scene.

    ``{name: (KeyChange, ...)}``, one :class:`~inbetween_cli.geom.correspond.KeyChange`
    per key, for every curve with ``correspond: refine``; empty for a scene not loaded
    by :func:`validate` or without such curves.
    """
    return dict(scene._refined)


def describe_refinement(scene: Scene, name: str) -> str:
    """One line of what was refined in curve ``name``, e.g. ``key t=12 2 -> 4 segments``."""
    changes = refinements(scene).get(name, ())
    keys = scene.curves[name].keys
    done = [f"key t={key.t:g} {c.describe()}" for key, c in zip(keys, changes, strict=True) if c.changed]
    if done:
        return "; ".join(done)
    same = all(c.matrix.shape[0] == c.matrix.shape[1] for c in changes)
    return "the keys already correspond" if same else "the keys already correspond (knots made explicit)"


def refined_moves(scene: Scene, moves: Any) -> str | None:
    """Why ``inbetween snap`` cannot write ``moves``, or ``None`` when it can.

    Snapping rewrites the CVs in the file; a curve whose keys ``correspond: refine``
    changed when loading (any key's refinement is not the identity) has other CVs in
    the file than the ones snapped, so a move on it is refused. Curves it left as
    they are, and every other curve, snap as usual.
    """
    import numpy as np

    changed = {
        name
        for name, changes in refinements(scene).items()
        if any(
            c.matrix.shape[0] != c.matrix.shape[1] or not np.array_equal(c.matrix, np.eye(c.matrix.shape[0]))
            for c in changes
        )
    }
    names = sorted({m.curve for m in moves} & changed)
    if not names:
        return None
    return (
        f"cannot snap {', '.join(repr(n) for n in names)}: `correspond: refine` refined "
        f"{'its' if len(names) == 1 else 'their'} keys when loading ({describe_refinement(scene, names[0])}), "
        "so the file's control vertices are not the ones snapped; write the refined keys into the file "
        "(as `inbetween import` does) or remove `correspond: refine`, then snap"
    )


def _in_file_order(problems: list[Problem]) -> list[Problem]:
    return sorted(problems, key=lambda p: (p.line, p.column))


def _partial_rules(data: dict[str, Any]) -> list[tuple[Path, str]]:
    """Cross-field problems of the curves, constraints and timing that validate alone."""

    def valid(model: Any, value: Any) -> Any:
        try:
            return (
                model.validate_python(value)
                if isinstance(model, TypeAdapter)
                else model.model_validate(value)
            )
        except ValidationError:
            return None

    curves_data = data.get("curves")
    curves: dict[str, Curve] = {}
    invalid: set[str] = set()
    if isinstance(curves_data, dict):
        for name, value in curves_data.items():
            curve = valid(Curve, value)
            if curve is None:
                invalid.add(str(name))
            else:
                curves[str(name)] = curve
    constraints_data = data.get("constraints")
    constraints = []
    if isinstance(constraints_data, list):
        adapter = TypeAdapter(Constraint)
        for index, value in enumerate(constraints_data):
            constraint = valid(adapter, value)
            if constraint is not None:
                constraints.append((index, constraint))
    curves, refine_problems, _ = refine_curves(curves)
    invalid |= {str(path[1]) for path, _ in refine_problems}
    timing = valid(Timing, data.get("timing"))
    interpolation = valid(Interpolation, data.get("interpolation", {})) or Interpolation()
    partial = SimpleNamespace(curves=curves, interpolation=interpolation)
    try:
        return refine_problems + rules.check_parts(partial, timing, constraints, frozenset(invalid))
    except (AttributeError, KeyError, IndexError, TypeError, ValueError):  # pragma: no cover - best effort
        return []


def read_text(path: str, max_bytes: int = MAX_FILE_BYTES) -> str:
    """Read a scene file as UTF-8 (a UTF-8 or UTF-16 byte-order mark is honoured)."""
    try:
        size = os.path.getsize(path)
        if size > max_bytes:
            raise SceneError(
                [
                    Problem(
                        path,
                        0,
                        0,
                        "",
                        f"the file is {size:,} bytes, more than the limit of {max_bytes:,} "
                        "(raise it with --limit file-size=N)",
                    )
                ]
            )
        with open(path, "rb") as fh:
            raw = fh.read(max_bytes + 1)
    except OSError as err:
        raise SceneError([Problem(path, 0, 0, "", f"cannot read: {err.strerror or err}")]) from None
    try:
        if raw.startswith((b"\xff\xfe", b"\xfe\xff")):
            return raw.decode("utf-16")
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw[: err.start].count(b"\n") + 1
        col = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise SceneError([Problem(path, line, col, "", "file is not UTF-8 text")]) from None


def check_size(scene: Scene, source: Source, file: str, limits: Limits) -> None:
    """Refuse scenes with more CVs or keys than ``limits`` allow."""
    cvs = sum(len(k.cvs) for c in scene.curves.values() for k in c.keys)
    keys = sum(len(c.keys) for c in scene.curves.values())
    problems = []
    if keys > limits.keys:
        problems.append(exceeded("keys", keys, limits.keys, "keys"))
    if cvs > limits.cvs:
        problems.append(exceeded("control vertices (over all keys)", cvs, limits.cvs, "cvs"))
    if problems:
        line, col = source.locate(("curves",), key=True)
        raise SceneError([Problem(file, line, col, "curves", p) for p in problems])


def read_scene(
    path: str | os.PathLike[str], text: str | None = None, limits: Limits = DEFAULT
) -> LoadedScene:
    """Read, parse and validate a scene file.

    The format follows the extension: ``.json`` is JSON, anything else YAML.

    Raises
    ------
    SceneError
        With one located :class:`Problem` per problem found.
    """
    file = os.fspath(path)
    if text is None:
        text = read_text(file, limits.file_size)
    kind = "json" if file.lower().endswith(".json") else "yaml"
    try:
        source = parse(text, kind, limits.values, limits.depth)
    except SourceError as err:
        raise SceneError([Problem(file, err.line, err.column, "", err.message)]) from None
    scene = validate(source.data, source, file)
    check_size(scene, source, file, limits)
    return LoadedScene(file, scene, source)


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Load and validate a scene file (YAML or JSON); the public entry point.

    Raises
    ------
    SceneError
        Invalid input, with located problems.
    """
    return read_scene(path).scene
