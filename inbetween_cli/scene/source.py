"""Read YAML or JSON text into plain data plus the source position of every field.

YAML is read as a stream of parser events (libyaml's C parser through PyYAML when it
is there, PyYAML's pure-Python parser otherwise: the same events, the same results),
and plain data is built from the events here with the YAML 1.2 core schema, so no tag
can construct an object, duplicate keys are errors and aliases expand within a budget.
JSON is parsed by :mod:`json` (the data is authoritative) and positioned, on first
use, by a small JSON token scanner; its values and depth are held to the same limits
as YAML's (:func:`_check_json_size`).

Positions are recorded as character offsets in document order ("marks"): each value's
start, each mapping key's start before its value, and each scalar's end after its
start. :meth:`Source.resolve` walks the data in that same order to give every field
path its ``(line, column)`` and every scalar its span, only when an error message or
``snap`` needs them.
"""

from __future__ import annotations

import bisect
import gc
import json
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import yaml
from yaml.parser import Parser as _PyParserBase
from yaml.reader import Reader as _PyReader
from yaml.scanner import Scanner as _PyScanner

# names, indices, and the key times (floats) of a moving parameter
Path = tuple[str | int | float, ...]

_T = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL = (_T + t for t in ("str", "int", "float", "bool", "null"))
_SAFE_TAGS = {_STR, _INT, _FLOAT, _BOOL, _NULL}
_MAP, _SEQ = _T + "map", _T + "seq"

#: Whether libyaml's C parser is used (PyYAML built with libyaml).
WITH_LIBYAML = bool(getattr(yaml, "__with_libyaml__", False))


class _PyParser(_PyReader, _PyScanner, _PyParserBase):
    """PyYAML's pure-Python reader, scanner and parser: events only, no composer."""

    def __init__(self, stream: str) -> None:
        _PyReader.__init__(self, stream)
        _PyScanner.__init__(self)
        _PyParserBase.__init__(self)


def _c_parser() -> Callable[[str], Any] | None:
    if not WITH_LIBYAML:
        return None
    from yaml.cyaml import CParser  # type: ignore[attr-defined]  # there at runtime; the stubs don't re-export it

    return CParser


# --- the YAML 1.2 core schema --------------------------------------------------------------

