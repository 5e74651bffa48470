"""ELAN EAF (3.0) files <-> :class:`TierSet`, and ELAN templates (.etf).

Conventions (docs/tiers.md): times are whole milliseconds in TIME_ORDER, so times are kept
to the millisecond; each tier has a linguistic type of its own, named after it; an
interval becomes an ALIGNABLE_ANNOTATION; ELAN has no points, so a point tier's type is
named ``<tier>-points`` and each point is an annotation of :data:`POINT_MS` ms starting at
the point. The tier set's span is kept in HEADER properties ``ruth:xmin``/``ruth:xmax``
(exact); files without them span 0 to their last time. Tiers with a controlled vocabulary
reference it from their linguistic type. REF_ANNOTATIONs (symbolic tiers) take the time
of the annotation they refer to. Controlled vocabularies and media are not read back.
"""

from __future__ import annotations

import mimetypes
import os
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET

from ruth_engine.bounds import MAX_TIME_S, OutOfBounds, seconds, whole_number
from ruth_engine.fileio import atomic_write_bytes
from ruth_engine.tiers.errors import TierError, TierFormatError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet
from ruth_engine.tiers.vocabulary import Vocabulary

POINT_MS = 1
MAX_MS = int(MAX_TIME_S * 1000)
POINT_SUFFIX = "-points"
XMIN_PROPERTY, XMAX_PROPERTY = "ruth:xmin", "ruth:xmax"
SCHEMA_URL = "http://www.mpi.nl/tools/elan/EAFv3.0.xsd"
XSI = "http://www.w3.org/2001/XMLSchema-instance"
LANG = "und"  # ELAN's "undetermined" language for vocabulary entries
# XML cannot hold these; a carriage return it would read back as a line feed.
_XML_BAD = {c for c in range(32) if c not in (9, 10)} | {0xFFFE, 0xFFFF}


# -- writing -----------------------------------------------------------------------------

