"""What an EAF holds besides its tiers' annotations, kept to be written back.

ELAN files carry more than tiers: the recordings and videos they link
(``MEDIA_DESCRIPTOR``), who speaks on each tier and who annotated it (``PARTICIPANT``,
``ANNOTATOR``), tier hierarchies (``PARENT_REF`` with a constrained linguistic type),
controlled vocabularies, languages, locales, constraints, external references and header
properties. :class:`ElanInfo` keeps them as read (:func:`read_elan`), riding on the
:class:`~ruth_engine.tiers.model.TierSet` (``TierSet.elan``; not part of its equality),
so that a coding opened from ELAN and saved again as EAF still has them
(ruth_engine/tiers/eaf.py). Elements RUTH does not interpret are kept as their XML text.
"""

from __future__ import annotations

import urllib.parse
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol
from xml.etree import ElementTree as ET

Attrs = tuple[tuple[str, str], ...]

# Top-level elements kept verbatim, in the order EAF 3.0 writes them after LINGUISTIC_TYPE.
KEPT_AFTER_TYPES = ("LOCALE", "LANGUAGE", "CONSTRAINT", "CONTROLLED_VOCABULARY", "LEXICON_REF",
                    "REF_LINK_SET", "EXTERNAL_REF")
TIER_ATTRIBUTES = ("PARTICIPANT", "ANNOTATOR", "DEFAULT_LOCALE", "PARENT_REF", "EXT_REF",
                   "LANG_REF")
SYMBOLIC = ("Symbolic_Association", "Symbolic_Subdivision")


class XmlNode(Protocol):
    """The parsed XML element ruth_engine.tiers.eaf gives (tag, attrs, children, text)."""

    tag: str
    attrs: dict[str, str]
    text: str

    @property
    def children(self) -> Sequence[XmlNode]: ...  # pragma: no cover


@dataclass(frozen=True)
class MediaLink:
    """One MEDIA_DESCRIPTOR, as read."""

    url: str  # MEDIA_URL (absolute, file:// or http)
    mime: str
    relative: str | None = None  # RELATIVE_MEDIA_URL, from the .eaf's folder
    extracted_from: str | None = None
    time_origin: str | None = None

    @property
    def is_video(self) -> bool:
        return self.mime.startswith("video/")

    @property
    def is_audio(self) -> bool:
        return self.mime.startswith("audio/")

    def attrs(self) -> dict[str, str]:
        out = {"MEDIA_URL": self.url, "MIME_TYPE": self.mime}
        for name, value in (("RELATIVE_MEDIA_URL", self.relative),
                            ("TIME_ORIGIN", self.time_origin),
                            ("EXTRACTED_FROM", self.extracted_from)):
            if value is not None:
                out[name] = value
        return out

    def path(self, eaf_path: str | Path | None) -> Path | None:
        """The linked file on this machine: the relative URL from the .eaf's folder if that
        file exists, else the absolute file:// URL (None for remote media)."""
        if self.relative and eaf_path is not None:
            candidate = Path(eaf_path).resolve().parent / urllib.parse.unquote(self.relative)
            if candidate.exists():
                return candidate.resolve()
        parsed = urllib.parse.urlparse(self.url)
        if parsed.scheme == "file":
            from urllib.request import url2pathname  # (0.1 s of imports: only here)

            return Path(url2pathname(parsed.path))
        if parsed.scheme == "" and self.url:
            return Path(self.url)
        return None


@dataclass(frozen=True)
class TierInfo:
    """A tier's attributes besides its id, and its linguistic type, as read."""

    type_id: str
    attrs: Attrs = ()  # TIER_ATTRIBUTES present on the tier

    def get(self, name: str) -> str | None:
        return dict(self.attrs).get(name)


