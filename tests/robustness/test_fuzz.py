"""Fuzzing the command line with mutated samples: no input ends in a traceback.

Every ``samples/*.yaml`` and ``samples/*.json`` is mutated by hypothesis, at two levels:

* **text**: truncate, flip bits, delete, duplicate and swap lines and spans, inject
  YAML/JSON snippets (tags, anchors and aliases, merge keys, directives, NaN and
  infinity spellings, enormous literals), and re-encode in other encodings, with and
  without byte-order marks;
* **data**: parse the sample, then delete, duplicate, rename and swap keys and list
  items, change types, inject huge, tiny, negative, NaN and infinite numbers or nudge
  a key time by 1e-9, and write the result as YAML or JSON (duplicate keys included).

Each mutant goes through ``inbetween validate`` in-process (click's CliRunner), and
the valid ones also through ``snap`` (whose output must validate again) and
``render --format svg --frames A:A+2`` into a fresh folder (some with PNG too), JSON
and YAML alike. The properties: the exit status is 0, 1 or 2; no
exception escapes (``result.exception`` is ``None`` or ``SystemExit``, and with
pytest's ``filterwarnings = error`` a numpy warning counts as one); nothing prints a
traceback; on exit 2 every stderr line is located (``FILE:LINE:COLUMN: ...``,
``FILE: ...``, ``error: ...``, or click's usage lines); each example finishes in
bounded time; rendered SVGs parse and hold only finite numbers. Data-level mutants
are also written in both formats, which must give the same problems.

Runs are reproducible: ``derandomize=True`` and no example database. The number of
examples per test comes from ``INBETWEEN_FUZZ_EXAMPLES`` (default small, so
``make test`` stays fast); ``make fuzz`` runs 2000.
"""

from __future__ import annotations

import json
import math
import os
import re
import time
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
import yaml
from click.testing import CliRunner, Result
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from inbetween_cli.cli import main
from inbetween_cli.scene.source import parse

ROOT = Path(__file__).resolve().parents[2]
SAMPLES = sorted([*ROOT.glob("samples/*.yaml"), *ROOT.glob("samples/*.json")])
EXAMPLES = int(os.environ.get("INBETWEEN_FUZZ_EXAMPLES", "10"))
#: Wall-clock bound of one example (every CLI run in it), in seconds.
BOUND = 10.0

FUZZ = settings(
    max_examples=EXAMPLES,
    derandomize=True,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
)

# --- values to inject ---------------------------------------------------------------------------


class Raw(str):
    """Number text written verbatim into YAML or JSON (literals Python cannot round-trip)."""


NUMBERS: list[Any] = [
    0,
    -1,
    1,
    -0.0,
    0.5,
    2,
    3,
    12,
    2**31,
    2**63,
    -(2**63) - 1,
    10**30,
    1e9,
    1e15,
    1e300,
    -1e300,
    1.7976931348623157e308,
    -1.7976931348623157e308,
    1e-9,
    1e-300,
    5e-324,
    -5e-324,
    math.nan,
    math.inf,
    -math.inf,
    Raw("1" + "0" * 5000),  # more digits than Python's int() reads by default
    Raw("1e999"),
    Raw("-1e999"),
    Raw("0.000000000000000000000000000000000000000000000001"),
]
OTHER_VALUES: list[Any] = [
    None,
    True,
    False,
    "",
    "start",
    "end",
    "none",
    "#ff00ff",
    "x" * 300,
    "ünïcødé ☃",
    "\x00",
    [],
    {},
    [1, 2],
    [[1, 2], [3, 4]],
    {"a": 1},
    {"segment": 0, "u": 0.5},
    {"0": 0.1, "24": 0.9},
    {"curve": "head", "at": 1},
]
KEY_NAMES = ["t", "cvs", "kind", "curve", "at", "a", "b", "of", "keys", "basis", "degree", "closed", "zz", ""]

