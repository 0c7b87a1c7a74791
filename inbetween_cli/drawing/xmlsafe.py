"""Safe XML reading: defusedxml as the gate, then a located tree (line and column per element).

defusedxml refuses entity declarations (billion laughs), external entities and external
DTD references; the tree builder below sets the same expat handlers again, so nothing
is ever expanded or fetched, and records each element's position for messages.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

import defusedxml
import defusedxml.ElementTree

from .model import DrawingError

SVG_NS = "http://www.w3.org/2000/svg"
INKSCAPE_NS = "http://www.inkscape.org/namespaces/inkscape"
SODIPODI_NS = "http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"
XLINK_NS = "http://www.w3.org/1999/xlink"


@dataclass(eq=False)
class Node:
    """One XML element: ``tag`` and attribute names as ``{namespace}local`` (or ``local``)."""

    tag: str
    attrib: dict[str, str]
    line: int
    column: int
    parent: Node | None = None
    children: list[Node] = field(default_factory=list)

    @property
    def local(self) -> str:
        """Tag without its namespace."""
        return self.tag.rpartition("}")[2]

    @property
    def namespace(self) -> str:
        """The tag's namespace ('' for none)."""
        return self.tag[1:].partition("}")[0] if self.tag.startswith("{") else ""

    def get(self, name: str, default: str | None = None) -> str | None:
        """Attribute ``name`` (``{ns}local`` for namespaced ones)."""
        return self.attrib.get(name, default)

    def describe(self) -> str:
        """``<path id="p1">``-style text for messages (label too, when there is one)."""
        out = "<" + self.local
        ident = self.get("id")
        label = self.get(f"{{{INKSCAPE_NS}}}label")
        if ident is not None:
            out += f' id="{ident}"'
        if label is not None:
            out += f' inkscape:label="{label}"'
        return out + ">"


class _Refused(Exception):
    pass


def _refuse(*_args: object) -> None:
    raise _Refused


def read_tree(path: Path, max_bytes: int, max_depth: int, max_elements: int) -> Node:
    """The root element of the XML file ``path``, refusing anything unsafe.

    Raises
    ------
    DrawingError
        Unreadable, too big, not well-formed, entity declarations or external
        references, too deep or too many elements.
    """
    name = str(path)
    try:
        size = path.stat().st_size
        if size > max_bytes:
            raise DrawingError.at(
                name,
                f"file is {size} bytes, more than the limit of {max_bytes} (raise with --limit file-size=N)",
            )
        data = path.read_bytes()
    except OSError as err:
        raise DrawingError.at(name, f"cannot read: {err.strerror or err}") from None
    if len(data) > max_bytes:
        raise DrawingError.at(name, f"file is more than the limit of {max_bytes} bytes")
    try:
        defusedxml.ElementTree.fromstring(data, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    except defusedxml.EntitiesForbidden as err:
        raise DrawingError.at(
            name, f"entity declaration {err.name!r} refused (entities are not allowed)"
        ) from None
    except defusedxml.ExternalReferenceForbidden as err:
        raise DrawingError.at(name, f"external reference {err.sysid!r} refused") from None
    except defusedxml.DefusedXmlException as err:
        raise DrawingError.at(name, f"unsafe XML refused: {err}") from None
    except defusedxml.ElementTree.ParseError as err:
        line, column = getattr(err, "position", (0, 0))
        raise DrawingError.at(
            name, f"not an SVG file: not well-formed XML ({err.msg})", line, column + 1
        ) from None
    except (ValueError, RecursionError) as err:
        raise DrawingError.at(name, f"not an SVG file: {err}") from None
    return _build(name, data, max_depth, max_elements)


def _build(name: str, data: bytes, max_depth: int, max_elements: int) -> Node:
    parser = expat.ParserCreate(namespace_separator="}")
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.EntityDeclHandler = _refuse
    parser.UnparsedEntityDeclHandler = _refuse
    parser.ExternalEntityRefHandler = _refuse  # type: ignore[assignment]  # raises: never returns typeshed's int
    stack: list[Node] = []
    roots: list[Node] = []
    count = 0

    def qualify(text: str) -> str:
        ns, sep, local = text.rpartition("}")
        return f"{{{ns}}}{local}" if sep else text

    def start(tag: str, attrs: dict[str, str]) -> None:
        nonlocal count
        count += 1
        if count > max_elements:
            raise DrawingError.at(name, f"more than {max_elements} elements", parser.CurrentLineNumber)
        if len(stack) >= max_depth:
            raise DrawingError.at(
                name,
                f"elements nested deeper than {max_depth}",
                parser.CurrentLineNumber,
                parser.CurrentColumnNumber + 1,
            )
        node = Node(
            qualify(tag),
            {qualify(k): v for k, v in attrs.items()},
            parser.CurrentLineNumber,
            parser.CurrentColumnNumber + 1,
            stack[-1] if stack else None,
        )
        (stack[-1].children if stack else roots).append(node)
        stack.append(node)

    def end(_tag: str) -> None:
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except _Refused:
        raise DrawingError.at(name, "entity declarations and external references are refused") from None
    except expat.ExpatError as err:
        raise DrawingError.at(
            name, f"not well-formed XML ({expat.errors.messages[err.code]})", err.lineno, err.offset + 1
        ) from None
    if not roots:
        raise DrawingError.at(name, "not an SVG file: no root element")
    return roots[0]