@dataclass(frozen=True)
class ElanInfo:
    author: str = ""
    media: tuple[MediaLink, ...] = ()
    linked_files: tuple[str, ...] = ()  # LINKED_FILE_DESCRIPTOR elements, as XML
    properties: Attrs = ()  # HEADER PROPERTYs other than RUTH's
    tiers: tuple[tuple[str, TierInfo], ...] = ()  # by tier name
    types: tuple[tuple[str, Attrs], ...] = ()  # LINGUISTIC_TYPE attributes by id
    kept: tuple[str, ...] = field(default=())  # KEPT_AFTER_TYPES elements, as XML, in order
    source: str = ""  # the .eaf it was read from (relative media URLs start there)

    def tier(self, name: str) -> TierInfo | None:
        return dict(self.tiers).get(name)

    def type_attrs(self, type_id: str) -> dict[str, str] | None:
        found = dict(self.types).get(type_id)
        return dict(found) if found is not None else None

    def kept_elements(self, tag: str) -> list[ET.Element]:
        elements = [ET.fromstring(text) for text in self.kept]
        return [e for e in elements if e.tag == tag]


@dataclass(frozen=True)
class LinkedMedia:
    """The recording and the footage an EAF links, as files on this machine."""

    audio: Path | None
    video: Path | None


def linked_media(elan: ElanInfo | None, eaf_path: str | Path | None = None) -> LinkedMedia:
    """The first audio and the first video an EAF links (``TierSet.elan``) that exist on
    this machine (relative URLs from ``eaf_path``, by default the file it was read from);
    a video without audio: its sound track is the recording (audio None)."""
    audio = video = None
    if elan is None:
        return LinkedMedia(None, None)
    for link in elan.media:
        path = link.path(eaf_path if eaf_path is not None else elan.source or None)
        if path is None or not path.exists():
            continue
        if path is None:
            continue
        if link.is_video and video is None:
            video = path
        elif not link.is_video and audio is None:
            audio = path
    return LinkedMedia(audio, video)


# -- reading -----------------------------------------------------------------------------

RUTH_PROPERTIES = ("ruth:xmin", "ruth:xmax", "lastUsedAnnotationId")


def read_elan(root: XmlNode, source: str = "") -> ElanInfo:
    """What the document element of an EAF (read from ``source``) holds besides
    annotations."""
    def kids(node: XmlNode, tag: str) -> list[XmlNode]:
        return [c for c in node.children if c.tag == tag]

    media: list[MediaLink] = []
    linked: list[str] = []
    properties: list[tuple[str, str]] = []
    for header in kids(root, "HEADER"):
        for m in kids(header, "MEDIA_DESCRIPTOR"):
            a = m.attrs
            media.append(MediaLink(a.get("MEDIA_URL", ""), a.get("MIME_TYPE", ""),
                                   a.get("RELATIVE_MEDIA_URL"), a.get("EXTRACTED_FROM"),
                                   a.get("TIME_ORIGIN")))
        linked += [xml_text(n) for n in kids(header, "LINKED_FILE_DESCRIPTOR")]
        properties += [(p.attrs.get("NAME", ""), p.text) for p in kids(header, "PROPERTY")
                       if p.attrs.get("NAME") not in RUTH_PROPERTIES]
    tiers = tuple((t.attrs.get("TIER_ID", ""), TierInfo(
        t.attrs.get("LINGUISTIC_TYPE_REF", ""),
        tuple((n, t.attrs[n]) for n in TIER_ATTRIBUTES if n in t.attrs)))
        for t in kids(root, "TIER"))
    types = tuple((t.attrs.get("LINGUISTIC_TYPE_ID", ""), tuple(sorted(t.attrs.items())))
                  for t in kids(root, "LINGUISTIC_TYPE"))
    kept = tuple(xml_text(c) for c in root.children if c.tag in KEPT_AFTER_TYPES)
    return ElanInfo(root.attrs.get("AUTHOR", ""), tuple(media), tuple(linked),
                    tuple(properties), tiers, types, kept, source)


def to_element(node: XmlNode) -> ET.Element:
    element = ET.Element(node.tag, dict(node.attrs))
    element.text = node.text if node.text.strip() else None
    for child in node.children:
        element.append(to_element(child))
    return element


def xml_text(node: XmlNode) -> str:
    return ET.tostring(to_element(node), "unicode")


def is_symbolic(type_attrs: dict[str, str] | None) -> bool:
    return type_attrs is not None and type_attrs.get("CONSTRAINTS") in SYMBOLIC
