"""Read YAML or JSON text into plain data plus the source position of every field.

YAML is composed with PyYAML's safe loader into nodes, and plain data is built from
the nodes here, so no tag can construct an object, duplicate keys are errors, and
every value keeps its ``(line, column)``. JSON is parsed by :mod:`json` (the data is
authoritative) and positioned through the same YAML node walk, which reads JSON.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

import yaml

Path = tuple[str | int, ...]

_T = "tag:yaml.org,2002:"
_SAFE_TAGS = {_T + t for t in ("str", "int", "float", "bool", "null")}
_COLLECTION_TAGS = {_T + "map", _T + "seq"}


class Loader(yaml.SafeLoader):
    """PyYAML's safe loader with the YAML 1.2 core schema for plain scalars.

    YAML 1.1 (PyYAML's default) reads ``on: 1`` as ``True: 1``, ``1e-6`` as a string,
    ``012`` as octal and ``1:20`` as 80; the 1.2 core schema, like JSON, does not.
    """

    yaml_implicit_resolvers: dict[str, list[tuple[str, re.Pattern[str]]]] = {}


_CORE = [
    ("null", r"~|null|Null|NULL|", "~nN"),
    ("bool", r"true|True|TRUE|false|False|FALSE", "tTfF"),
    ("int", r"[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+", "-+0123456789"),
    (
        "float",
        r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN)",
        "-+0123456789.",
    ),
]
for _name, _regex, _first in _CORE:
    Loader.add_implicit_resolver(
        _T + _name, re.compile(f"^(?:{_regex})$"), list(_first) + ([""] if _name == "null" else [])
    )


def _scalar(tag: str, value: str) -> Any:
    """Construct a core-schema scalar."""
    if tag == _T + "null":
        return None
    if tag == _T + "bool":
        if value.lower() not in ("true", "false"):
            raise ValueError(f"{value!r} is not true or false")
        return value.lower() == "true"
    if tag == _T + "int":
        if value.startswith("0o"):
            return int(value[2:], 8)
        if value.startswith("0x"):
            return int(value[2:], 16)
        return decimal_int(value)
    if tag == _T + "float":
        low = value.lower().lstrip("+")
        if low in (".inf", "-.inf", ".nan"):
            return float(low.replace(".", ""))
        return float(value)
    return value


#: Most digits of a decimal whole number read (Python's own limit, made a clear message).
MAX_DIGITS = 4300


def decimal_int(text: str) -> int:
    """A decimal whole number, refusing more than :data:`MAX_DIGITS` digits."""
    digits = len(text.lstrip("+-"))
    if digits > MAX_DIGITS:
        raise ValueError(f"a whole number of {digits:,} digits is too long (at most {MAX_DIGITS:,})")
    return int(text, 10)


class SourceError(Exception):
    """The text is not well-formed; carries a 1-based line and column."""

    def __init__(self, message: str, line: int, column: int) -> None:
        super().__init__(message)
        self.message, self.line, self.column = message, line, column


@dataclass
class Source:
    """Parsed data and positions: ``positions[path] = (line, column)``, 1-based.

    ``key_positions`` holds the position of each mapping key itself (for
    "unknown field" messages that point at the key).
    """

    data: Any
    positions: dict[Path, tuple[int, int]] = field(default_factory=dict)
    key_positions: dict[Path, tuple[int, int]] = field(default_factory=dict)
    #: ``spans[path] = (start, end)``: character offsets of each scalar's text, so a
    #: value can be replaced in place without touching anything else.
    spans: dict[Path, tuple[int, int]] = field(default_factory=dict)
    #: JSON: the text whose positions are read on first use (:meth:`resolve`). Only an
    #: error message or ``snap`` needs them, and the YAML walk that finds them takes
    #: seconds on a large file that :mod:`json` reads in milliseconds.
    deferred: tuple[str, int, int] | None = field(default=None, repr=False, compare=False)

    def resolve(self) -> Source:
        """Fill the positions of a JSON source (a no-op once done, or for YAML)."""
        if self.deferred is not None:
            (text, max_nodes, max_depth), self.deferred = self.deferred, None
            try:
                positioned = _parse_yaml(text, max_nodes, max_depth)
            except (SourceError, yaml.YAMLError, RecursionError):
                return self
            self.positions, self.key_positions = positioned.positions, positioned.key_positions
            self.spans = positioned.spans
        return self

    def locate(self, path: Path, key: bool = False) -> tuple[int, int]:
        """Position of ``path``, or of its nearest ancestor that has one."""
        self.resolve()
        table = self.key_positions if key else self.positions
        for end in range(len(path), -1, -1):
            hit = table.get(path[:end]) or self.positions.get(path[:end])
            if hit:
                return hit
        return (1, 1)


class _Walker:
    def __init__(self, loader: Loader, max_nodes: int, max_depth: int) -> None:
        self.loader = loader
        self.max_depth = max_depth
        self.positions: dict[Path, tuple[int, int]] = {}
        self.key_positions: dict[Path, tuple[int, int]] = {}
        self.spans: dict[Path, tuple[int, int]] = {}
        self.budget = self.max_nodes = max_nodes

    def build(self, node: yaml.Node, path: Path) -> Any:
        self.budget -= 1
        if self.budget < 0:
            raise SourceError(
                f"the document expands to more than {self.max_nodes:,} values (YAML aliases or sheer size); "
                "raise it with --limit values=N",
                *_pos(node),
            )
        if len(path) > self.max_depth:
            raise SourceError(
                f"nested deeper than {self.max_depth} levels; raise it with --limit depth=N", *_pos(node)
            )
        self.positions[path] = _pos(node)
        if not isinstance(node, yaml.ScalarNode) and node.tag not in _COLLECTION_TAGS:
            raise SourceError(f"tag {node.tag!r} is not allowed in a scene file", *_pos(node))
        if isinstance(node, yaml.MappingNode):
            out: dict[Any, Any] = {}
            self.loader.flatten_mapping(node)
            for key_node, value_node in node.value:
                key = self.build_scalar_key(key_node)
                if key in out:
                    raise SourceError(f"duplicate key {key!r}", *_pos(key_node))
                self.key_positions[path + (key,)] = _pos(key_node)
                out[key] = self.build(value_node, path + (key,))
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self.build(item, path + (i,)) for i, item in enumerate(node.value)]
        assert isinstance(node, yaml.ScalarNode)
        self.spans[path] = (node.start_mark.index, node.end_mark.index)
        return self.scalar(node)

    def scalar(self, node: yaml.ScalarNode) -> Any:
        if node.tag not in _SAFE_TAGS:
            raise SourceError(f"tag {node.tag!r} is not allowed in a scene file", *_pos(node))
        try:
            return _scalar(node.tag, node.value)
        except ValueError as err:
            raise SourceError(str(err), *_pos(node)) from None

    def build_scalar_key(self, node: yaml.Node) -> Any:
        if not isinstance(node, yaml.ScalarNode):
            raise SourceError("mapping keys must be plain scalars", *_pos(node))
        return self.scalar(node)


def _pos(node: yaml.Node) -> tuple[int, int]:
    return (node.start_mark.line + 1, node.start_mark.column + 1)


def parse(text: str, kind: str, max_nodes: int = 1_000_000, max_depth: int = 64) -> Source:
    """Parse ``text`` as ``kind`` ("yaml" or "json").

    Raises
    ------
    SourceError
        Malformed text, duplicate keys, disallowed tags, too many values.
    """
    if kind == "json":
        # NaN and Infinity are read as numbers, so the model rejects them with the field
        # path, as it does YAML's .nan and .inf. Tabs are JSON whitespace that YAML does
        # not accept; they cannot occur raw inside JSON strings, so replacing them keeps
        # every position.
        positions_text = text.replace("\t", " ")
        try:
            data = json.loads(text, object_pairs_hook=_json_object, parse_int=decimal_int)
        except json.JSONDecodeError as err:
            raise SourceError(err.msg, err.lineno, err.colno) from None
        except ValueError as err:  # a duplicate key, a number too long
            try:  # the YAML walk reports the same problem, with its position
                _parse_yaml(positions_text, max_nodes, max_depth)
            except SourceError as located:
                if located.message == str(err):
                    raise located from None
            except (yaml.YAMLError, RecursionError):
                pass
            raise SourceError(str(err), 1, 1) from None
        except RecursionError:
            raise SourceError(_TOO_DEEP, 1, 1) from None
        return Source(data, deferred=(positions_text, max_nodes, max_depth))  # positions on first use
    return _parse_yaml(text, max_nodes, max_depth)


_TOO_DEEP = "document is nested too deeply"


class _DuplicateKey(ValueError):
    pass


def _json_object(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKey(f"duplicate key {key!r}")
        out[key] = value
    return out


def _parse_yaml(text: str, max_nodes: int, max_depth: int = 64) -> Source:
    try:
        loader = Loader(text)
    except yaml.reader.ReaderError as err:  # a character YAML does not allow (U+FFFE, controls)
        line = text.count("\n", 0, err.position) + 1
        col = err.position - (text.rfind("\n", 0, err.position) + 1) + 1
        raise SourceError(
            f"character U+{err.character:04X} is not allowed in a scene file", line, col
        ) from None
    try:
        try:
            node = loader.get_single_node()
        except yaml.MarkedYAMLError as err:
            mark = err.problem_mark or err.context_mark
            line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
            message = err.problem or err.context or "malformed YAML"
            raise SourceError(message, line, col) from None
        except yaml.YAMLError as err:
            raise SourceError(str(err).splitlines()[0], 1, 1) from None
        except RecursionError:
            raise SourceError(_TOO_DEEP, 1, 1) from None
        if node is None:
            return Source(None)
        walker = _Walker(loader, max_nodes, max_depth)
        try:
            data = walker.build(node, ())
        except yaml.constructor.ConstructorError as err:
            mark = err.problem_mark
            line, col = (mark.line + 1, mark.column + 1) if mark else (1, 1)
            raise SourceError(err.problem or "cannot read value", line, col) from None
        except RecursionError:
            raise SourceError(_TOO_DEEP, 1, 1) from None
        return Source(data, walker.positions, walker.key_positions, walker.spans)
    finally:
        loader.dispose()
