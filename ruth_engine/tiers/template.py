"""Corpus templates: tier sets with controlled vocabularies, one TOML file each
(corpora_templates/, described in docs/templates.md), and new annotations made from them.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ruth_engine.tiers.errors import TierError, TierFormatError
from ruth_engine.tiers.model import Interval, IntervalTier, PointTier, Tier, TierSet
from ruth_engine.tiers.vocabulary import Vocabulary

# corpora_templates/ of the source tree, shipped in the package as ruth_engine/data/templates
# (a link in the source tree, real files in a wheel).
TEMPLATE_DIR = Path(str(resources.files("ruth_engine").joinpath("data", "templates")))
KINDS = ("interval", "point")
SPREADS = ("even", "one")
TEMPLATE_DATE = "2004-01-01T00:00:00+00:00"  # fixed, so generated .etf files are stable
_WORD_EDGE = re.compile(r"^[^\w']+|[^\w']+$")


@dataclass(frozen=True)
class TierSpec:
    name: str
    kind: str  # interval | point
    description: str
    vocabulary: Vocabulary | None


@dataclass(frozen=True)
class Template:
    name: str
    description: str
    tiers: tuple[TierSpec, ...]
    # The corpus's language (an eSpeak name, as ``ruth align --languages`` lists it) and
    # aligner ("sphinx" or "praat"); None: English, pocketsphinx.
    language: str | None = None
    aligner: str | None = None

    def vocabularies(self) -> dict[str, Vocabulary]:
        """Tier name -> its controlled vocabulary, for the tiers that have one."""
        return {t.name: t.vocabulary for t in self.tiers if t.vocabulary is not None}

    def empty(self, xmin: float, xmax: float) -> TierSet:
        tiers: list[Tier] = [IntervalTier(t.name) if t.kind == "interval" else PointTier(t.name)
                             for t in self.tiers]
        return TierSet(xmin, xmax, tuple(tiers), name=self.name)

    def praat_names(self) -> tuple[str, str]:
        """The two fields of Praat's "To TextGrid...": all tier names, and the point tiers."""
        return (" ".join(t.name for t in self.tiers),
                " ".join(t.name for t in self.tiers if t.kind == "point"))


def available_templates() -> list[str]:
    return sorted(p.stem for p in TEMPLATE_DIR.glob("*.toml"))


def find_template(name: str) -> Path:
    """A template by name (in corpora_templates/) or by the path of its TOML file."""
    path = Path(name)
    if path.suffix == ".toml" or path.exists():
        return path
    candidate = TEMPLATE_DIR / f"{name}.toml"
    if not candidate.exists():
        raise TierFormatError(name, "no such template; expected one of "
                              + (", ".join(available_templates()) or "(none found)")
                              + f" (in {TEMPLATE_DIR}) or the path of a .toml file")
    return candidate


def load_template(name: str) -> Template:
    path = find_template(name)
    source = str(path)
    try:
        data = tomllib.loads(path.read_text("utf-8"))
    except OSError as exc:
        raise TierFormatError(source, f"cannot read the template ({exc.strerror or exc})") \
            from exc
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        line = _toml_line(str(exc))
        raise TierFormatError(source, f"not valid TOML: {exc}", line) from exc
    return _template(data, source)


def _toml_line(message: str) -> int | None:
    found = re.search(r"line (\d+)", message)
    return int(found.group(1)) if found else None


def _template(data: dict[str, Any], source: str) -> Template:
    vocabularies = {key: _vocabulary(key, raw, source)
                    for key, raw in _table(data.get("vocabularies", {}), "vocabularies",
                                           source).items()}
    raw_tiers = data.get("tiers")
    if not isinstance(raw_tiers, list) or not raw_tiers:
        raise TierFormatError(source, "expected [[tiers]] tables, one per tier")
    tiers = tuple(_tier(n, raw, vocabularies, source) for n, raw in enumerate(raw_tiers, 1))
    names = [t.name for t in tiers]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise TierFormatError(source, f"tier names must be unique; given twice: {twice}")
    language, aligner = _alignment(data, source)
    return Template(str(data.get("name", Path(source).stem)), str(data.get("description", "")),
                    tiers, language, aligner)


ALIGNERS = ("sphinx", "praat")


def _alignment(data: dict[str, Any], source: str) -> tuple[str | None, str | None]:
    """The template's ``language`` (resolved to eSpeak's name) and ``aligner``."""
    language, aligner = data.get("language"), data.get("aligner")
    if language is not None:
        from ruth_engine.align.errors import AlignmentError
        from ruth_engine.align.languages import resolve

        if not isinstance(language, str):
            raise TierFormatError(source, f"language = {language!r}: expected a language "
                                  "name in quotes, as `ruth align --languages` lists it",
                                  _key_line(source, "language"))
        try:
            language = resolve(language)
        except AlignmentError as exc:
            raise TierFormatError(source, f"language = {language!r}: {exc}",
                                  _key_line(source, "language")) from exc
    if aligner is not None and aligner not in ALIGNERS:
        raise TierFormatError(source, f"aligner = {aligner!r}: expected \"sphinx\" "
                              "(pocketsphinx, English) or \"praat\" (Praat's eSpeak aligner)",
                              _key_line(source, "aligner"))
    if aligner == "sphinx" and language is not None and not language.startswith("English"):
        raise TierFormatError(source, f"aligner = \"sphinx\" aligns English only, not "
                              f"{language}: use \"praat\"", _key_line(source, "aligner"))
    return language, aligner


