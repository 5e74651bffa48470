"""BML 1.0 -> RUTH markup, for the part of BML that RUTH can express; the rest is refused.

What is read: one ``speech`` (its words, and a ``sync`` before any of them); ``faceLexeme``
RAISE_BROWS / LOWER_BROWS / RAISE_MOUTH_CORNERS, ``faceFacs`` AU 1, 2, 4, 12, 45, and
``head`` with one of the lexemes of ``ruth_engine.export.bml.JOG_LEXEMES``, each with sync
references of the form ``SPEECH:SYNC[+-offset]`` to that speech. A behaviour is placed on the
words its references point at: across several words it is an underliner, within one word a
baton (which needs a pitch accent: H* is added where the word has none, with a warning).
Word attributes of RUTH's namespace on a ``sync`` (accent, tone, register...) are kept, so
what ``ruth export bml`` wrote comes back. Anything else (gesture, gaze, posture, a
reference to another behaviour or to an absolute time, an unknown lexeme...) is refused,
every such element listed with its line.

XML is parsed by defusedxml (no entity expansion, no external entities).
"""

from __future__ import annotations

import io
import re
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax import SAXException, SAXParseException
from xml.sax.handler import ContentHandler, feature_namespaces
from xml.sax.xmlreader import AttributesNSImpl, InputSource, Locator

import defusedxml.sax

from ruth_engine.export.bml import BML_NS, FACE_BEHAVIOURS, JOG_LEXEMES, RUTH_NS
from ruth_engine.export.errors import ImportRefused
from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.vocab import BATON_MARK

ACTION_CHANNELS = ("brow", "smile", "jog", "blink")
FACS_CODES = {"1": ("brow", "1+2"), "2": ("brow", "1+2"), "4": ("brow", "4"), "12": ("smile", "S"),
              "45": ("blink", "blink")}
LEXEME_CODES = {attrs[0][1]: key for key, (element, attrs) in FACE_BEHAVIOURS.items()
                if element == "faceLexeme"}
HEAD_CODES = {lexeme: code for code, lexeme in JOG_LEXEMES.items()}
# The attributes whose references place a behaviour: where it peaks, else where it runs.
FIRST_SYNCS = ("attackPeak", "strokeStart", "stroke", "ready", "start")
LAST_SYNCS = ("relax", "strokeEnd", "stroke", "end")
REFERENCE = re.compile(r"^\s*([A-Za-z_][\w.-]*?):([A-Za-z_][\w.-]*?)\s*(?:([+-])\s*([0-9.]+))?\s*$")


@dataclass
class Element:
    ns: str
    name: str
    attrs: dict[tuple[str | None, str], str]
    line: int
    column: int  # 1-based, where its start tag begins
    children: list[Element] = field(default_factory=list)
    text: list[tuple[str, str | Element]] = field(default_factory=list)  # ("text", s) / ("sync", e)

    def get(self, name: str) -> str | None:
        return self.attrs.get((None, name))


class _Builder(ContentHandler):
    def __init__(self) -> None:
        super().__init__()
        self.stack: list[Element] = []
        self.root: Element | None = None
        self.locator: Locator | None = None

    def setDocumentLocator(self, locator: Locator) -> None:  # noqa: N802 (SAX's name)
        self.locator = locator

    def startElementNS(self, name: tuple[str | None, str], qname: str | None,  # noqa: N802
                       attrs: AttributesNSImpl) -> None:
        line = (self.locator.getLineNumber() or 0) if self.locator else 0
        column = (self.locator.getColumnNumber() or 0) + 1 if self.locator else 0
        e = Element(name[0] or "", name[1], {k: v for k, v in attrs.items()}, line, column)
        if self.stack:
            self.stack[-1].children.append(e)
            self.stack[-1].text.append(("sync", e))
        else:
            self.root = e
        self.stack.append(e)

    def endElementNS(self, name: tuple[str | None, str], qname: str | None) -> None:  # noqa: N802
        self.stack.pop()

    def characters(self, content: str) -> None:
        if self.stack:
            self.stack[-1].text.append(("text", content))