def eaf_text(tierset: TierSet, *, media: str | Path | None = None,
             eaf_path: str | Path | None = None,
             vocabularies: Mapping[str, Vocabulary] | None = None,
             date: str | None = None, template: bool = False) -> str:
    """The tier set as an EAF document; ``template`` leaves out every annotation (.etf).

    ``media`` is the recording (absolute MEDIA_URL and, with ``eaf_path``, a relative one);
    ``vocabularies`` maps tier names to the controlled vocabulary of that tier.
    """
    vocabularies = vocabularies or {}
    for tier in tierset.tiers:  # a name is an attribute value: XML's limits hold for it too
        bad = [c for c in tier.name if ord(c) in _XML_BAD or 0xD800 <= ord(c) <= 0xDFFF]
        if bad:
            raise TierError(f"tier name {tier.name[:40]!r} holds {bad[0]!r}, which XML (and "
                            "so EAF) cannot hold")
    root = ET.Element("ANNOTATION_DOCUMENT", {
        "AUTHOR": "", "DATE": date or _now(), "FORMAT": "3.0", "VERSION": "3.0",
        "xmlns:xsi": XSI, "xsi:noNamespaceSchemaLocation": SCHEMA_URL})
    header = ET.SubElement(root, "HEADER", {"MEDIA_FILE": "", "TIME_UNITS": "milliseconds"})
    if media is not None:
        ET.SubElement(header, "MEDIA_DESCRIPTOR", _media(Path(media), eaf_path))
    order = ET.SubElement(root, "TIME_ORDER")
    ids = _Ids()
    tier_elements = [_tier(tier, order, ids, template) for tier in tierset.tiers]
    props = {"lastUsedAnnotationId": str(ids.annotations)}
    if not template:  # a template is for recordings of any length
        props |= {XMIN_PROPERTY: repr(float(tierset.xmin)),
                  XMAX_PROPERTY: repr(float(tierset.xmax))}
    for name, value in props.items():
        ET.SubElement(header, "PROPERTY", {"NAME": name}).text = value
    order[:] = sorted(order, key=lambda slot: int(slot.attrib["TIME_VALUE"]))
    root.extend(tier_elements)
    for tier in tierset.tiers:
        root.append(_linguistic_type(tier, vocabularies.get(tier.name)))
    used = _used_vocabularies(tierset, vocabularies)
    if used:
        ET.SubElement(root, "LANGUAGE", {"LANG_DEF": "http://cdb.iso.org/lg/CDB-00130975-001",
                                         "LANG_ID": LANG, "LANG_LABEL": "undetermined (und)"})
    for vocabulary in used:
        root.append(_vocabulary(vocabulary))
    ET.indent(root, "    ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, "unicode") + "\n"


@dataclass
class _Ids:
    slots: int = 0
    annotations: int = 0


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%S") + _utc_offset()


def _utc_offset() -> str:
    minutes = -(time.altzone if time.daylight and time.localtime().tm_isdst else time.timezone)
    sign = "+" if minutes >= 0 else "-"
    minutes = abs(minutes) // 60
    return f"{sign}{minutes // 60:02d}:{minutes % 60:02d}"


def _media(media: Path, eaf_path: str | Path | None) -> dict[str, str]:
    mime = mimetypes.guess_type(media.name)[0] or "application/octet-stream"
    mime = {"audio/wav": "audio/x-wav", "audio/x-wave": "audio/x-wav"}.get(mime, mime)
    attrs = {"MEDIA_URL": media.resolve().as_uri(), "MIME_TYPE": mime}
    if eaf_path is not None:
        folder = Path(eaf_path).resolve().parent
        relative = os.path.relpath(media.resolve(), folder).replace(os.sep, "/")
        attrs["RELATIVE_MEDIA_URL"] = relative if relative.startswith(".") else "./" + relative
    return attrs


def _tier(tier: Tier, order: ET.Element, ids: _Ids, template: bool) -> ET.Element:
    element = ET.Element("TIER", {"LINGUISTIC_TYPE_REF": type_id(tier), "TIER_ID": tier.name})
    if template:
        return element
    slots: dict[int, str] = {}
    for start, end, label in _spans(tier):
        annotation = ET.SubElement(element, "ANNOTATION")
        ids.annotations += 1
        aligned = ET.SubElement(annotation, "ALIGNABLE_ANNOTATION", {
            "ANNOTATION_ID": f"a{ids.annotations}",
            "TIME_SLOT_REF1": _slot(start, slots, order, ids),
            "TIME_SLOT_REF2": _slot(end, slots, order, ids)})
        ET.SubElement(aligned, "ANNOTATION_VALUE").text = _xml_safe(label, tier.name)
    return element


def type_id(tier: Tier) -> str:
    return tier.name + (POINT_SUFFIX if isinstance(tier, PointTier) else "")


def _spans(tier: Tier) -> Iterator[tuple[int, int, str]]:
    """Each item as (start ms, end ms, label); raises where milliseconds cannot hold it."""
    previous_end = None
    for item in tier.items:
        if isinstance(item, Interval):
            start, end = _ms(item.start), _ms(item.end)
            if start >= end:
                raise TierError(f"tier {tier.name!r}: interval {item.start}..{item.end} "
                                f"{item.label!r} is shorter than EAF's 1 ms")
        else:
            start = _ms(item.time)
            end = start + POINT_MS
        if previous_end is not None and start < previous_end:
            raise TierError(f"tier {tier.name!r}: {item} comes within 1 ms of the item "
                            "before it; EAF keeps times to the millisecond")
        previous_end = end
        yield start, end, item.label


def _ms(seconds: float) -> int:
    return int(round(seconds * 1000))


def _slot(ms: int, slots: dict[int, str], order: ET.Element, ids: _Ids) -> str:
    if ms not in slots:
        ids.slots += 1
        slots[ms] = f"ts{ids.slots}"
        ET.SubElement(order, "TIME_SLOT", {"TIME_SLOT_ID": slots[ms], "TIME_VALUE": str(ms)})
    return slots[ms]


def _xml_safe(text: str, tier: str) -> str:
    bad = [c for c in text if ord(c) in _XML_BAD or 0xD800 <= ord(c) <= 0xDFFF]
    if bad:
        raise TierError(f"tier {tier!r}: label {text!r} holds {bad[0]!r}, which XML (and so "
                        "EAF) cannot hold")
    return text


def _linguistic_type(tier: Tier, vocabulary: Vocabulary | None) -> ET.Element:
    attrs = {"GRAPHIC_REFERENCES": "false", "LINGUISTIC_TYPE_ID": type_id(tier),
             "TIME_ALIGNABLE": "true"}
    if vocabulary is not None:
        attrs["CONTROLLED_VOCABULARY_REF"] = vocabulary.id
    return ET.Element("LINGUISTIC_TYPE", attrs)


def _used_vocabularies(tierset: TierSet, vocabularies: Mapping[str, Vocabulary]) \
        -> list[Vocabulary]:
    used: dict[str, Vocabulary] = {}
    for tier in tierset.tiers:
        vocabulary = vocabularies.get(tier.name)
        if vocabulary is not None:
            used.setdefault(vocabulary.id, vocabulary)
    return list(used.values())


def _vocabulary(vocabulary: Vocabulary) -> ET.Element:
    element = ET.Element("CONTROLLED_VOCABULARY", {"CV_ID": vocabulary.id})
    ET.SubElement(element, "DESCRIPTION", {"LANG_REF": LANG}).text = vocabulary.description
    for n, (value, meaning) in enumerate(vocabulary.entries, 1):
        entry = ET.SubElement(element, "CV_ENTRY_ML", {"CVE_ID": f"cveid_{vocabulary.id}_{n}"})
        ET.SubElement(entry, "CVE_VALUE", {"DESCRIPTION": meaning, "LANG_REF": LANG}).text = value
    return element


def save_eaf(tierset: TierSet, path: str | Path, *, media: str | Path | None = None,
             vocabularies: Mapping[str, Vocabulary] | None = None,
             template: bool = False, date: str | None = None) -> None:
    """Write an EAF (or, with ``template=True``, an ELAN template) atomically."""
    text = eaf_text(tierset, media=media, eaf_path=path, vocabularies=vocabularies,
                    template=template, date=date)
    atomic_write_bytes(path, text.encode("utf-8"))


# -- reading -----------------------------------------------------------------------------

@dataclass
class Node:
    """An XML element with the line it starts on (ElementTree does not keep lines)."""

    tag: str
    attrs: dict[str, str]
    line: int
    children: list[Node] = field(default_factory=list)
    text: str = ""

    def all(self, tag: str) -> list[Node]:
        return [c for c in self.children if c.tag == tag]


def parse_xml(data: bytes, source: str) -> Node:
    """The document element of ``data``; TierFormatError with the line if it is not XML.

    Read with defusedxml: an entity declaration (the "billion laughs" bomb, XXE) or an
    external reference is an error naming the file and line, never expanded or fetched.
    """
    import defusedxml.sax
    from defusedxml.common import DefusedXmlException
    from xml.sax import SAXParseException
    from xml.sax.handler import ContentHandler
    from xml.sax.xmlreader import AttributesImpl, Locator

    stack: list[Node] = [Node("", {}, 0)]
    where: list[Locator] = []

    class Builder(ContentHandler):
        def setDocumentLocator(self, locator: Locator) -> None:
            where.append(locator)

        def startElement(self, name: str, attrs: AttributesImpl) -> None:
            node = Node(name, dict(attrs), (where[0].getLineNumber() or 0) if where else 0)
            stack[-1].children.append(node)
            stack.append(node)

        def endElement(self, name: str) -> None:
            stack.pop()

        def characters(self, content: str) -> None:
            stack[-1].text += content

    try:
        defusedxml.sax.parseString(data, Builder(), forbid_dtd=False, forbid_entities=True,
                                   forbid_external=True)
    except SAXParseException as exc:
        raise TierFormatError(source, f"not well-formed XML ({exc.getMessage()}, column "
                              f"{(exc.getColumnNumber() or 0) + 1}); expected an ELAN .eaf file",
                              exc.getLineNumber()) from exc
    except LookupError as exc:  # <?xml encoding="..."?> that Python does not know
        raise TierFormatError(source, f"the XML declares an unknown encoding ({exc}); expected "
                              "an ELAN .eaf file in UTF-8", 1) from exc
    except DefusedXmlException as exc:
        line = where[0].getLineNumber() if where else None
        name = getattr(exc, "name", None) or getattr(exc, "sysid", None) or ""
        raise TierFormatError(source, f"the XML's DOCTYPE declares an entity or refers to an "
                              f"external file ({type(exc).__name__}: {name!r}); that is refused, "
                              "never expanded or fetched (expected an ELAN .eaf file, which "
                              "has neither)", line) from exc
    if not stack[0].children:
        raise TierFormatError(source, "no XML element in the file; expected an ELAN .eaf file")
    return stack[0].children[0]


class _Doc:
    def __init__(self, root: Node, source: str) -> None:
        self.root, self.source = root, source

    def fail(self, node: Node, message: str) -> TierFormatError:
        return TierFormatError(self.source, message, node.line)

    def attr(self, node: Node, name: str) -> str:
        if name not in node.attrs:
            raise self.fail(node, f"<{node.tag}> has no {name} attribute")
        return node.attrs[name]


def parse_eaf(data: bytes, source: str = "<string>") -> TierSet:
    root = parse_xml(data, source)
    doc = _Doc(root, source)
    if root.tag != "ANNOTATION_DOCUMENT":
        raise doc.fail(root, f"the document element is <{root.tag}>; expected "
                       "<ANNOTATION_DOCUMENT> (an ELAN .eaf file)")
    slots = _time_slots(doc)
    points = {doc.attr(t, "LINGUISTIC_TYPE_ID") for t in root.all("LINGUISTIC_TYPE")
              if doc.attr(t, "LINGUISTIC_TYPE_ID").endswith(POINT_SUFFIX)}
    spans: dict[str, tuple[int, int]] = {}
    tiers = [_read_tier(doc, node, slots, spans, points) for node in root.all("TIER")]
    xmin, xmax = _span(doc, slots)
    for tier in tiers:  # times are kept to the ms: a time rounded past the span widens it
        if tier.items:
            first, last = tier.items[0], tier.items[-1]
            xmin = min(xmin, first.start if isinstance(first, Interval) else first.time)
            xmax = max(xmax, last.end if isinstance(last, Interval) else last.time)
    try:
        return TierSet(xmin, xmax, tuple(tiers), name=Path(source).stem)
    except TierError as exc:
        raise TierFormatError(source, str(exc)) from exc


def _time_slots(doc: _Doc) -> dict[str, int | None]:
    orders = doc.root.all("TIME_ORDER")
    if not orders:
        raise doc.fail(doc.root, "<ANNOTATION_DOCUMENT> has no <TIME_ORDER>")
    slots: dict[str, int | None] = {}
    for node in orders[0].all("TIME_SLOT"):
        value = node.attrs.get("TIME_VALUE")
        try:
            ms = None if value is None else whole_number(value, "TIME_VALUE", MAX_MS,
                                                         "of milliseconds")
        except OutOfBounds as exc:
            raise doc.fail(node, str(exc)) from None
        slots[doc.attr(node, "TIME_SLOT_ID")] = ms
    return slots


def _read_tier(doc: _Doc, node: Node, slots: dict[str, int | None],
               spans: dict[str, tuple[int, int]], points: set[str]) -> Tier:
    name = doc.attr(node, "TIER_ID")
    items = [_annotation(doc, a, slots, spans) for a in node.all("ANNOTATION")]
    items.sort(key=lambda item: item[0])
    try:
        if doc.attr(node, "LINGUISTIC_TYPE_REF") in points:
            return PointTier(name, tuple(Point(s / 1000, label) for s, _, label in items))
        return IntervalTier(name, tuple(Interval(s / 1000, e / 1000, label)
                                        for s, e, label in items if label.strip()))
    except TierError as exc:
        raise doc.fail(node, str(exc)) from exc


def _annotation(doc: _Doc, node: Node, slots: dict[str, int | None],
                spans: dict[str, tuple[int, int]]) -> tuple[int, int, str]:
    if len(node.children) != 1:
        raise doc.fail(node, "<ANNOTATION> must hold one <ALIGNABLE_ANNOTATION> or "
                       "<REF_ANNOTATION>")
    inner = node.children[0]
    values = inner.all("ANNOTATION_VALUE")
    label = values[0].text if values else ""
    ident = doc.attr(inner, "ANNOTATION_ID")
    if inner.tag == "ALIGNABLE_ANNOTATION":
        start = _slot_time(doc, inner, "TIME_SLOT_REF1", slots)
        end = _slot_time(doc, inner, "TIME_SLOT_REF2", slots)
    elif inner.tag == "REF_ANNOTATION":
        ref = doc.attr(inner, "ANNOTATION_REF")
        if ref not in spans:
            raise doc.fail(inner, f"ANNOTATION_REF {ref!r} names no earlier annotation")
        start, end = spans[ref]
    else:
        raise doc.fail(inner, f"<{inner.tag}> inside <ANNOTATION>; expected "
                       "<ALIGNABLE_ANNOTATION> or <REF_ANNOTATION>")
    spans[ident] = (start, end)
    return start, end, label


def _slot_time(doc: _Doc, node: Node, name: str, slots: dict[str, int | None]) -> int:
    ref = doc.attr(node, name)
    if ref not in slots:
        raise doc.fail(node, f"{name} {ref!r} names no TIME_SLOT in <TIME_ORDER>")
    value = slots[ref]
    if value is None:
        raise doc.fail(node, f"time slot {ref!r} has no TIME_VALUE; only time-aligned "
                       "annotations can be read")
    return value


def _span(doc: _Doc, slots: dict[str, int | None]) -> tuple[float, float]:
    props = {p.attrs.get("NAME"): p for h in doc.root.all("HEADER") for p in h.all("PROPERTY")}
    times = [t for t in slots.values() if t is not None]
    xmin, xmax = 0.0, max(times, default=0) / 1000
    for name, target in ((XMIN_PROPERTY, "xmin"), (XMAX_PROPERTY, "xmax")):
        if name in props:
            try:
                value = seconds(float(props[name].text), f"property {name}")
            except OutOfBounds as exc:
                raise doc.fail(props[name], str(exc)) from None
            except ValueError:
                raise doc.fail(props[name], f"property {name} = {props[name].text!r} is not "
                               "a number of seconds") from None
            xmin, xmax = (value, xmax) if target == "xmin" else (xmin, value)
    if not xmin < xmax:
        raise doc.fail(doc.root, f"the file spans {xmin}..{xmax} s; it needs a "
                       f"{XMAX_PROPERTY} property or time slots after 0")
    return xmin, xmax


def load_eaf(path: str | Path) -> TierSet:
    source = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise TierFormatError(source, f"cannot read the EAF file ({exc.strerror or exc})") \
            from exc
    return parse_eaf(data, source)