def _key_line(source: str, key: str) -> int | None:
    """The line of a top-level ``key = ...`` in the template file, if it can be read."""
    try:
        lines = Path(source).read_text("utf-8").splitlines()
    except (OSError, UnicodeDecodeError):
        return None
    found = [n for n, line in enumerate(lines, 1) if re.match(rf"\s*{key}\s*=", line)]
    return found[0] if found else None


def _table(value: Any, what: str, source: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise TierFormatError(source, f"{what} must be a table")
    return value


def _tier(n: int, raw: Any, vocabularies: dict[str, Vocabulary], source: str) -> TierSpec:
    where = f"tier {n}"
    raw = _table(raw, where, source)
    name, kind = raw.get("name"), raw.get("type")
    if not isinstance(name, str) or not name.strip():
        raise TierFormatError(source, f"{where} needs a name = \"...\"")
    if kind not in KINDS:
        raise TierFormatError(source, f"tier {name!r} has type = {kind!r}; expected "
                              "\"interval\" or \"point\"")
    key = raw.get("vocabulary")
    if key is not None and key not in vocabularies:
        raise TierFormatError(source, f"tier {name!r} names vocabulary {key!r}, which is not "
                              "defined; expected one of " + (", ".join(vocabularies) or "none"))
    return TierSpec(name, kind, str(raw.get("description", "")),
                    None if key is None else vocabularies[key])


def _vocabulary(key: str, raw: Any, source: str) -> Vocabulary:
    raw = _table(raw, f"vocabulary {key!r}", source)
    entries = raw.get("entries")
    if not isinstance(entries, list) or not entries or not all(
            isinstance(e, list) and len(e) == 2 and all(isinstance(x, str) for x in e)
            for e in entries):
        raise TierFormatError(source, f"vocabulary {key!r}: expected entries = "
                              '[["value", "what it means"], ...]')
    values = [e[0] for e in entries]
    if len(set(values)) != len(values):
        raise TierFormatError(source, f"vocabulary {key!r} lists a value twice")
    return Vocabulary(key, str(raw.get("description", "")),
                      tuple((value, meaning) for value, meaning in entries))


# -- a new annotation ------------------------------------------------------------------

def transcript_words(text: str) -> list[str]:
    """The words of a transcript: split at spaces, punctuation at their edges removed."""
    words = [_WORD_EDGE.sub("", token) for token in text.split()]
    return [w for w in words if w]


def speech_extent(samples: npt.NDArray[np.float64], rate_hz: int) -> tuple[float, float]:
    """Start and end of the speech: the first and last 10 ms frame within 30 dB of the
    loudest; the whole file when it is silent."""
    frame = max(1, rate_hz // 100)
    n = len(samples) // frame
    if n == 0:
        return 0.0, len(samples) / rate_hz
    rms = np.sqrt(np.mean(samples[:n * frame].reshape(n, frame) ** 2, axis=1))  # (n,)
    if rms.max() <= 0:
        return 0.0, len(samples) / rate_hz
    loud = np.flatnonzero(rms >= rms.max() * 10 ** (-30 / 20))  # (n_loud,)
    return float(loud[0] * frame / rate_hz), float((loud[-1] + 1) * frame / rate_hz)


def words_tier(words: list[str], start: float, end: float, spread: str) -> IntervalTier:
    """The words over start..end: one interval holding them all, or equal shares."""
    if spread not in SPREADS:
        raise TierError(f"spread {spread!r}: expected one of {', '.join(SPREADS)}")
    if not words:
        return IntervalTier("words")
    if spread == "one":
        return IntervalTier("words", (Interval(start, end, " ".join(words)),))
    step = (end - start) / len(words)
    edges = [start + i * step for i in range(len(words))] + [end]
    return IntervalTier("words", tuple(Interval(edges[i], edges[i + 1], w)
                                       for i, w in enumerate(words)))


def new_annotation(template: Template, duration: float, text: str | None = None,
                   spread: str = "even",
                   samples: npt.NDArray[np.float64] | None = None, rate_hz: int = 0) -> TierSet:
    """Empty tiers of ``template`` over 0..duration, the words tier filled from ``text``
    over the speech (found in ``samples`` when given, else the whole recording)."""
    tierset = template.empty(0.0, duration)
    if not text:
        return tierset
    if tierset.interval_tier("words") is None:
        raise TierError(f"template {template.name!r} has no 'words' interval tier for --text")
    start, end = (speech_extent(samples, rate_hz) if samples is not None and rate_hz
                  else (0.0, duration))
    return tierset.with_tier(words_tier(transcript_words(text), start, min(end, duration),
                                        spread))
