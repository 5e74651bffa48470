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
from typing import NamedTuple
from pathlib import Path
from xml.etree import ElementTree as ET

from ruth_engine.bounds import MAX_TIME_S, OutOfBounds, seconds, whole_number
from ruth_engine.fileio import atomic_write_bytes
from ruth_engine.tiers.elan import KEPT_AFTER_TYPES, ElanInfo, is_symbolic, read_elan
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
             date: str | None = None, template: bool = False,
             video: str | Path | None = None) -> str:
    """The tier set as an EAF document; ``template`` leaves out every annotation (.etf).

    ``media`` is the recording and ``video`` the footage (absolute MEDIA_URL and, with
    ``eaf_path``, a relative one); ``vocabularies`` maps tier names to the controlled
    vocabulary of that tier. What an EAF read held besides annotations (``tierset.elan``:
    other media, participants, annotators, parent tiers and their types, vocabularies,
    languages, locales, properties) is written back.
    """
    vocabularies = vocabularies or {}
    for tier in tierset.tiers:  # a name is an attribute value: XML's limits hold for it too
        bad = [c for c in tier.name if ord(c) in _XML_BAD or 0xD800 <= ord(c) <= 0xDFFF]
        if bad:
            raise TierError(f"tier name {tier.name[:40]!r} holds {bad[0]!r}, which XML (and "
                            "so EAF) cannot hold")
    elan = tierset.elan or ElanInfo()
    root = ET.Element("ANNOTATION_DOCUMENT", {
        "AUTHOR": elan.author, "DATE": date or _now(), "FORMAT": "3.0", "VERSION": "3.0",
        "xmlns:xsi": XSI, "xsi:noNamespaceSchemaLocation": SCHEMA_URL})
    header = ET.SubElement(root, "HEADER", {"MEDIA_FILE": "", "TIME_UNITS": "milliseconds"})
    for attrs in _media_links(media, video, elan, eaf_path):
        ET.SubElement(header, "MEDIA_DESCRIPTOR", attrs)
    header.extend(ET.fromstring(text) for text in elan.linked_files)
    order = ET.SubElement(root, "TIME_ORDER")
    ids = _Ids()
    plan = _TierPlan(tierset, elan, vocabularies)
    tier_elements = plan.write(order, ids, template)
    props = dict(elan.properties)
    props["lastUsedAnnotationId"] = str(ids.annotations)
    if not template:  # a template is for recordings of any length
        props |= {XMIN_PROPERTY: repr(float(tierset.xmin)),
                  XMAX_PROPERTY: repr(float(tierset.xmax))}
    for name, value in props.items():
        ET.SubElement(header, "PROPERTY", {"NAME": name}).text = value
    order[:] = sorted(order, key=lambda slot: int(slot.attrib["TIME_VALUE"]))
    root.extend(tier_elements)
    root.extend(plan.types())
    ours = plan.our_vocabularies()
    for tag in KEPT_AFTER_TYPES:
        kept = elan.kept_elements(tag)
        if tag == "LANGUAGE" and ours and not any(e.get("LANG_ID") == LANG for e in kept):
            kept.append(ET.Element("LANGUAGE", {
                "LANG_DEF": "http://cdb.iso.org/lg/CDB-00130975-001", "LANG_ID": LANG,
                "LANG_LABEL": "undetermined (und)"}))
        if tag == "CONTROLLED_VOCABULARY":
            names = {e.get("CV_ID") for e in kept}
            kept += [_vocabulary(v) for v in ours if v.id not in names]
        root.extend(kept)
    ET.indent(root, "    ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, "unicode") + "\n"


def _media_links(media: str | Path | None, video: str | Path | None, elan: ElanInfo,
                 eaf_path: str | Path | None) -> list[dict[str, str]]:
    """The recording and the footage given, then the media the EAF read linked (other
    files), their relative URLs made again from where this EAF is written."""
    out = [_media(Path(m), eaf_path) for m in (media, video) if m is not None]
    given = {a["MEDIA_URL"] for a in out}
    for link in elan.media:
        attrs = link.attrs()
        if attrs["MEDIA_URL"] in given:
            continue
        path = link.path(elan.source or None)
        if path is not None and path.exists():  # found: linked again from where this is
            attrs["MEDIA_URL"] = path.resolve().as_uri()
            if eaf_path is not None:
                attrs["RELATIVE_MEDIA_URL"] = _relative(path, eaf_path)
        if attrs["MEDIA_URL"] not in given:
            out.append(attrs)
    return out


class _TierPlan:
    """How each tier is written: its attributes and linguistic type as read (an EAF's own),
    or RUTH's (a type of its own, named after it); symbolic tiers as REF_ANNOTATIONs of
    their parent's annotations, where they still fit them."""

    def __init__(self, tierset: TierSet, elan: ElanInfo,
                 vocabularies: Mapping[str, Vocabulary]) -> None:
        self.tierset, self.elan, self.vocabularies = tierset, elan, vocabularies
        names = set(tierset.names)
        self.kept: dict[str, tuple[str, dict[str, str], dict[str, str]]] = {}
        for tier in tierset.tiers:
            info = elan.tier(tier.name)
            type_attrs = elan.type_attrs(info.type_id) if info is not None else None
            if info is None or type_attrs is None or \
                    info.type_id.endswith(POINT_SUFFIX) != isinstance(tier, PointTier):
                continue
            attrs = dict(info.attrs)
            parent = attrs.get("PARENT_REF")
            if parent is not None and parent not in names:
                attrs.pop("PARENT_REF")
                if type_attrs.get("CONSTRAINTS"):
                    continue  # a constrained type needs its parent: RUTH's own type instead
            if is_symbolic(type_attrs) and "PARENT_REF" not in attrs:
                continue
            self.kept[tier.name] = (info.type_id, type_attrs, attrs)
        self.parents: dict[str, dict[tuple[int, int], str]] = {}  # tier -> span -> id
        self.read_types = {name for name, _ in elan.types}

    def type_ref(self, tier: Tier) -> str:
        """The tier's type as read, else its own (``ruth-`` before a name a type read has)."""
        if tier.name in self.kept:
            return self.kept[tier.name][0]
        own = type_id(tier)
        return "ruth-" + own if own in self.read_types else own

    def write(self, order: ET.Element, ids: _Ids, template: bool) -> list[ET.Element]:
        elements: dict[str, ET.Element] = {}
        symbolic = [t for t in self.tierset.tiers if t.name in self.kept
                    and is_symbolic(self.kept[t.name][1])]
        for tier in self.tierset.tiers:
            if tier not in symbolic:
                elements[tier.name] = self._aligned(tier, order, ids, template)
        for tier in symbolic:  # after every possible parent
            element = None if template else self._symbolic(tier, ids)
            if element is None and not template:
                del self.kept[tier.name]  # does not fit its parent any more: RUTH's own type
                element = self._aligned(tier, order, ids, template)
            elements[tier.name] = element if element is not None else self._element(tier)
        return [elements[t.name] for t in self.tierset.tiers]

    def _element(self, tier: Tier) -> ET.Element:
        attrs = {"LINGUISTIC_TYPE_REF": self.type_ref(tier), "TIER_ID": tier.name}
        if tier.name in self.kept:
            attrs |= self.kept[tier.name][2]
        return ET.Element("TIER", attrs)

    def _aligned(self, tier: Tier, order: ET.Element, ids: _Ids,
                 template: bool) -> ET.Element:
        element = self._element(tier)
        if template:
            return element
        slots: dict[int, str] = {}
        spans = self.parents.setdefault(tier.name, {})
        for start, end, label in _spans(tier):
            annotation = ET.SubElement(element, "ANNOTATION")
            ids.annotations += 1
            ident = f"a{ids.annotations}"
            spans.setdefault((start, end), ident)
            aligned = ET.SubElement(annotation, "ALIGNABLE_ANNOTATION", {
                "ANNOTATION_ID": ident,
                "TIME_SLOT_REF1": _slot(start, slots, order, ids),
                "TIME_SLOT_REF2": _slot(end, slots, order, ids)})
            ET.SubElement(aligned, "ANNOTATION_VALUE").text = _xml_safe(label, tier.name)
        return element

    def _symbolic(self, tier: Tier, ids: _Ids) -> ET.Element | None:
        """REF_ANNOTATIONs on the parent's annotations: one each (association), or in
        order within one (subdivision); None if an item fits no parent annotation."""
        _, type_attrs, attrs = self.kept[tier.name]
        parent = self.parents.get(attrs["PARENT_REF"])
        if parent is None or not isinstance(tier, IntervalTier):
            return None
        subdivision = type_attrs.get("CONSTRAINTS") == "Symbolic_Subdivision"
        placed: list[tuple[str, Interval]] = []
        for item in tier.items:
            start, end = item.start * 1000, item.end * 1000
            host = next((i for (a, b), i in parent.items()
                         if (a - 0.5 <= start and end <= b + 0.5 if subdivision
                             else (a, b) == (_ms(item.start), _ms(item.end)))), None)
            if host is None:
                return None
            placed.append((host, item))
        element = self._element(tier)
        previous: dict[str, str] = {}
        for host, item in placed:
            ids.annotations += 1
            ident = f"a{ids.annotations}"
            ref = {"ANNOTATION_ID": ident, "ANNOTATION_REF": host}
            if subdivision and host in previous:
                ref["PREVIOUS_ANNOTATION"] = previous[host]
            previous[host] = ident
            inner = ET.SubElement(ET.SubElement(element, "ANNOTATION"), "REF_ANNOTATION", ref)
            ET.SubElement(inner, "ANNOTATION_VALUE").text = _xml_safe(item.label, tier.name)
        return element

    def types(self) -> list[ET.Element]:
        """One LINGUISTIC_TYPE per type the tiers use, in their order."""
        out: dict[str, ET.Element] = {}
        for tier in self.tierset.tiers:
            ref = self.type_ref(tier)
            if ref in out:
                continue
            if tier.name in self.kept:
                out[ref] = ET.Element("LINGUISTIC_TYPE", self.kept[tier.name][1])
            else:
                out[ref] = _linguistic_type(tier, self.vocabularies.get(tier.name))
                out[ref].set("LINGUISTIC_TYPE_ID", ref)
        return list(out.values())

    def our_vocabularies(self) -> list[Vocabulary]:
        used: dict[str, Vocabulary] = {}
        for tier in self.tierset.tiers:
            vocabulary = self.vocabularies.get(tier.name)
            if vocabulary is not None and tier.name not in self.kept:
                used.setdefault(vocabulary.id, vocabulary)
        return list(used.values())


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
        attrs["RELATIVE_MEDIA_URL"] = _relative(media, eaf_path)
    return attrs


def _relative(media: Path, eaf_path: str | Path) -> str:
    folder = Path(eaf_path).resolve().parent
    relative = os.path.relpath(media.resolve(), folder).replace(os.sep, "/")
    return relative if relative.startswith(".") else "./" + relative


INTERVAL_SUFFIX = "-intervals"  # an interval tier whose own name ends in POINT_SUFFIX


def type_id(tier: Tier) -> str:
    """The tier's linguistic type: a point tier's ends in POINT_SUFFIX, which is how it is
    read back; an interval tier's is its name, or, where that name itself ends in
    POINT_SUFFIX ("gesture-points"), its name and INTERVAL_SUFFIX, so that it is not read
    back as points (found by the round-trip property test)."""
    if isinstance(tier, PointTier):
        return tier.name + POINT_SUFFIX
    return tier.name + (INTERVAL_SUFFIX if tier.name.endswith(POINT_SUFFIX) else "")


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


def _vocabulary(vocabulary: Vocabulary) -> ET.Element:
    element = ET.Element("CONTROLLED_VOCABULARY", {"CV_ID": vocabulary.id})
    ET.SubElement(element, "DESCRIPTION", {"LANG_REF": LANG}).text = vocabulary.description
    for n, (value, meaning) in enumerate(vocabulary.entries, 1):
        entry = ET.SubElement(element, "CV_ENTRY_ML", {"CVE_ID": f"cveid_{vocabulary.id}_{n}"})
        ET.SubElement(entry, "CVE_VALUE", {"DESCRIPTION": meaning, "LANG_REF": LANG}).text = value
    return element


def save_eaf(tierset: TierSet, path: str | Path, *, media: str | Path | None = None,
             vocabularies: Mapping[str, Vocabulary] | None = None,
             template: bool = False, date: str | None = None,
             video: str | Path | None = None) -> None:
    """Write an EAF (or, with ``template=True``, an ELAN template) atomically, linking the
    recording ``media`` and the footage ``video``."""
    text = eaf_text(tierset, media=media, eaf_path=path, vocabularies=vocabularies,
                    template=template, date=date, video=video)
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
    spans: dict[str, tuple[float, float]] = {}
    tiers = [_read_tier(doc, node, slots, spans, points) for node in root.all("TIER")]
    xmin, xmax = _span(doc, slots)
    for tier in tiers:  # times are kept to the ms: a time rounded past the span widens it
        if tier.items:
            first, last = tier.items[0], tier.items[-1]
            xmin = min(xmin, first.start if isinstance(first, Interval) else first.time)
            xmax = max(xmax, last.end if isinstance(last, Interval) else last.time)
    try:
        return TierSet(xmin, xmax, tuple(tiers), name=Path(source).stem, elan=read_elan(root, source))
    except TierError as exc:
        raise TierFormatError(source, str(exc)) from exc


def _time_slots(doc: _Doc) -> dict[str, float | None]:
    """Slot id -> milliseconds. An unaligned slot (no TIME_VALUE, as ELAN leaves inside a
    time subdivision) between aligned ones gets the time ELAN shows for it: spread evenly
    between the aligned slots around it, in TIME_ORDER's order."""
    orders = doc.root.all("TIME_ORDER")
    if not orders:
        raise doc.fail(doc.root, "<ANNOTATION_DOCUMENT> has no <TIME_ORDER>")
    slots: dict[str, float | None] = {}
    for node in orders[0].all("TIME_SLOT"):
        value = node.attrs.get("TIME_VALUE")
        try:
            ms = None if value is None else whole_number(value, "TIME_VALUE", MAX_MS,
                                                         "of milliseconds")
        except OutOfBounds as exc:
            raise doc.fail(node, str(exc)) from None
        slots[doc.attr(node, "TIME_SLOT_ID")] = ms
    ids = list(slots)
    known = [k for k, i in enumerate(ids) if slots[i] is not None]
    for a, b in zip(known, known[1:]):
        low, high = slots[ids[a]], slots[ids[b]]
        assert low is not None and high is not None
        for k in range(a + 1, b):
            slots[ids[k]] = low + (high - low) * (k - a) / (b - a)
    return slots


def _read_tier(doc: _Doc, node: Node, slots: dict[str, float | None],
               spans: dict[str, tuple[float, float]], points: set[str]) -> Tier:
    name = doc.attr(node, "TIER_ID")
    items = _subdivided([_annotation(doc, a, slots, spans) for a in node.all("ANNOTATION")])
    items.sort(key=lambda item: item[0])
    try:
        if doc.attr(node, "LINGUISTIC_TYPE_REF") in points:
            return PointTier(name, tuple(Point(s / 1000, label) for s, _, label in items))
        return IntervalTier(name, tuple(Interval(s / 1000, e / 1000, label)
                                        for s, e, label in items if label.strip()))
    except TierError as exc:
        raise doc.fail(node, str(exc)) from exc


class _Read(NamedTuple):
    start: float  # ms
    end: float
    label: str
    ident: str
    ref: str | None  # a REF_ANNOTATION's parent annotation
    previous: str | None  # its PREVIOUS_ANNOTATION


def _subdivided(items: list[_Read]) -> list[tuple[float, float, str]]:
    """REF_ANNOTATIONs of one parent annotation (a symbolic subdivision) share its span as
    ELAN shows them: in equal parts, in their PREVIOUS_ANNOTATION order."""
    by_ref: dict[str, list[_Read]] = {}
    for item in items:
        if item.ref is not None:
            by_ref.setdefault(item.ref, []).append(item)
    out: list[tuple[float, float, str]] = []
    for item in items:
        group = by_ref.get(item.ref, []) if item.ref is not None else []
        if len(group) < 2:
            out.append((item.start, item.end, item.label))
        elif item is group[0]:
            ordered = _chain(group)
            step = (item.end - item.start) / len(ordered)
            out += [(item.start + k * step,
                     item.end if k == len(ordered) - 1 else item.start + (k + 1) * step,
                     g.label) for k, g in enumerate(ordered)]
    return out


def _chain(group: list[_Read]) -> list[_Read]:
    """Annotations in PREVIOUS_ANNOTATION order (document order where that is broken)."""
    after = {g.previous: g for g in group if g.previous is not None}
    heads = [g for g in group if g.previous is None]
    if len(heads) != 1:
        return group
    ordered = [heads[0]]
    while len(ordered) < len(group):
        following = after.get(ordered[-1].ident)
        if following is None or following in ordered:
            return group
        ordered.append(following)
    return ordered


def _annotation(doc: _Doc, node: Node, slots: dict[str, float | None],
                spans: dict[str, tuple[float, float]]) -> _Read:
    if len(node.children) != 1:
        raise doc.fail(node, "<ANNOTATION> must hold one <ALIGNABLE_ANNOTATION> or "
                       "<REF_ANNOTATION>")
    inner = node.children[0]
    values = inner.all("ANNOTATION_VALUE")
    label = values[0].text if values else ""
    ident = doc.attr(inner, "ANNOTATION_ID")
    ref = previous = None
    if inner.tag == "ALIGNABLE_ANNOTATION":
        start = _slot_time(doc, inner, "TIME_SLOT_REF1", slots)
        end = _slot_time(doc, inner, "TIME_SLOT_REF2", slots)
    elif inner.tag == "REF_ANNOTATION":
        ref = doc.attr(inner, "ANNOTATION_REF")
        previous = inner.attrs.get("PREVIOUS_ANNOTATION")
        if ref not in spans:
            raise doc.fail(inner, f"ANNOTATION_REF {ref!r} names no earlier annotation")
        start, end = spans[ref]
    else:
        raise doc.fail(inner, f"<{inner.tag}> inside <ANNOTATION>; expected "
                       "<ALIGNABLE_ANNOTATION> or <REF_ANNOTATION>")
    spans[ident] = (start, end)
    return _Read(start, end, label, ident, ref, previous)


def _slot_time(doc: _Doc, node: Node, name: str, slots: dict[str, float | None]) -> float:
    ref = doc.attr(node, name)
    if ref not in slots:
        raise doc.fail(node, f"{name} {ref!r} names no TIME_SLOT in <TIME_ORDER>")
    value = slots[ref]
    if value is None:
        raise doc.fail(node, f"time slot {ref!r} has no TIME_VALUE; only time-aligned "
                       "annotations can be read")
    return value


def _span(doc: _Doc, slots: dict[str, float | None]) -> tuple[float, float]:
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