def parse_bml(data: bytes, source: str) -> Element:
    builder = _Builder()
    parser = defusedxml.sax.make_parser()
    parser.setFeature(feature_namespaces, True)
    parser.setContentHandler(builder)
    try:
        src = InputSource(source)
        src.setByteStream(io.BytesIO(data))
        parser.parse(src)
    except SAXParseException as exc:
        raise ImportRefused(f"{source}: not well-formed XML: {exc}",
                            ((exc.getLineNumber() or 0, (exc.getColumnNumber() or 0) + 1),)) from exc
    except SAXException as exc:
        raise ImportRefused(f"{source}: not well-formed XML: {exc}") from exc
    except ValueError as exc:  # defusedxml's refusals (entities, DTDs) derive from ValueError
        raise ImportRefused(f"{source}: refused: {exc}") from exc
    if builder.root is None:
        raise ImportRefused(f"{source}: no root element")
    return builder.root


@dataclass(frozen=True)
class _Placed:
    channel: str
    code: str
    kind: str  # underliner | baton | blink
    first: int
    last: int
    line: int
    column: int


def import_bml(data: bytes, source: str = "<string>") -> tuple[Markup, list[str]]:
    """The markup of a BML document, and warnings; ImportRefused lists all that is refused."""
    root = parse_bml(data, source)
    refusals: list[tuple[str, Element]] = []
    if root.ns != BML_NS or root.name != "bml":
        raise ImportRefused(f"{source}:{root.line}: <{root.name}>: expected a <bml> element of "
                            f"namespace {BML_NS}", _at(root))
    speeches = [c for c in root.children if c.ns == BML_NS and c.name == "speech"]
    if len(speeches) != 1:
        raise ImportRefused(f"{source}:{root.line}: <bml>: RUTH needs exactly one <speech>, "
                            f"found {len(speeches)}", _at(root))
    speech = speeches[0]
    words, syncs, word_attrs = _speech_words(speech, source, refusals)
    placed: list[_Placed] = []
    for child in root.children:
        if child is speech:
            continue
        result = _place(child, speech.get("id") or "", syncs, len(words), source)
        if isinstance(result, str):
            refusals.append((result, child))
        else:
            placed.append(result)
    if refusals:
        refusals.sort(key=lambda r: (r[1].line, r[1].column))
        raise ImportRefused("\n".join(text for text, _ in refusals),
                            tuple((e.line, e.column) for _, e in refusals))
    return _markup(words, word_attrs, placed, source)


def _at(e: Element) -> tuple[tuple[int, int], ...]:
    return ((e.line, e.column),)


def _speech_words(speech: Element, source: str, refusals: list[tuple[str, Element]]
                  ) -> tuple[list[str], dict[str, int], list[list[tuple[str, str | None]]]]:
    texts = [c for c in speech.children if c.ns == BML_NS and c.name == "text"]
    for c in speech.children:
        if not (c.ns == BML_NS and c.name == "text"):
            refusals.append((f"{source}:{c.line}: <{c.name}> in <speech>: RUTH reads only <text>", c))
    if len(texts) != 1:
        raise ImportRefused(f"{source}:{speech.line}: <speech>: expected one <text>, found {len(texts)}",
                            _at(speech))
    words: list[str] = []
    syncs: dict[str, int] = {}
    attrs: list[list[tuple[str, str | None]]] = []
    pending: list[tuple[str, str | None]] = []
    for kind, item in texts[0].text:
        if isinstance(item, Element):
            if item.ns != BML_NS or item.name != "sync":
                refusals.append((f"{source}:{item.line}: <{item.name}> in <text>: RUTH reads only <sync>",
                                 item))
                continue
            syncs[item.get("id") or ""] = len(words)
            pending += [(k[1], v or None) for k, v in item.attrs.items()
                        if k[0] == RUTH_NS and k[1] not in ACTION_CHANNELS]
        else:
            for token in item.split():
                words.append(token)
                attrs.append(pending)
                pending = []
    if not words:
        raise ImportRefused(f"{source}:{speech.line}: <speech>: its text has no words", _at(speech))
    return words, syncs, attrs