SNIPPETS = [
    "\x00",
    "\t",
    "{",
    "}",
    "[",
    "]",
    ",",
    ": ",
    "- ",
    "#",
    '"',
    "'",
    "\\",
    "&a [1, 2]",
    "*a",
    "*nowhere",
    "<<: *a",
    "!!python/object/apply:os.system ['echo pwned']",
    "!!python/object/new:builtins.dict {}",
    "!!python/name:os.system",
    "!!binary aGVsbG8=",
    "!!set {a, b}",
    "!!omap [a: 1]",
    "!!timestamp 2001-12-14",
    "!custom 1",
    "!<tag:yaml.org,2002:str> x",
    "? [1, 2]\n: 3",
    "%YAML 1.1\n---\n",
    "%TAG ! tag:example.com,2000:\n",
    "---\n",
    "\n...\n",
    ".nan",
    ".inf",
    "-.inf",
    "NaN",
    "Infinity",
    "-Infinity",
    "1e999",
    "1" + "0" * 5000,
    "0x1F",
    "0o17",
    "0b101",
    "1_000",
    "~",
    "\ufeff",
    "\u2028",
    "\ud7ff",
    "é",
    "\r",
    "\r\n",
    "\x85",
    "\x80",
    "\u0080\u00ff\u2603",
]
ENCODINGS = ["utf-16", "utf-16-le", "utf-16-be", "utf-32", "utf-8-sig", "latin-1", "cp1252", "shift_jis"]

# --- writing data back out ----------------------------------------------------------------------


class Dup:
    """A mapping that may repeat a key: a list of pairs, written in order."""

    def __init__(self, pairs: list[tuple[Any, Any]]) -> None:
        self.pairs = pairs


def to_json(value: Any, ascii: bool = True) -> str:
    """JSON text of ``value``; with ``ascii=False`` non-ASCII characters are written raw."""
    if isinstance(value, Raw):
        return str(value)
    if isinstance(value, (dict, Dup)):
        pairs = value.pairs if isinstance(value, Dup) else list(value.items())
        return (
            "{"
            + ", ".join(f"{json.dumps(str(k), ensure_ascii=ascii)}: {to_json(v, ascii)}" for k, v in pairs)
            + "}"
        )
    if isinstance(value, list):
        return "[" + ", ".join(to_json(v, ascii) for v in value) + "]"
    return json.dumps(value, ensure_ascii=ascii)  # NaN and Infinity as Python writes them


class _Dumper(yaml.SafeDumper):
    pass


def _str(dumper: yaml.SafeDumper, value: str) -> yaml.Node:
    # always quoted: PyYAML resolves plain scalars by YAML 1.1, the tool reads 1.2
    return dumper.represent_scalar("tag:yaml.org,2002:str", value, style='"')


_Dumper.add_representer(str, _str)
_Dumper.add_representer(
    Raw,
    lambda d, v: d.represent_scalar(
        "tag:yaml.org,2002:" + ("int" if re.fullmatch(r"[-+]?[0-9]+", v) else "float"), str(v), style=""
    ),
)
_Dumper.add_representer(Dup, lambda d, v: d.represent_mapping("tag:yaml.org,2002:map", v.pairs))


def to_yaml(value: Any, flow: bool) -> str:
    return yaml.dump(
        value, Dumper=_Dumper, sort_keys=False, allow_unicode=True, default_flow_style=flow, width=4096
    )


# --- data-level mutation --------------------------------------------------------------------


