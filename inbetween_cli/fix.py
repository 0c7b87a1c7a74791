"""``inbetween fix``: the fewest edits that make the scene's constraints guaranteed, applied in one go.

From every part that is not guaranteed, the planner collects what its criteria's fixes
ask of the curves' tracks, in dependency order (a ``b`` curve before the ``a`` curves
attached to it, as :mod:`.constraints.snapping` orders them):

- a method that is not linear in the data (``clamped``) becomes ``tcb``; two curves of
  one part with different methods or ends take the ``b`` side's;
- a key time one curve has and the other lacks is inserted into the curve that lacks it,
  with that curve's own interpolated CVs there (its drawing at that time is unchanged;
  its motion between keys changes, since the new key is one more data point of its
  trajectory) and the other curve's T/C/B/ease values;
- T/C/B/ease values are copied from the ``b`` side onto the dependent ``a`` side, or
  onto ``b`` when ``a``'s value is already fixed by another constraint;

then the keys are snapped (:func:`~.snap.snap_keys`). Two constraints that want
different values for one field, and a constraint that would change a value another one
copies, are conflicts: neither constraint is edited, and the plan says which and why.

Every edit is made at the source position of the value it changes (or, for a field or
key that is not written, inserted in the style of its neighbours), so comments and
layout are kept. No I/O here: :func:`plan_fix` returns the new text and the edits.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .constraints.check import Checker
from .constraints.kinds import PairPart, Part
from .constraints.parts import expand
from .constraints.snapping import order
from .scene.load import read_scene
from .scene.model import Scene
from .scene.source import Source
from .snap import rewrite, snap_keys
from .timeline import compile_scene, drawing_times, frame_numbers

#: The per-key fields of a track, as the scene writes them.
KEY_FIELDS = ("tension", "continuity", "bias", "ease_in", "ease_out")
#: The method a non-linear one becomes.
LINEAR_METHOD = "tcb"


@dataclass(frozen=True)
class Edit:
    """One change: ``curve`` (``None``: the scene), key time (``None``: the curve), field, old → new, why."""

    curve: str | None
    t: float | None
    field: str
    old: str
    new: str
    why: str

    def text(self) -> str:
        """``tail t=24 tension: 0.2 → 0 (tail-on-body: as body's)``."""
        where = "scene" if self.curve is None else self.curve
        if self.t is not None:
            where += f" t={self.t:g}"
        return f"{where} {self.field}: {self.old} → {self.new} ({self.why})"


@dataclass(frozen=True)
class Conflict:
    """Constraints left unedited because their edits disagree."""

    constraints: tuple[str, ...]
    why: str


@dataclass
class FixPlan:
    """The new text, every edit made, the conflicts, and whether anything changed."""

    text: str
    edits: list[Edit] = field(default_factory=list)
    conflicts: list[Conflict] = field(default_factory=list)

    @property
    def changed(self) -> bool:
        """Whether any edit was made."""
        return bool(self.edits)


@dataclass
class _State:
    """The planned tracks: per curve its method, ends, and key fields by time."""

    method: dict[str, str]
    ends: dict[str, str]
    keys: dict[str, dict[float, dict[str, float]]]
    #: curve → the curve whose timing it takes (``timing_of``, to the end of the chain), or itself
    root: dict[str, str] = field(default_factory=dict)
    #: (curve, t or None, field) → (value, constraint) written or relied upon
    written: dict[tuple[str, float | None, str], tuple[Any, str]] = field(default_factory=dict)
    read: dict[tuple[str, float | None, str], tuple[Any, str]] = field(default_factory=dict)


def _state(scene: Scene) -> _State:
    rig = compile_scene(scene)
    method = {n: c.track.method for n, c in rig.curves.items()}
    ends = {n: c.track.ends for n, c in rig.curves.items()}
    keys = {
        n: {float(k.t): {f: float(getattr(k, f)) for f in KEY_FIELDS} for k in c.keys}
        for n, c in scene.curves.items()
    }
    root = {n: rig.timing_source(n) or n for n in rig.curves}
    return _State(method, ends, keys, root)


def _wanted(ev: Checker, scene: Scene, part: Part[Any], crit: dict[str, Any]) -> list[tuple[str, str, str]]:
    """What a part needs: ``(what, a, b)`` with ``what`` in ``linearize``, ``conform``."""
    out = []
    if not crit["unique"].ok:
        out += [("linearize", n, n) for n in part.curves]
    if not crit["conformity"].ok and len(part.curves) == 2:
        a, b = part.curves
        out.append(("conform", a, b))
    return out


def _try(
    st: _State,
    name: str,
    writes: list[tuple[str, float | None, str, Any]],
    reads: list[tuple[str, float | None, str, Any]],
) -> str | None:
    """The constraint these writes conflict with, or ``None`` (then they are recorded)."""
    for c, t, f, v in writes:
        for table in (st.written, st.read):
            hit = table.get((c, t, f))
            if hit is not None and hit[0] != v and hit[1] != name:
                return hit[1]
    for c, t, f, v in reads:
        hit = st.written.get((c, t, f))
        if hit is not None and hit[0] != v and hit[1] != name:
            return hit[1]
    for c, t, f, v in writes:
        st.written[(c, t, f)] = (v, name)
    for c, t, f, v in reads:
        st.read.setdefault((c, t, f), (v, name))
    return None


def _conform(st: _State, dst: str, src: str) -> tuple[list[Any], list[Any]]:
    """Writes making ``dst``'s track equal ``src``'s, and the reads of ``src`` they rely on.

    A curve that takes another's timing (``timing_of``) has no track of its own: the
    edits go to the curve it takes it from (which has the same track).
    """
    dst, src = st.root[dst], st.root[src]
    writes: list[Any] = []
    if dst == src:
        return writes, []
    reads: list[Any] = []
    if st.method[dst] != st.method[src]:
        writes.append((dst, None, "method", st.method[src]))
        reads.append((src, None, "method", st.method[src]))
    if st.ends[dst] != st.ends[src]:
        writes.append((dst, None, "ends", st.ends[src]))
        reads.append((src, None, "ends", st.ends[src]))
    for t in sorted(set(st.keys[src]) - set(st.keys[dst])):
        writes.append((dst, t, "key", "insert"))
    for t in sorted(set(st.keys[dst]) - set(st.keys[src])):
        writes.append((src, t, "key", "insert"))
    for t in sorted(set(st.keys[src]) | set(st.keys[dst])):
        vs = st.keys[src].get(t) or st.keys[dst][t]
        vd = st.keys[dst].get(t) or st.keys[src][t]
        for f in KEY_FIELDS:
            if vd[f] != vs[f]:
                writes.append((dst, t, f, vs[f]))
            # both curves' values are relied upon, changed or not: a later edit must keep them
            reads += [(src, t, f, vs[f]), (dst, t, f, vs[f])]
    reads += [(c, None, f, getattr(st, f)[src]) for c in (src, dst) for f in ("method", "ends")]
    return writes, reads


def _apply(st: _State, writes: list[Any]) -> None:
    for c, t, f, v in writes:
        if f == "method":
            st.method[c] = v
        elif f == "ends":
            st.ends[c] = v
        elif f == "key":
            other = next(
                (st.keys[o][t] for o in st.keys if o != c and t in st.keys[o]), dict.fromkeys(KEY_FIELDS, 0.0)
            )
            st.keys[c][t] = dict(other)
        else:
            st.keys[c][t][f] = v


def plan_tracks(scene: Scene) -> tuple[_State, dict[str, list[Any]], list[Conflict], dict[str, str]]:
    """The planned track edits per constraint, the conflicts, and why each side was chosen."""
    rig = compile_scene(scene)
    frames = frame_numbers(scene.timing)
    ev = Checker(rig, frames, drawing_times(scene.timing, frames), samples=0)
    specs = expand(scene)
    results = ev.check_many(specs)
    needs: list[tuple[str, str, str, str]] = []
    for spec, res in zip(specs, results, strict=True):
        for part, pr in zip(spec.parts, res.parts, strict=True):
            if pr.verdict == "guaranteed":
                continue
            for what, a, b in _wanted(ev, scene, part, pr.criteria):
                if (spec.name, what, a, b) not in needs:
                    needs.append((spec.name, what, a, b))
    pairs = [p for spec in specs for p in spec.parts if isinstance(p, PairPart)]
    rank = {n: i for i, n in enumerate(order(list(scene.curves), pairs))}
    needs.sort(key=lambda n: (n[1] != "linearize", rank[n[2]]))
    # the curves of constraints that need no track edit are held as they are
    held: list[tuple[str, tuple[str, ...]]] = [
        (spec.name, part.curves)
        for spec in specs
        for part in spec.parts
        if len(part.curves) == 2 and spec.name not in {n[0] for n in needs}
    ]
    excluded: set[str] = set()
    conflicts: list[Conflict] = []
    while True:
        st, planned, sides, clash = _plan_once(scene, needs, excluded, ev, held)
        if clash is None:
            return st, planned, conflicts, sides
        conflicts.append(clash)
        excluded |= set(clash.constraints)


def _whose(st: _State, curve: str) -> str:
    """``tail``, or ``ear, whose timing tail takes (timing_of)``: the curve an edit of ``curve``'s track goes to."""
    root = st.root[curve]
    return curve if root == curve else f"{root}, whose timing {curve} takes (timing_of)"


def _plan_once(
    scene: Scene,
    needs: list[tuple[str, str, str, str]],
    excluded: set[str],
    ev: Checker,
    held: list[tuple[str, tuple[str, ...]]],
) -> tuple[_State, dict[str, list[Any]], dict[str, str], Conflict | None]:
    """One planning pass without the ``excluded`` constraints; stops at the first conflict."""
    st = _state(scene)
    for name, (a, b) in held:
        _try(st, name, [], _conform(st, a, b)[1])
    planned: dict[str, list[Any]] = {}
    sides: dict[str, str] = {}
    for name, what, a, b in needs:
        if name in excluded:
            continue
        if what == "linearize":
            if (
                ev.tracks.superposition_error(ev.rig.curves[a].track) <= 1e-9
                or st.method[st.root[a]] == LINEAR_METHOD
            ):
                continue
            writes: list[Any] = [(st.root[a], None, "method", LINEAR_METHOD)]
            hit = _try(st, name, writes, [])
            if hit is not None:
                return (
                    st,
                    planned,
                    sides,
                    Conflict((hit, name), f"{hit} and {name} want different methods for {a}"),
                )
        else:
            writes, reads = _conform(st, a, b)
            hit = _try(st, name, writes, reads)
            if hit is None:
                sides[name] = f"edits {_whose(st, a)}, the dependent (a) side"
            else:
                writes, reads = _conform(st, b, a)
                if _try(st, name, writes, reads) is not None:
                    fields = sorted({f for _, _, f, _ in _conform(st, a, b)[0]})
                    why = f"{hit} and {name} want different {', '.join(fields)} on {a} or {b}"
                    return st, planned, sides, Conflict((hit, name), why)
                sides[name] = f"edits {_whose(st, b)}, the b side: {a}'s values are fixed by {hit}"
        _apply(st, writes)
        planned.setdefault(name, []).extend(writes)
    return st, planned, sides, None


# --- text edits ------------------------------------------------------------------------------


def _offsets(text: str) -> list[int]:
    starts = [0]
    for m in re.finditer(r"\r\n|\n|\r", text):
        starts.append(m.end())
    return starts


def _num(v: float) -> str:
    return str(int(v)) if float(v).is_integer() else repr(float(v))


@dataclass(frozen=True)
class _Raw:
    """Text written as is (a flow mapping)."""

    text: str


class _Text:
    """The scene text and its source positions; edits are collected, then applied at once."""

    def __init__(self, text: str, source: Source, json: bool) -> None:
        self.text, self.source, self.json = text, source.resolve(), json
        self.lines = _offsets(text)
        self.edits: list[tuple[int, int, str]] = []
        #: the file's line ending: new lines are written with it (a CRLF file stays CRLF)
        self.nl = "\r\n" if "\r\n" in text else "\r" if "\r" in text else "\n"

    def offset(self, path: tuple[Any, ...], key: bool = False) -> int:
        line, col = (self.source.key_positions if key else self.source.positions)[path]
        return self.lines[line - 1] + col - 1

    def q(self, name: str) -> str:
        return f'"{name}"' if self.json else name

    def value(self, v: Any) -> str:
        if isinstance(v, _Raw):
            return v.text
        if isinstance(v, str):
            return f'"{v}"' if self.json else v
        return _num(v)

    def replace(self, path: tuple[Any, ...], new: str) -> None:
        start, end = self.source.spans[path]
        self.edits.append((start, end, new))

    def set_field(self, mapping: tuple[Any, ...], name: str, value: Any) -> None:
        """Set ``mapping.name`` to ``value``: in place when written, else added after its last field."""
        path = (*mapping, name)
        if path in self.source.spans:
            self.replace(path, self.value(value))
            return
        data = _get(self.source.data, mapping)
        last = list(data)[-1]
        end = self._end((*mapping, last))
        first = self.offset((*mapping, next(iter(data))), key=True)
        line_start = self.lines[_line_of(self.lines, first)]
        prefix = self.text[line_start:first]
        if self._is_flow(first):
            if prefix.strip():  # {t: 0, cvs: [...]}: in the line
                self.edits.append((end, end, f", {self.q(name)}: {self.value(value)}"))
            else:  # a field a line, as JSON writes them
                self.edits.append((end, end, f",{self.nl}{prefix}{self.q(name)}: {self.value(value)}"))
        else:
            indent = first - line_start
            eol = self._eol(end)
            self.edits.append((eol, eol, self.nl + " " * indent + f"{name}: {self.value(value)}"))

    def _is_flow(self, first: int) -> bool:
        """Whether the mapping whose first key is at offset ``first`` is a flow mapping (``{...}``, JSON)."""
        i = first - 1
        while i >= 0 and self.text[i] in " \t\r\n":
            i -= 1
        return self.json or (i >= 0 and self.text[i] == "{")

    def _end(self, path: tuple[Any, ...]) -> int:
        """Offset just past the text of the value at ``path`` (a scalar or a flow collection)."""
        if path in self.source.spans:
            return self.source.spans[path][1]
        data = _get(self.source.data, path)
        children = list(range(len(data))) if isinstance(data, list) else list(data)
        end = self._end((*path, children[-1]))
        closing = "]" if isinstance(data, list) else "}"
        m = re.compile(r"\s*" + re.escape(closing)).match(self.text, end)
        return m.end() if m else end

    def _eol(self, offset: int) -> int:
        m = re.compile(r"[^\r\n]*").match(self.text, offset)
        return m.end() if m else offset

    def insert_key(self, curve: str, before: int | None, entry: str) -> None:
        """Insert the flow mapping ``entry`` into ``curve``'s keys: before key index ``before``, or after the last.

        In the style of the neighbour key: a block item (``- {...}``) on a line of its
        own, above the comment lines that lead the key it goes before; an item of a flow
        list (or a JSON array) on its own line when that key starts its line, else in
        the line, after a comma.
        """
        keys = ("curves", curve, "keys")
        n = len(_get(self.source.data, keys))
        ref = before if before is not None else n - 1
        start = self.offset((*keys, ref))
        row = _line_of(self.lines, start)
        line_start = self.lines[row]
        prefix = self.text[line_start:start]
        block = not self.json and prefix.strip().startswith("-")
        if not block and prefix.strip():
            if before is not None:
                self.edits.append((start, start, entry + ", "))
            else:
                end = self._end((*keys, ref))
                self.edits.append((end, end, ", " + entry))
            return
        if before is not None:
            # the comments just above a key belong to it: the new key goes above them
            while row > 0 and not self.json:
                above = self.text[self.lines[row - 1] : self.lines[row]].strip()
                if not above.startswith("#"):
                    break
                row -= 1
            at = self.lines[row]
            if block:
                self.edits.append((at, at, prefix + entry + self.nl))
            else:
                self.edits.append((at, at, prefix + entry + "," + self.nl))
            return
        end = self._end((*keys, ref))
        if block:
            eol = self._eol(end)
            self.edits.append((eol, eol, self.nl + prefix + entry))
        else:
            self.edits.append((end, end, "," + self.nl + prefix + entry))

    def result(self) -> str:
        out = self.text
        for start, end, new in sorted(self.edits, key=lambda e: (e[0], e[1]), reverse=True):
            out = out[:start] + new + out[end:]
        return out


def _line_of(lines: list[int], offset: int) -> int:
    import bisect

    return bisect.bisect_right(lines, offset) - 1


def _get(data: Any, path: tuple[Any, ...]) -> Any:
    for p in path:
        data = data[p]
    return data


def _key_entry(doc: _Text, t: float, cvs: Any, params: dict[str, float] | None) -> str:
    """A key as a flow mapping: ``{t: 4, cvs: [[1, 2], ...], tension: 0.5}``; ``cvs`` only without ``params``.

    ``params`` ``None``: the key of a curve that takes its timing from another (``timing_of``).
    """
    rows = ", ".join("[" + ", ".join(_num(float(f"{x:.12g}")) for x in row) + "]" for row in cvs)
    if params is None:
        return "{" + f"{doc.q('cvs')}: [{rows}]" + "}"
    extra = "".join(f", {doc.q(k)}: {_num(v)}" for k, v in params.items() if v)
    return "{" + f"{doc.q('t')}: {_num(t)}, {doc.q('cvs')}: [{rows}]{extra}" + "}"


def plan_fix(text: str, file: str, scene: Scene, source: Source) -> FixPlan:
    """The fixed scene text and the edits made (see the module docstring).

    Raises
    ------
    InbetweenError
        The edited text does not load (cannot happen for a valid scene).
    """
    st, planned, conflicts, sides = plan_tracks(scene)
    json = file.endswith(".json")
    doc = _Text(text, source, json)
    edits: list[Edit] = []
    rig = compile_scene(scene)
    done: set[tuple[str, str]] = set()
    for constraint, writes in planned.items():
        side = sides.get(constraint)
        for c, t, f, v in writes:
            curve = scene.curves[c]
            if f == "method" or f == "ends":
                why = f"{constraint}: " + (
                    f"{v} is linear in the data"
                    if f == "method" and v == LINEAR_METHOD
                    else "as the other curve"
                )
                own = getattr(curve.interpolation, f)
                inherited = str(getattr(scene.interpolation, f))
                if own is None and ("interpolation", f) in doc.source.spans:
                    if ("interpolation", f) in done:
                        continue
                    done.add(("interpolation", f))
                    doc.replace(("interpolation", f), doc.value(v))
                    why += "; the scene's, so every curve without its own changes"
                    edits.append(Edit(None, None, f"interpolation.{f}", inherited, str(v), why))
                    continue
                if (
                    ("curves", c, "interpolation") in doc.source.positions
                    and isinstance(source.data["curves"][c].get("interpolation"), dict)
                    and source.data["curves"][c]["interpolation"]
                ):
                    doc.set_field(("curves", c, "interpolation"), f, v)
                else:
                    raw = "{" + f"{doc.q(f)}: {doc.value(v)}" + "}"
                    doc.set_field(("curves", c), "interpolation", _Raw(raw))
                edits.append(Edit(c, None, f"interpolation.{f}", str(own or inherited), str(v), why))
            elif f == "key":
                times = [float(k.t) for k in curve.keys]
                before = next((i for i, tk in enumerate(times) if tk > t), None)
                why = f"{constraint}: the other curve has a key there; {c}'s drawing at t={t:g} is kept, its motion between keys changes"
                # the curves that take c's timing (timing_of) get a key there too, cvs only
                takers = [n for n in scene.curves if n != c and st.root[n] == c]
                for n in (c, *takers):
                    cvs = rig.curves[n].cvs(np.array([t]))[0]
                    timed = n == c
                    doc.insert_key(n, before, _key_entry(doc, t, cvs, st.keys[c][t] if timed else None))
                    edits.append(
                        Edit(
                            n,
                            t,
                            "key",
                            "(none)",
                            f"inserted with {n}'s own CVs at t={t:g}",
                            why
                            if timed
                            else f"{constraint}: {n} takes {c}'s timing (timing_of); {n}'s drawing at t={t:g} is kept",
                        )
                    )
            else:
                k = next((i for i, kk in enumerate(curve.keys) if float(kk.t) == t), None)
                old = float(getattr(curve.keys[k], f)) if k is not None else 0.0
                if k is not None:
                    doc.set_field(("curves", c, "keys", k), f, v)
                    edits.append(
                        Edit(c, t, f, _num(old), _num(v), f"{constraint}: {side}" if side else constraint)
                    )
    new_text = doc.result()
    loaded = read_scene(file, new_text)
    keys, moves = snap_keys(loaded.scene)
    snapped = rewrite(new_text, loaded.source, loaded.scene, keys)
    for m in moves:
        old_keys = compile_scene(loaded.scene).curves[m.curve].keys
        k = list(compile_scene(loaded.scene).curves[m.curve].track.times).index(m.t)
        for i in m.indices:
            old_cvs = "[" + ", ".join(_num(x) for x in old_keys[k, i]) + "]"
            new_cvs = "[" + ", ".join(_num(x) for x in keys[m.curve][k, i]) + "]"
            edits.append(Edit(m.curve, m.t, f"cvs[{i}]", old_cvs, new_cvs, "snap"))
    return FixPlan(snapped, edits, conflicts)