def _place(e: Element, speech_id: str, syncs: dict[str, int], n_words: int,
           source: str) -> _Placed | str:
    where = f"{source}:{e.line}: <{e.name}"
    key = _channel_code(e)
    if e.ns != BML_NS or key is None:
        what = f' lexeme="{e.get("lexeme")}"' if e.get("lexeme") else (f' au="{e.get("au")}"' if e.get("au") else "")
        return (f"{where}{what}>: RUTH cannot express this behaviour (it reads speech, faceLexeme "
                f"{', '.join(LEXEME_CODES)}, faceFacs AU {', '.join(FACS_CODES)}, head "
                f"{', '.join(HEAD_CODES)})")
    indices: dict[str, int] = {}
    for attr in (*FIRST_SYNCS, *LAST_SYNCS):
        ref = e.get(attr)
        if ref is None:
            continue
        m = REFERENCE.match(ref)
        if m is None or m.group(1) != speech_id or m.group(2) not in syncs:
            return (f"{where}> {attr}={ref!r}: RUTH can only tie a behaviour to a sync point of "
                    f"speech {speech_id!r} ({', '.join(syncs)}), with an offset")
        index = syncs[m.group(2)]
        # a point before the next word falls in the previous one; the last sync ends the text
        if m.group(3) == "-" or index == n_words:
            index = max(0, index - 1)
        indices[attr] = min(index, n_words - 1)
    firsts = [indices[a] for a in FIRST_SYNCS if a in indices]
    lasts = [indices[a] for a in LAST_SYNCS if a in indices]
    if not firsts or not lasts:
        return f"{where}>: needs a start and an end tied to the speech's sync points"
    first, last = firsts[0], lasts[0]
    channel, code = key
    span = _ruth_words(e)
    if span is not None:
        first, last = span
    kind = e.attrs.get((RUTH_NS, "kind")) or ("blink" if channel == "blink" else
                                               "baton" if first == last else "underliner")
    return _Placed(channel, code, kind, first, max(first, last), e.line, e.column)


def _ruth_words(e: Element) -> tuple[int, int] | None:
    words = e.attrs.get((RUTH_NS, "words"))
    m = re.fullmatch(r"(\d+)-(\d+)", words or "")
    return (int(m.group(1)), int(m.group(2))) if m else None


def _channel_code(e: Element) -> tuple[str, str] | None:
    code = e.attrs.get((RUTH_NS, "code"))
    if e.name == "faceLexeme" and e.get("lexeme") in LEXEME_CODES:
        channel, base = LEXEME_CODES[e.get("lexeme") or ""]
    elif e.name == "faceFacs" and e.get("au") in FACS_CODES:
        channel, base = FACS_CODES[e.get("au") or ""]
    elif e.name == "head" and e.get("lexeme") in HEAD_CODES:
        channel, base = "jog", HEAD_CODES[e.get("lexeme") or ""]
    else:
        return None
    if channel == "jog" and code is not None and code.removesuffix(BATON_MARK) in JOG_LEXEMES:
        base = code.removesuffix(BATON_MARK)  # the exact code RUTH wrote
    return channel, base


def _markup(words: list[str], attrs: list[list[tuple[str, str | None]]], placed: list[_Placed],
            source: str) -> tuple[Markup, list[str]]:
    warnings: list[str] = []
    extra: list[dict[str, str | None]] = [{} for _ in words]
    unique = {(p.channel, p.code, p.kind, p.first, p.last): p for p in placed}  # AU 1 + AU 2
    for p in sorted(unique.values(), key=lambda p: (p.first, p.last)):
        if p.kind == "underliner" and p.first == p.last:
            raise ImportRefused(f"{source}:{p.line}: a {p.channel} underliner within one word "
                                f"({words[p.first]!r}): RUTH's underliners span words; make it "
                                "a baton (its peak on the word) or widen it", ((p.line, p.column),))
        if p.kind == "blink":
            _put(extra, p.first, "blink", None, p, source)
        elif p.kind == "baton":
            _put(extra, p.first, p.channel, p.code + BATON_MARK, p, source)
            if not any(k == "accent" for k, _ in attrs[p.first]):
                attrs[p.first].append(("accent", "H*"))
                warnings.append(f"{source}:{p.line}: the {p.channel} baton on word "
                                f"{words[p.first]!r} needs a pitch accent: H* added")
        else:
            _put(extra, p.first, p.channel, p.code, p, source)
            _put(extra, p.last, p.channel, None, p, source)
    out = []
    for i, text in enumerate(words):
        pairs = [Attribute(k, v) for k, v in attrs[i]] + [Attribute(k, v) for k, v in extra[i].items()]
        out.append(Word(text, tuple(pairs)))
    return Markup(tuple(out), source), warnings


def _put(extra: list[dict[str, str | None]], i: int, name: str, value: str | None, p: _Placed,
         source: str) -> None:
    if name in extra[i]:
        raise ImportRefused(f"{source}:{p.line}: two {name} behaviours meet on word {i}: RUTH's "
                            f"markup holds one {name} attribute per word", ((p.line, p.column),))
    extra[i][name] = value


def read_bml(path: str | Path) -> tuple[Markup, list[str]]:
    p = Path(path)
    return import_bml(p.read_bytes(), str(p))