_CORE_WORDS: dict[str, Any] = {"": None, "~": None, "null": None, "Null": None, "NULL": None}
_CORE_WORDS.update(dict.fromkeys(("true", "True", "TRUE"), True))
_CORE_WORDS.update(dict.fromkeys(("false", "False", "FALSE"), False))
_CORE_WORDS.update({s + w: float(s + "inf") for s in ("", "+", "-") for w in (".inf", ".Inf", ".INF")})
_CORE_WORDS.update({w: float("nan") for w in (".nan", ".NaN", ".NAN")})
_DECIMAL = re.compile(r"[-+]?[0-9]+")
_CORE_FLOAT = re.compile(r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?")
_OCT = re.compile(r"0o[0-7]+")
_HEX = re.compile(r"0x[0-9a-fA-F]+")
_NUMBER_START = frozenset("-+0123456789.")


def _plain(value: str) -> Any:
    """A plain (unquoted, untagged) scalar resolved by the YAML 1.2 core schema.

    ``on`` and ``yes`` are strings, ``1e-6`` a float, ``012`` twelve, ``1:20`` a string.
    """
    try:
        return _CORE_WORDS[value]
    except KeyError:
        pass
    if value[0] not in _NUMBER_START:
        return value
    if _DECIMAL.fullmatch(value):
        return decimal_int(value)
    if _CORE_FLOAT.fullmatch(value):
        return float(value)
    if _OCT.fullmatch(value):
        return int(value[2:], 8)
    if _HEX.fullmatch(value):
        return int(value[2:], 16)
    return value


def _scalar(tag: str, value: str) -> Any:
    """A scalar with an explicit core-schema tag (``!!int 3``)."""
    if tag == _NULL:
        return None
    if tag == _BOOL:
        if value.lower() not in ("true", "false"):
            raise ValueError(f"{value!r} is not true or false")
        return value.lower() == "true"
    if tag == _INT:
        if value.startswith("0o"):
            return int(value[2:], 8)
        if value.startswith("0x"):
            return int(value[2:], 16)
        return decimal_int(value)
    if tag == _FLOAT:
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


# --- positions -----------------------------------------------------------------------------

_YAML_BREAK = re.compile(r"\r\n|[\r\n\x85\u2028\u2029]")


class _Lines:
    """Character offset → 1-based ``(line, column)``."""

    def __init__(self, text: str, breaks: re.Pattern[str] | None) -> None:
        if breaks is None:
            self.starts = [0] + [m.end() for m in re.finditer("\n", text)]
        else:
            self.starts = [0] + [m.end() for m in breaks.finditer(text)]

    def __call__(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self.starts, offset)
        return line, offset - self.starts[line - 1] + 1


def _position(text: str, offset: int, breaks: re.Pattern[str] | None = _YAML_BREAK) -> tuple[int, int]:
    return _Lines(text[: offset + 1], breaks)(offset)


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
    #: The marks and the text (or, for JSON, a function of the text giving the marks)
    #: that :meth:`resolve` turns into the tables above on first use.
    deferred: tuple[Any, ...] | None = field(default=None, repr=False, compare=False)

    def resolve(self) -> Source:
        """Fill the position tables (a no-op once done)."""
        if self.deferred is not None:
            (text, marks, breaks, holes), self.deferred = self.deferred, None
            try:
                if callable(marks):
                    marks = marks()
                if holes:
                    marks = _expand(marks, text, holes)
                _fill(self, _Lines(text, breaks), marks)
            except (SourceError, IndexError, RecursionError):
                pass  # positions stay partial; locate falls back to the nearest known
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


def _expand(marks: list[int], text: str, holes: tuple[Any, ...]) -> list[int]:
    """Marks in the text as written.

    Offsets in the parsed text (where each hole is one character) are shifted back, and
    each hole (``-(k + 1)``) is replaced by its own marks.
    """
    spans, starts, shifts = holes
    out: list[int] = []
    for m in marks:
        if m >= 0:
            j = bisect.bisect_left(starts, m)
            out.append(m + shifts[j - 1] if j else m)
        else:
            start, end = spans[-m - 1]
            out.extend(start + n for n in _json_marks(text[start:end]))
    return out


def _fill(source: Source, where: _Lines, marks: list[int]) -> None:
    """Walk ``source.data`` in document order, consuming ``marks`` (see the module doc)."""
    positions, keys, spans = source.positions, source.key_positions, source.spans
    it = iter(marks)
    nxt = it.__next__
    # an explicit stack: (value, path); children pushed in reverse keep document order
    stack: list[tuple[Any, Path, bool]] = [(source.data, (), False)]
    while stack:
        value, path, is_key = stack.pop()
        if is_key:
            keys[path] = where(nxt())
            continue
        start = nxt()
        positions[path] = where(start)
        if isinstance(value, dict):
            todo = []
            for k, v in value.items():
                child = path + (k,)
                todo.append((None, child, True))
                todo.append((v, child, False))
            stack.extend(reversed(todo))
        elif isinstance(value, list):
            stack.extend(reversed([(v, path + (i,), False) for i, v in enumerate(value)]))
        else:
            spans[path] = (start, nxt())


# --- YAML ----------------------------------------------------------------------------------

_TOO_DEEP = "document is nested too deeply"
_TAB = "YAML forbids tabs in indentation; use spaces"


def _char(text: str, index: int) -> str:
    if index >= len(text):
        return "the end of the file"
    ch = text[index]
    return "a line break" if ch in "\r\n" else repr(ch)


def _syntax_error(err: yaml.MarkedYAMLError, text: str, max_depth: int) -> SourceError:
    """A located, plain-words message for a YAML syntax error (the same for both parsers)."""
    mark = err.problem_mark or err.context_mark
    if mark is None:
        return SourceError(err.problem or err.context or "malformed YAML", 1, 1)
    line, col = mark.line + 1, mark.column + 1
    problem = err.problem or err.context or "malformed YAML"
    if problem == "exceeded maximum nesting depth":  # libyaml's own limit (1,000)
        return SourceError(f"nested deeper than {max_depth} levels; raise it with --limit depth=N", line, col)
    if "tab character" in problem:  # libyaml: "found a tab character that violates indentation"
        return SourceError(_TAB, line, col)
    if "cannot start any token" in problem:
        if mark.index < len(text) and text[mark.index] == "\t":
            return SourceError(_TAB, line, col)
        return SourceError(
            f"found character {_char(text, mark.index)} that cannot start any token", line, col
        )
    if problem.startswith("found character '\\t'") or (
        mark.index < len(text) and text[mark.index] == "\t" and "token" in problem
    ):
        return SourceError(_TAB, line, col)
    if problem == "could not find expected ':'" and err.context_mark is not None:
        cm = err.context_mark
        return SourceError(
            f"missing ':' after a key? ({_words(text, cm.index)} has none)", cm.line + 1, cm.column + 1
        )
    if problem.startswith("mapping values are not allowed"):
        found = _key_without_colon(text, mark.index)
        if found is not None:
            index, words = found
            where = _position(text, index)
            return SourceError(f"missing ':' after a key? ({words} has none)", *where)
        return SourceError("mapping values are not allowed here", line, col)
    match = re.fullmatch(r"(?:did not find (?:the )?)?expected (.*?)(?:, but (?:got|found) .*)?", problem)
    if match:
        return SourceError(f"expected {match.group(1)}, but got {_char(text, mark.index)}", line, col)
    return SourceError(problem, line, col)


def _words(text: str, index: int) -> str:
    end = text.find("\n", index)
    line = text[index : end if end >= 0 else len(text)].strip()
    return repr(line if len(line) <= 40 else line[:37] + "...")


def _key_without_colon(text: str, colon: int) -> tuple[int, str] | None:
    """A previous line that lacks its ``:``, for "mapping values are not allowed" at ``colon``.

    A line at the same indentation holding words but no ``:`` (``fps 24``) is read by
    YAML as the start of one multi-line text that ends in this line's key. Returns its
    offset and words, or ``None``.
    """
    line_start = text.rfind("\n", 0, colon) + 1
    indent = len(text[line_start:colon]) - len(text[line_start:colon].lstrip(" "))
    index = line_start - 1
    while index > 0:
        prev_start = text.rfind("\n", 0, index) + 1
        prev = text[prev_start:index]
        stripped = prev.strip()
        index = prev_start - 1
        if not stripped or stripped.startswith("#"):
            continue
        prev_indent = len(prev) - len(prev.lstrip(" "))
        if prev_indent != indent or stripped[0] in "-[{\"'&*!|>?%@`":
            return None
        if re.search(r":(\s|$)", stripped):
            return None
        return prev_start + prev_indent, _words(text, prev_start + prev_indent)
    return None


#: One line's flow sequence of JSON-style numbers, or of such sequences (``[[0, 1], [2, 3]]``):
#: the bulk of a scene. Read by :func:`json.loads` in one call, it gives exactly what the
#: YAML 1.2 core schema gives; in the text YAML parses it is replaced by a hole, the one
#: character :data:`_HOLE` (a plain scalar). A hole is used only where YAML reads it as a
#: whole plain scalar, i.e. where the sequence stood as a value; anything else (a hole
#: inside a quoted or multi-line text, any error) parses the text as written instead.
_NUM = r"-?(?:0|[1-9][0-9]{0,30})(?:\.[0-9]+)?(?:[eE][-+]?[0-9]{1,4})?"
_VEC = rf"\[ *{_NUM}(?: *, *{_NUM})* *\]"
_NUMBER_LISTS = re.compile(
    rf"(?:(?<=[ \n\[,])|^)(?:\[ *{_VEC}(?: *, *{_VEC})* *\]|{_VEC})(?= *(?:[,\]}}\n]|$| #))"
)
_HOLE = "\ue000"


class _Fallback(Exception):
    """A hole was not read as the whole plain scalar it stands for: parse the text as written."""


def _parse_yaml(text: str, max_nodes: int, max_depth: int = 64, parser: str = "auto") -> Source:
    """YAML text → :class:`Source` (``parser``: ``"auto"``, ``"c"`` or ``"python"``)."""
    spans: list[tuple[int, int]] = []
    if _HOLE not in text:
        spans = [m.span() for m in _NUMBER_LISTS.finditer(text)]
    if spans:
        pieces: list[str] = []
        last = 0
        starts, shifts, shift = [], [], 0
        for start, end in spans:
            pieces += (text[last:start], _HOLE)
            starts.append(start - shift)
            shift += end - start - 1
            shifts.append(shift)
            last = end
        parsed = "".join(pieces) + text[last:]
        values = json.loads("[" + ",".join(text[a:b] for a, b in spans) + "]")
        index = {start: k for k, start in enumerate(starts)}
        try:
            data, marks = _parse_events(parsed, text, max_nodes, max_depth, parser, index, values)
        except (_Fallback, SourceError):  # an error is reported as in the text as written
            pass
        else:
            if marks is None:
                return Source(data)
            return Source(data, deferred=(text, marks, _YAML_BREAK, (spans, starts, shifts)))
    data, marks = _parse_events(text, text, max_nodes, max_depth, parser, {}, [])
    if marks is None:
        return Source(data)
    return Source(data, deferred=(text, marks, _YAML_BREAK, None))


def _parse_events(
    parsed: str,
    text: str,
    max_nodes: int,
    max_depth: int,
    parser: str,
    holes: dict[int, int],
    values: list[Any],
) -> tuple[Any, list[int] | None]:
    make = _c_parser() if parser in ("auto", "c") else None
    if make is None:
        if parser == "c":
            raise RuntimeError("PyYAML was built without libyaml")
        make = _PyParser
    try:
        events = make(parsed)
    except yaml.reader.ReaderError as err:  # pragma: no cover - the C parser reads lazily
        raise _reader_error(text, err) from None
    enabled = gc.isenabled()
    gc.disable()  # the events are acyclic garbage: collecting them only costs time
    try:
        return _build(events, max_nodes, max_depth, holes, values)
    except yaml.reader.ReaderError as err:  # a character YAML does not allow (U+FFFE, controls)
        raise _reader_error(text, err) from None
    except yaml.MarkedYAMLError as err:
        raise _syntax_error(err, text, max_depth) from None
    except yaml.YAMLError as err:
        raise SourceError(str(err).splitlines()[0], 1, 1) from None
    except RecursionError:
        raise SourceError(_TOO_DEEP, 1, 1) from None
    finally:
        if enabled:
            gc.enable()
        dispose = getattr(events, "dispose", None)
        if dispose is not None:
            dispose()


def _reader_error(text: str, err: yaml.reader.ReaderError) -> SourceError:
    line, col = _position(text, err.position)
    return SourceError(f"character U+{err.character:04X} is not allowed in a scene file", line, col)


def _pos(event: Any) -> tuple[int, int]:
    return event.start_mark.line + 1, event.start_mark.column + 1


def _build(
    events: Any, max_nodes: int, max_depth: int, holes: dict[int, int], values: list[Any]
) -> tuple[Any, list[int] | None]:
    """Plain data and marks from a stream of parser events (one document).

    ``holes`` maps the offset of each hole (in the parsed text) to its index in ``values``.
    """
    get = events.get_event
    ScalarEvent, MappingStart, SequenceStart, AliasEvent = (
        yaml.ScalarEvent,
        yaml.MappingStartEvent,
        yaml.SequenceStartEvent,
        yaml.AliasEvent,
    )
    CollectionEnd = yaml.CollectionEndEvent
    get()  # stream start
    ev = get()
    if isinstance(ev, yaml.StreamEndEvent):
        return None, None
    marks: list[int] = []
    mark = marks.append
    # anchor -> (value, first mark, last mark + 1, values, height); None while being built
    anchors: dict[str, tuple[Any, int, int, int, int] | None] = {}
    budget = max_nodes
    # a frame: [container, is mapping, pending key or _NO_KEY, anchor, first mark, budget at start, height]
    stack: list[list[Any]] = []
    result: Any = None
    ev = get()
    while True:
        cls = type(ev)
        depth = len(stack)
        if cls is ScalarEvent or cls is AliasEvent:
            if stack and stack[-1][1] and stack[-1][2] is _NO_KEY:  # a mapping key
                if cls is AliasEvent:
                    raise SourceError("mapping keys must be plain scalars", *_pos(ev))
                frame = stack[-1]
                if holes and _HOLE in ev.value:
                    _hole(ev, holes)
                    raise SourceError("mapping keys must be plain scalars", *_pos(ev))
                key = _scalar_value(ev)
                if key in frame[0]:
                    raise SourceError(f"duplicate key {key!r}", *_pos(ev))
                if isinstance(key, (dict, list)):  # pragma: no cover - scalars only
                    raise SourceError("mapping keys must be plain scalars", *_pos(ev))
                frame[2] = key
                mark(ev.start_mark.index)
                ev = get()
                continue
            if cls is AliasEvent:
                entry = anchors.get(ev.anchor, _MISSING)
                if entry is _MISSING:
                    raise SourceError(f"found undefined alias {ev.anchor!r}", *_pos(ev))
                if entry is None:
                    raise SourceError(f"alias {ev.anchor!r} refers to a value that contains it", *_pos(ev))
                value, lo, hi, count, height = entry
                budget -= count
                if budget < 0:
                    raise _too_many(max_nodes, ev)
                if depth + height > max_depth:
                    raise _too_deep(max_depth, ev)
                marks.extend(marks[lo:hi])
            elif holes and _HOLE in ev.value:
                k = _hole(ev, holes)
                value = values[k]
                if value and isinstance(value[0], list):
                    count, height = 1 + len(value) + sum(len(row) for row in value), 2
                else:
                    count, height = 1 + len(value), 1
                budget -= count
                if budget < 0:
                    raise _too_many(max_nodes, ev)
                if depth + height > max_depth:
                    raise _too_deep(max_depth, ev)
                lo = len(marks)
                mark(-k - 1)
                if ev.anchor is not None:
                    anchors[ev.anchor] = (value, lo, lo + 1, count, height)
            else:
                budget -= 1
                if budget < 0:
                    raise _too_many(max_nodes, ev)
                if depth > max_depth:
                    raise _too_deep(max_depth, ev)
                lo = len(marks)
                mark(ev.start_mark.index)
                mark(ev.end_mark.index)
                value = _scalar_value(ev)
                if ev.anchor is not None:
                    anchors[ev.anchor] = (value, lo, lo + 2, 1, 0)
                height = 0
        elif cls is MappingStart or cls is SequenceStart:
            budget -= 1
            if budget < 0:
                raise _too_many(max_nodes, ev)
            if depth > max_depth:
                raise _too_deep(max_depth, ev)
            if stack and stack[-1][1] and stack[-1][2] is _NO_KEY:
                raise SourceError("mapping keys must be plain scalars", *_pos(ev))
            tag = ev.tag
            is_map = cls is MappingStart
            if tag is not None and tag != "!" and tag != (_MAP if is_map else _SEQ):
                raise SourceError(f"tag {tag!r} is not allowed in a scene file", *_pos(ev))
            if ev.anchor is not None:
                anchors[ev.anchor] = None
            mark(ev.start_mark.index)
            stack.append([{} if is_map else [], is_map, _NO_KEY, ev.anchor, len(marks) - 1, budget + 1, 0])
            ev = get()
            continue
        elif isinstance(ev, CollectionEnd):
            frame = stack.pop()
            value, height = frame[0], frame[6] + 1
            if frame[3] is not None:
                anchors[frame[3]] = (value, frame[4], len(marks), frame[5] - budget, height)
        else:  # pragma: no cover - the parser emits nothing else inside a document
            raise SourceError(f"unexpected {type(ev).__name__}", *_pos(ev))
        # a finished value: place it
        if not stack:
            result = value
            break
        frame = stack[-1]
        if height > frame[6]:
            frame[6] = height
        if frame[1]:
            frame[0][frame[2]] = value
            frame[2] = _NO_KEY
        else:
            frame[0].append(value)
        ev = get()
    get()  # document end
    ev = get()
    if not isinstance(ev, yaml.StreamEndEvent):
        raise SourceError("expected a single document in the file, but found another", *_pos(ev))
    return result, marks


def _hole(ev: Any, holes: dict[int, int]) -> int:
    """The index of the hole that scalar event ``ev`` is, or :class:`_Fallback`."""
    k = holes.get(ev.start_mark.index, -1)
    if k < 0 or not ev.implicit[0] or ev.value != _HOLE or ev.tag is not None:
        raise _Fallback
    return k


class _NoKey:
    pass


_NO_KEY = _NoKey()
_MISSING: Any = object()


def _scalar_value(ev: Any) -> Any:
    tag = ev.tag
    try:
        if tag is None:
            return _plain(ev.value) if ev.implicit[0] else ev.value
        if tag == "!" or tag == _STR:
            return ev.value
        if tag in _SAFE_TAGS:
            return _scalar(tag, ev.value)
    except ValueError as err:
        raise SourceError(str(err), *_pos(ev)) from None
    raise SourceError(f"tag {tag!r} is not allowed in a scene file", *_pos(ev))


def _too_many(max_nodes: int, ev: Any) -> SourceError:
    return SourceError(
        f"the document expands to more than {max_nodes:,} values (YAML aliases or sheer size); "
        "raise it with --limit values=N",
        *_pos(ev),
    )


def _too_deep(max_depth: int, ev: Any) -> SourceError:
    return SourceError(f"nested deeper than {max_depth} levels; raise it with --limit depth=N", *_pos(ev))


# --- JSON ----------------------------------------------------------------------------------

_JSON_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[{}\[\]]|[^\s{}\[\],:"]+|[,:]', re.S)


def _json_marks(text: str, check: bool = False) -> list[int]:
    """Marks of JSON text that :mod:`json` accepted, in the order of the module doc.

    With ``check``, refuse a duplicate key or an over-long whole number with its
    position (the messages :func:`json.loads` gives without one).
    """
    marks: list[int] = []
    mark = marks.append
    # per open container: True for an object; for objects, whether a key comes next
    stack: list[bool] = []
    seen: list[set[str]] = []
    expect_key = False
    for m in _JSON_TOKEN.finditer(text):
        tok = m.group()
        c = tok[0]
        if c == ",":
            expect_key = bool(stack) and stack[-1]
            continue
        if c == ":":
            expect_key = False
            continue
        if c == "}" or c == "]":
            stack.pop()
            if c == "}" and check:
                seen.pop()
            expect_key = False
            continue
        start = m.start()
        if expect_key and c == '"':
            mark(start)
            if check:
                key = json.loads(tok)
                if key in seen[-1]:
                    raise SourceError(f"duplicate key {key!r}", *_position(text, start, None))
                seen[-1].add(key)
            continue
        mark(start)
        if c == "{":
            stack.append(True)
            if check:
                seen.append(set())
            expect_key = True
        elif c == "[":
            stack.append(False)
            expect_key = False
        else:
            mark(m.end())
            if check and c != '"':
                try:
                    if re.fullmatch(r"-?[0-9]+", tok):
                        decimal_int(tok)
                except ValueError as err:
                    raise SourceError(str(err), *_position(text, start, None)) from None
    return marks


def _json_error(err: json.JSONDecodeError) -> SourceError:
    """The :mod:`json` message, with a hint for a trailing comma."""
    text, pos = err.doc, err.pos
    before = pos - 1
    while before >= 0 and text[before] in " \t\r\n":
        before -= 1
    if before >= 0 and text[before] == "," and pos < len(text) and text[pos] in "}]":
        return SourceError(
            f"trailing comma before {text[pos]!r}: JSON allows no comma after the last item",
            *_position(text, before, None),
        )
    return SourceError(err.msg, err.lineno, err.colno)


def parse(
    text: str, kind: str, max_nodes: int = 1_000_000, max_depth: int = 64, parser: str = "auto"
) -> Source:
    """Parse ``text`` as ``kind`` ("yaml" or "json").

    ``parser`` picks the YAML parser: ``"auto"`` (libyaml when PyYAML has it), ``"c"``
    or ``"python"``; both give the same data, positions and errors.

    Raises
    ------
    SourceError
        Malformed text, duplicate keys, disallowed tags, too many values.
    """
    if kind == "json":
        # NaN and Infinity are read as numbers, so the model rejects them with the field
        # path, as it does YAML's .nan and .inf.
        try:
            data = json.loads(text, object_pairs_hook=_json_object, parse_int=decimal_int)
        except json.JSONDecodeError as err:
            raise _json_error(err) from None
        except ValueError as err:  # a duplicate key, a number too long: find where
            try:
                _json_marks(text, check=True)
            except SourceError as located:
                raise located from None
            except (IndexError, RecursionError):  # pragma: no cover - json accepted the text
                pass
            raise SourceError(str(err), 1, 1) from None
        except RecursionError:
            raise SourceError(_TOO_DEEP, 1, 1) from None
        source = Source(data, deferred=(text, lambda: _json_marks(text), None, None))
        _check_json_size(text, source, max_nodes, max_depth)
        return source
    return _parse_yaml(text, max_nodes, max_depth, parser)


#: Bytes that :func:`_json_bounds` deletes: all but commas, brackets, braces, quotes, backslashes.
_JSON_NOT_NESTING = bytes(sorted(set(range(256)) - set(b',[]{}"\\')))
_BRACES_AS_BRACKETS = bytes.maketrans(b"{}", b"[]")


def _json_bounds(text: str) -> tuple[int, int]:
    """Upper bounds of the values and of the depth of JSON text that :mod:`json` accepted.

    Computed on the text with a few whole-buffer byte operations, much faster than a walk
    of the parsed data: every value but the root follows a comma or opens its container,
    so ``values <= 1 + commas + containers``; and with strings and everything but the
    brackets removed, each pass deleting every ``[]`` takes one level of nesting off, so
    the passes count the levels of containers, which bound the depth of every value.
    Both count what the YAML reader counts (:func:`_build`): every scalar and container,
    not the mapping keys; a value's depth is the number of containers around it.
    """
    raw = text.encode("utf-8", "surrogatepass")
    if b"\\" in raw:  # escapes are only inside strings: drop them, so quotes delimit strings
        raw = raw.replace(b"\\\\", b"").replace(b'\\"', b"")
    kept = raw.translate(_BRACES_AS_BRACKETS, _JSON_NOT_NESTING)
    values = 1 + kept.count(b",") + kept.count(b"[")  # those inside strings too: still a bound
    nesting = b"".join(kept.translate(None, b",\\").split(b'"')[::2])
    levels = 0
    while nesting:
        nesting = nesting.replace(b"[]", b"")
        levels += 1
    return values, levels


def _json_over_limit(data: Any, max_nodes: int, max_depth: int) -> tuple[Path, str] | None:
    """The first value, in document order, past ``max_nodes`` values or ``max_depth`` levels.

    Returns its path and the message, or ``None`` when the data is within both. One
    iterator per open container; a path is built only for the value refused.
    """

    def children(value: Any) -> Any:
        return iter(value.items()) if type(value) is dict else enumerate(value)

    count = 1
    keys: list[str | int] = []  # the path to the container iters[-1] walks
    iters = [children(data)] if type(data) in (dict, list) else []
    while iters:
        for key, value in iters[-1]:
            count += 1
            if count > max_nodes:
                return (
                    *keys,
                    key,
                ), f"the document has more than {max_nodes:,} values; raise it with --limit values=N"
            if len(iters) > max_depth:
                return (*keys, key), f"nested deeper than {max_depth} levels; raise it with --limit depth=N"
            if type(value) is dict or type(value) is list:
                keys.append(key)
                iters.append(children(value))
                break
        else:
            iters.pop()
            if keys:
                keys.pop()
    return None


def _check_json_size(text: str, source: Source, max_nodes: int, max_depth: int) -> None:
    """Refuse JSON past the values or depth limit, located like YAML's refusal.

    The cheap bounds of :func:`_json_bounds` clear almost every file; only a file they do
    not clear is walked value by value, to find the first value past a limit.
    """
    values, levels = _json_bounds(text)
    if values <= max_nodes and levels <= max_depth:
        return
    found = _json_over_limit(source.data, max_nodes, max_depth)
    if found is not None:
        path, message = found
        raise SourceError(message, *source.locate(path))


class _DuplicateKey(ValueError):
    pass


def _json_object(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out = dict(pairs)
    if len(out) != len(pairs):
        seen: set[str] = set()
        for key, _ in pairs:
            if key in seen:
                raise _DuplicateKey(f"duplicate key {key!r}")
            seen.add(key)
    return out