def _paths(value: Any, here: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [here]
    if isinstance(value, dict):
        for k, v in value.items():
            out += _paths(v, here + (k,))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out += _paths(v, here + (i,))
    return out


def _get(data: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        data = data[p]
    return data


def _set(data: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    _get(data, path[:-1])[path[-1]] = value
    return data


def _number(draw: st.DrawFn, old: Any) -> Any:
    choice = draw(st.integers(0, 5))
    if isinstance(old, (int, float)) and not isinstance(old, bool) and choice == 0:
        return -old
    if isinstance(old, (int, float)) and not isinstance(old, bool) and choice == 1:
        return old + 1e-9  # keys so close in time that a global system is ill-conditioned
    if isinstance(old, (int, float)) and not isinstance(old, bool) and choice == 2:
        return old * 1e6
    return draw(st.sampled_from(NUMBERS))


@st.composite
def mutate_data(draw: st.DrawFn, data: Any) -> Any:
    """Apply 1-4 structural mutations to a copy of ``data``."""
    data = json.loads(json.dumps(data))
    for _ in range(draw(st.integers(1, 4))):
        paths = _paths(data)
        numeric = [p for p in paths if isinstance(_get(data, p), (int, float)) and p]
        op = draw(
            st.sampled_from(["delete", "duplicate", "swap", "type", "number", "number", "rename", "move"])
        )
        if op == "number" and numeric:
            path = draw(st.sampled_from(numeric))
            data = _set(data, path, _number(draw, _get(data, path)))
            continue
        path = draw(st.sampled_from(paths))
        node = _get(data, path)
        parent = _get(data, path[:-1]) if path else None
        if op == "delete" and path:
            del parent[path[-1]]
        elif op == "duplicate" and isinstance(parent, list):
            parent.insert(path[-1], json.loads(json.dumps(node)))
        elif op == "duplicate" and isinstance(parent, dict):
            pairs = list(parent.items())
            i = list(parent).index(path[-1])
            pairs.insert(i + 1, (path[-1], node))  # the same key twice
            data = _set(data, path[:-1], Dup(pairs))
            break  # a Dup is not walked again
        elif op == "swap" and isinstance(node, (dict, list)) and len(node) >= 2:
            keys = list(node) if isinstance(node, dict) else list(range(len(node)))
            i, j = draw(st.sampled_from(keys)), draw(st.sampled_from(keys))
            node[i], node[j] = node[j], node[i]
        elif op == "type":
            data = _set(data, path, draw(st.sampled_from(OTHER_VALUES + NUMBERS)))
        elif op == "rename" and isinstance(parent, dict):
            new = draw(st.sampled_from(KEY_NAMES + [str(path[-1])[:-1], str(path[-1]).upper()]))
            if new not in parent:
                parent[new] = parent.pop(path[-1])
        elif op == "move":  # a subtree from elsewhere in the file
            other = _get(data, draw(st.sampled_from(paths)))
            data = _set(data, path, json.loads(json.dumps(other)))
        else:
            data = _set(data, path, draw(st.sampled_from(OTHER_VALUES + NUMBERS)))
    return data


# --- text-level mutation ---------------------------------------------------------------------


@st.composite
def mutate_bytes(draw: st.DrawFn, raw: bytes) -> bytes:
    """Apply 1-4 byte- or line-level mutations (and maybe a re-encoding) to ``raw``."""
    if draw(st.integers(0, 4)) == 0:
        encoding = draw(st.sampled_from(ENCODINGS))
        raw = raw.decode("utf-8").encode(encoding, errors="replace")
    for _ in range(draw(st.integers(1, 4))):
        n = len(raw)
        op = draw(st.sampled_from(["truncate", "flip", "delete", "insert", "dupline", "swaplines", "bom"]))
        i = draw(st.integers(0, max(n - 1, 0)))
        j = draw(st.integers(i, min(n, i + 64)))
        if op == "truncate":
            raw = raw[:i]
        elif op == "flip" and n:
            mask = draw(st.sampled_from([1, 2, 4, 8, 16, 32, 64, 128, 0xFF]))
            raw = raw[:i] + bytes([raw[i] ^ mask]) + raw[i + 1 :]
        elif op == "delete":
            raw = raw[:i] + raw[j:]
        elif op == "insert":
            snippet = draw(st.sampled_from(SNIPPETS)).encode("utf-8", errors="surrogatepass")
            raw = raw[:i] + snippet + raw[i:]
        elif op in ("dupline", "swaplines"):
            lines = raw.splitlines(keepends=True)
            if lines:
                a = draw(st.integers(0, len(lines) - 1))
                b = draw(st.integers(0, len(lines) - 1))
                if op == "dupline":
                    lines.insert(a, lines[a])
                else:
                    lines[a], lines[b] = lines[b], lines[a]
                raw = b"".join(lines)
        elif op == "bom":
            raw = (
                draw(st.sampled_from([b"\xef\xbb\xbf", b"\xff\xfe", b"\xfe\xff", b"\x00\x00\xfe\xff"])) + raw
            )
    return raw


# --- running and judging ---------------------------------------------------------------------

USAGE = re.compile(r"^(Usage: |Try '|Error: )")
SVG_NUMBER_JUNK = re.compile(r"nan|inf", re.IGNORECASE)


def located(line: str, file: str) -> bool:
    """Whether a stderr line names where its problem is."""
    if line.startswith("error: ") or USAGE.match(line):
        return True
    return re.match(re.escape(file) + r"(:\d+:\d+)?: \S", line) is not None


def run(*args: str) -> Result:
    result = CliRunner().invoke(main, list(args), prog_name="inbetween")
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"inbetween {' '.join(args)} raised {result.exception!r}") from result.exception
    assert result.exit_code in (0, 1, 2), (args, result.exit_code, result.stderr)
    assert "Traceback" not in result.stdout and "Traceback" not in result.stderr, result.stderr
    return result


def judge(result: Result, file: str) -> None:
    if result.exit_code != 2:
        return
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert lines, "exit 2 without a message"
    usage = any(line.startswith("Usage: ") for line in lines)
    for line in lines:
        if usage and line.startswith("  "):
            continue  # click's usage text
        assert located(line, file), f"not located: {line!r}"
    assert len(lines) == len(set(lines)), f"a problem reported twice: {lines}"


def first_frame(file: Path) -> int | None:
    """The scene's first frame, when the (valid) file says so plainly."""
    try:
        data = parse(file.read_bytes().decode("utf-8-sig"), "json" if file.suffix == ".json" else "yaml").data
        lo = data["timing"]["frames"][0]
    except Exception:
        return None
    return lo if isinstance(lo, int) and not isinstance(lo, bool) else None


def exercise(file: Path, out: Path, render: bool, png: bool) -> Result:
    """validate (and render, if valid and asked) ``file``; check every property."""
    start = time.monotonic()
    checked = run("validate", str(file))
    judge(checked, str(file))
    if render and checked.exit_code in (0, 1):
        lo = first_frame(file)
        span = f"{lo}:{lo + 2}" if lo is not None else ":2"
        fmt = "svg,png" if png else "svg"
        result = run(
            "render", str(file), "-o", str(out), "--format", fmt, "--frames", span, "--jobs", "1", "-q"
        )
        judge(result, str(file))  # exit 2 is possible: --frames outside the range, the pixel limit
        for svg in out.glob("frame_*.svg"):
            root = ET.parse(svg).getroot()
            for path in root.iter("{http://www.w3.org/2000/svg}path"):
                assert not SVG_NUMBER_JUNK.search(path.get("d", "")), (svg.name, path.get("d"))
        if png:
            from PIL import Image

            for frame in out.glob("frame_*.png"):
                with Image.open(frame) as image:
                    image.load()
    if checked.exit_code in (0, 1):
        # snap needs every CV's position (JSON or YAML alike); what it writes must read back
        snapped = out.parent / ("snapped" + file.suffix)
        result = run("snap", str(file), "-o", str(snapped), "--force", "-q")
        judge(result, str(file))
        if result.exit_code in (0, 1) and snapped.exists():
            again = run("validate", str(snapped), "-q")
            assert again.exit_code in (0, 1), again.stderr
    elapsed = time.monotonic() - start
    assert elapsed < BOUND, f"took {elapsed:.1f} s"
    return checked


def _scratch(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("fuzz")


def _sample_data(sample: Path) -> Any:
    kind = "json" if sample.suffix == ".json" else "yaml"
    return parse(sample.read_text(encoding="utf-8"), kind).data


# --- the tests -------------------------------------------------------------------------------


def test_there_are_samples_to_fuzz() -> None:
    assert SAMPLES


@pytest.mark.parametrize("sample", SAMPLES, ids=[p.name for p in SAMPLES])
def test_text_mutants_never_crash(sample: Path, tmp_path_factory: pytest.TempPathFactory) -> None:
    raw = sample.read_bytes()

    @FUZZ
    @given(mutant=mutate_bytes(raw), render=st.booleans(), png=st.integers(0, 5))
    def check(mutant: bytes, render: bool, png: int) -> None:
        folder = _scratch(tmp_path_factory)
        file = folder / sample.name
        file.write_bytes(mutant)
        exercise(file, folder / "out", render, png == 0)

    check()


@pytest.mark.parametrize("sample", SAMPLES, ids=[p.name for p in SAMPLES])
def test_data_mutants_never_crash(sample: Path, tmp_path_factory: pytest.TempPathFactory) -> None:
    data = _sample_data(sample)

    @FUZZ
    @given(
        mutant=mutate_data(data),
        kind=st.sampled_from(["yaml", "yaml-flow", "json"]),
        render=st.booleans(),
        png=st.integers(0, 5),
    )
    def check(mutant: Any, kind: str, render: bool, png: int) -> None:
        folder = _scratch(tmp_path_factory)
        if kind == "json":
            file = folder / (sample.stem + ".json")
            file.write_text(to_json(mutant), encoding="utf-8")
        else:
            file = folder / (sample.stem + ".yaml")
            file.write_text(to_yaml(mutant, kind == "yaml-flow"), encoding="utf-8")
        exercise(file, folder / "out", render, png == 0)

    check()


def _problems(result: Result, file: Path) -> list[str]:
    """Problem lines without their file, line and column: what JSON and YAML must share."""
    out = []
    for line in result.stderr.splitlines():
        line = re.sub("^" + re.escape(str(file)) + r"(:\d+:\d+)?: ", "", line)
        out.append(line.replace(str(file), "FILE"))
    return out


@pytest.mark.parametrize("sample", SAMPLES, ids=[p.name for p in SAMPLES])
def test_json_and_yaml_mutants_give_the_same_errors(
    sample: Path, tmp_path_factory: pytest.TempPathFactory
) -> None:
    data = _sample_data(sample)

    @FUZZ
    @given(mutant=mutate_data(data))
    def check(mutant: Any) -> None:
        folder = _scratch(tmp_path_factory)
        as_json, as_yaml = folder / "scene.json", folder / "scene.yaml"
        as_json.write_text(to_json(mutant), encoding="utf-8")
        as_yaml.write_text(to_yaml(mutant, False), encoding="utf-8")
        start = time.monotonic()
        j = run("validate", str(as_json), "-q")
        y = run("validate", str(as_yaml), "-q")
        assert time.monotonic() - start < BOUND
        judge(j, str(as_json))
        judge(y, str(as_yaml))
        assert j.exit_code == y.exit_code, (j.stderr, y.stderr)
        if j.exit_code == 2:
            assert _problems(j, as_json) == _problems(y, as_yaml)

    check()


@pytest.mark.parametrize(
    "tag",
    [
        "!!python/object/apply:os.system ['touch {sentinel}']",
        "!!python/object/new:os.system ['touch {sentinel}']",
        "!!python/object/apply:subprocess.call [['touch', '{sentinel}']]",
        "!!python/name:os.system",
        "!!python/module:os",
        "!!binary aGVsbG8=",
        "!!set {{a: null}}",
        "!!timestamp 2001-12-14",
        "!custom 1",
        "!<tag:yaml.org,2002:python/object/apply:os.system> ['touch {sentinel}']",
    ],
)
def test_no_tag_constructs_anything(tmp_path: Path, tag: str) -> None:
    sentinel = tmp_path / "pwned"
    for sample in [p for p in SAMPLES if p.suffix == ".yaml"][:2]:
        text = sample.read_text(encoding="utf-8")
        file = tmp_path / sample.name
        file.write_text(
            re.sub(
                r"^inbetween: 1$", "inbetween: " + tag.format(sentinel=sentinel), text, count=1, flags=re.M
            ),
            encoding="utf-8",
        )
        for command in (["validate", str(file)], ["render", str(file), "-o", str(tmp_path / "out")]):
            result = run(*command)
            assert result.exit_code == 2
            judge(result, str(file))
            assert "is not allowed in a scene file" in result.stderr, result.stderr
    assert not sentinel.exists()
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("sample", SAMPLES, ids=[p.name for p in SAMPLES])
def test_raw_non_ascii_text_in_json_keeps_positions(
    sample: Path, tmp_path_factory: pytest.TempPathFactory
) -> None:
    """Raw non-ASCII characters (U+0080 among them) in JSON strings: snap and validate never crash."""
    data = _sample_data(sample)

    @FUZZ
    @given(
        mutant=mutate_data(data),
        name=st.text(st.characters(min_codepoint=0x80, max_codepoint=0x2FFF), min_size=1, max_size=8),
    )
    def check(mutant: Any, name: str) -> None:
        if isinstance(mutant, dict) and isinstance(mutant.get("constraints"), list):
            for c in mutant["constraints"]:
                if isinstance(c, dict):
                    c["name"] = name
        folder = _scratch(tmp_path_factory)
        file = folder / "scene.json"
        file.write_text(to_json(mutant, ascii=False), encoding="utf-8")
        exercise(file, folder / "out", False, False)

    check()
