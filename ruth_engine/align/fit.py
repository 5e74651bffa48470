"""Does the transcript fit the recording? pocketsphinx never refuses a wrong transcript.

The check is relative. The same acoustic model decodes the same audio twice: once forced
through the transcript, once through a free phone loop with no transcript (:mod:`.loop`).
Both are scored in the same units, frame by frame; where the transcript is right the two
score about the same (a voice, accent or microphone the model fits badly lowers both), and
where a word is wrong the transcript scores far below the loop on that word's frames.

Per word: its score per frame, the loop's score per frame over the same frames, and the
difference (negative: the transcript explains those frames worse than the loop does).
A transcript is refused when, against the loop,

- the whole recording scores worse than ``utterance`` per frame, or
- a word of ``word_min_frames`` frames or more scores worse than ``word`` per frame, or
- a word's frames together score worse than ``word_total`` (a word of
  ``spread_min_phones`` phones or more without its worst phone, where one phone of the
  loop, the same phone, covers most of its frames: one phone of a right word can fit the
  model far worse than the loop's same phone there, where the word's context picks a
  triphone whose states the voice does not match, as slt's 'uw' of "school" after 'k'
  against the loop's 'uw' after 'b'; a phone stretched over a word left out is not the
  loop's phone there), or
- a word is squeezed into the fewest frames its phones allow (one 10 ms frame per HMM
  state: "the" in 60 ms) and scores worse than ``squeezed_word`` per frame: a transcript
  that says more than was spoken (an inserted or changed function word) squeezes a word
  so; no word of a right transcript was, in the calibration;
- a grammar that allows small edits of the transcript anywhere (a word left out, a
  function word added or replaced by another of its class) takes an edit (:mod:`.edits`):
  at a probability of ``edit_heard_penalty`` per edit where the phone loop heard a phone of
  the word the edit brings in, else at ``edit_penalty``: the check for short function
  words, which the loop's scores cannot judge;

the limits were calibrated on real and synthetic speech, right and wrong transcripts
(docs/alignment.md, ``benchmarks/align_fit.py``). Weaker evidence, which refused right
transcripts of real speakers and caught few wrong ones, is a *doubt*
(:attr:`FitReport.doubts`): the transcript is aligned, and the word marked as perhaps not
fitting (a word past ``doubt_word_total`` but within ``word_total``, and so on for each
``doubt_*`` limit; an edit bringing in a word held past ``edit_longest_word_s``). A
transcript's own hesitations (:data:`.edits.HESITATIONS`) are judged by no word limit.
Where the loop could not be decoded at all, absolute limits (``fallback_*``, scores against
the best senone of each frame) stand in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

from ruth_engine.align.edits import HESITATIONS
from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.sphinx import FRAME_S, PAD_S, SphinxAlignment, SphinxWord


@dataclass(frozen=True)
class FitThresholds:
    utterance: float = -5.0  # least score per frame over the recording, against the loop
    word: float = -65.0  # least score per frame of a word, against the loop
    word_total: float = -600.0  # least score of a word's frames together, against the loop
    word_min_frames: int = 3  # shorter words are too few frames to judge per frame
    # A word of this many phones or more is judged on its frames together without its worst
    # phone where the loop heard that phone there too (one triphone the voice does not match
    # cannot refuse a right word).
    spread_min_phones: int = 3
    squeezed_word: float = -30.0  # least score per frame of a word at its fewest frames
    longest_phone_s: float = 3.5  # no spoken phone lasts longer
    fallback_utterance: float = -18.0  # absolute, where no loop could be decoded
    fallback_word: float = -60.0
    # The probability of one edit in the grammar of :mod:`.edits` (None: no such check),
    # and the milder one at which an edit stands where the phone loop heard it (None: none).
    edit_penalty: float | None = 1e-25
    edit_heard_penalty: float | None = 1e-12
    # The probability of a hesitation anywhere in that grammar, no edit (None: none).
    filler_penalty: float | None = 1e-8
    # A transcript's hesitations ("uh", "um") are judged by none of the word limits and may
    # last any time: a hesitation is as long and as unlike a word as the speaker makes it.
    judge_hesitations: bool = False
    # Doubts: a recording or word past these limits (but within those above) is aligned all
    # the same and marked as perhaps not fitting (a warning, and the word's ``fit`` in the
    # schedule): the evidence that refused right transcripts of real speakers and caught few
    # wrong ones (docs/alignment.md, the MFA set): the recording 3-5 worse per frame, a word
    # 55-65 worse per frame or 500-600 in all, a phone held 1-3.5 s, an edit bringing in a
    # word held longer than a function word is said.
    doubt_utterance: float = -3.0
    doubt_word: float = -55.0
    doubt_word_total: float = -500.0
    doubt_longest_phone_s: float = 1.0
    edit_longest_word_s: float = 0.6  # an edit bringing in a word held longer is a doubt


DEFAULT_FIT = FitThresholds()


@dataclass(frozen=True)
class WordFit:
    index: int  # into the words aligned
    word: str
    start: float
    end: float
    frames: int
    # The transcript's score per frame over the word's frames; Praat's check
    # (:mod:`.sounding`): the word's loudest 10 ms, dB above the recording's noise floor.
    score: float
    loop: float | None  # the phone loop's score per frame over the same frames (Praat: None)
    problem: str | None  # why the word does not fit; None where it does
    doubt: str | None = None  # why it may not fit (aligned all the same); None where none

    @property
    def relative(self) -> float | None:
        return None if self.loop is None else self.score - self.loop


@dataclass(frozen=True)
class FitReport:
    score: float  # the transcript's score per frame over the recording
    loop: float | None  # the loop's; None where no loop was decoded
    words: tuple[WordFit, ...]
    recording_problems: tuple[str, ...]  # reasons to refuse that are not one word's
    labels: tuple[str, ...] = ()  # "word 3 'the' at 0.63-0.72 s", one per word
    recording_doubts: tuple[str, ...] = ()  # reasons to doubt that are not one word's
    # WordFit.index counts the markup's words (Praat's aligner), not the words spoken
    # (pocketsphinx's: "500" is two, "five hundred").
    by_markup_word: bool = False

    @property
    def problems(self) -> tuple[str, ...]:
        """Every reason to refuse: the recording's, then each word's."""
        return self.recording_problems + tuple(
            f"{label} {w.problem}" for label, w in zip(self.labels, self.words)
            if w.problem is not None)

    @property
    def doubts(self) -> tuple[str, ...]:
        """Every reason to doubt (not to refuse): the recording's, then each word's."""
        return self.recording_doubts + tuple(
            f"{label} {w.doubt}" for label, w in zip(self.labels, self.words)
            if w.doubt is not None)

    @property
    def fits(self) -> bool:
        return not self.problems

    @property
    def doubtful(self) -> tuple[WordFit, ...]:
        return tuple(w for w in self.words if w.doubt is not None and w.problem is None)

    @property
    def misfits(self) -> tuple[WordFit, ...]:
        return tuple(w for w in self.words if w.problem is not None)


def assess_fit(alignment: SphinxAlignment, loop: SphinxAlignment | None,
               words: Sequence[str], limits: FitThresholds = DEFAULT_FIT) -> FitReport:
    """Score every word against the loop and name each that does not fit."""
    scores = alignment.frame_scores
    looped = loop.frame_scores if loop is not None else ()
    n = min(len(scores), len(looped)) if loop is not None else len(scores)
    total = sum(scores[:n]) / n if n else alignment.score_per_frame
    loop_total = sum(looped[:n]) / max(n, 1) if loop is not None else None
    problems: list[str] = []
    doubts: list[str] = []
    if loop_total is not None and total - loop_total < max(limits.utterance,
                                                           limits.doubt_utterance):
        refused = total - loop_total < limits.utterance
        limit = limits.utterance if refused else limits.doubt_utterance
        (problems if refused else doubts).append(
            f"the recording scores {total:.1f} per frame with the transcript, "
            f"{loop_total:.1f} with the free phone loop: {loop_total - total:.1f} worse (a "
            f"transcript that fits is at most {-limit:.0f} worse)")
    elif loop_total is None and total < limits.fallback_utterance:
        problems.append(f"the recording scores {total:.1f} per frame "
                        f"(no phone loop could be decoded; a transcript that fits scores "
                        f"above {limits.fallback_utterance:.0f})")
    fits = []
    labels = []
    for word in alignment.words:
        a, b = word.first_frame, word.first_frame + word.frames
        own = sum(scores[a:b]) / max(word.frames, 1)
        other = sum(looped[a:b]) / max(word.frames, 1) if loop is not None else None
        worst = _worst_phone(alignment, loop, word.index, limits) if loop is not None else None
        hesitation = words[word.index] in HESITATIONS and not limits.judge_hesitations
        problem = _joined(_outside_problem(word),
                          None if hesitation else _word_problem(word, own, other, limits, worst))
        doubt = (None if hesitation or problem is not None else
                 _word_problem(word, own, other, _doubting(limits), worst))
        labels.append(f"word {word.index + 1} {words[word.index]!r} at "
                      f"{word.start:.2f}-{word.end:.2f} s")
        fits.append(WordFit(word.index, words[word.index], word.start, word.end, word.frames,
                            round(own, 2), None if other is None else round(other, 2), problem,
                            doubt))
    for phone in alignment.phones:
        held = phone.end - phone.start
        if (phone.word is None or held <= limits.doubt_longest_phone_s
                or (words[phone.word] in HESITATIONS and not limits.judge_hesitations)):
            continue
        limit = max(limits.longest_phone_s, limits.doubt_longest_phone_s)
        (problems if held > limit else doubts).append(
            f"phone {phone.phone!r} of {words[phone.word]!r} would last {held:.2f} s (at most "
            f"{limit if held > limit else limits.doubt_longest_phone_s:.1f} s is plausible)")
    return FitReport(round(total, 2), None if loop_total is None else round(loop_total, 2),
                     tuple(fits), tuple(problems), tuple(labels), tuple(doubts))


def _outside_problem(word: SphinxWord) -> str | None:
    """Why a word that pocketsphinx put mostly in the padding around the recording
    (:data:`.sphinx.PAD_S` of silence at each end) does not fit: it was said before the
    recording started or after it ended (a recording cut mid-speech), whatever its score
    (the phone loop hears the padding as silence, so the word's score says little)."""
    if 2 * word.outside_frames <= word.frames:
        return None
    before = word.first_frame < round(PAD_S / FRAME_S)
    edge = "before the recording's start" if before else "after the recording's end"
    said = "before the recording began" if before else "after the recording ended"
    return (f"lies outside the recording: the aligner put {word.outside_frames * FRAME_S:.2f} s "
            f"of its {word.frames * FRAME_S:.2f} s in the {PAD_S:.1f} s of silence it adds "
            f"{edge}, so it seems to have been said {said} (a recording cut mid-speech?); "
            f"kept at the recording's edge, as short as its phones allow")


def _joined(*reasons: str | None) -> str | None:
    kept = [r for r in reasons if r is not None]
    return "; ".join(kept) if kept else None


def _doubting(limits: FitThresholds) -> FitThresholds:
    """The limits past which a word is doubted (not refused): ``doubt_word`` per frame and
    ``doubt_word_total`` in all, every other limit as for a refusal."""
    return replace(limits, word=max(limits.word, limits.doubt_word),
                   word_total=max(limits.word_total, limits.doubt_word_total))


def _worst_phone(alignment: SphinxAlignment, loop: SphinxAlignment, index: int,
                 limits: FitThresholds) -> tuple[str, float] | None:
    """The word's phone that fits worst against the loop over its own frames, and how much
    worse in all (negative), where one phone of the loop, the same phone, covers most of
    those frames (the phone is right; its context's triphone fits the voice badly); None
    where the loop heard another there, or several (a phone stretched over a word left out:
    slt's 'l' of "letters" over the "old" that the transcript lacks, 40 frames that the loop
    heard as 'l' 'l' 'v' 'l'), or for a word of fewer than ``spread_min_phones`` phones (or
    phones without frames): then the word is judged whole."""
    phones = [p for p in alignment.phones if p.word == index and p.frames > 0]
    if len(phones) < max(limits.spread_min_phones, 1):
        return None
    scores, looped = alignment.frame_scores, loop.frame_scores
    deficit, worst = min(((sum(scores[p.first_frame:p.first_frame + p.frames])
                           - sum(looped[p.first_frame:p.first_frame + p.frames])), k)
                         for k, p in enumerate(phones))
    phone = phones[worst]
    a, b = phone.first_frame, phone.first_frame + phone.frames
    heard = max((min(b, q.first_frame + q.frames) - max(a, q.first_frame)
                 for q in loop.phones if q.word is not None and q.phone == phone.phone),
                default=0)
    return (phone.phone, deficit) if deficit < 0 and 2 * heard > phone.frames else None


def _word_problem(word: SphinxWord, own: float, loop: float | None,
                  limits: FitThresholds, worst: tuple[str, float] | None = None) -> str | None:
    frames = word.frames
    if loop is None:
        if frames >= limits.word_min_frames and own < limits.fallback_word:
            return f"scores {own:.1f} per frame (limit {limits.fallback_word:.0f})"
        return None
    worse = loop - own
    if frames >= limits.word_min_frames and own - loop < limits.word:
        return (f"scores {own:.1f} per frame, the free phone loop {loop:.1f} over the same "
                f"{frames * FRAME_S:.2f} s: {worse:.1f} worse (limit {-limits.word:.0f})")
    total = (own - loop) * frames
    if worst is None and total < limits.word_total:
        return (f"scores {own:.1f} per frame, the free phone loop {loop:.1f} over the same "
                f"{frames * FRAME_S:.2f} s: {worse * frames:.0f} worse in all "
                f"(limit {-limits.word_total:.0f})")
    if worst is not None and total - worst[1] < limits.word_total:
        return (f"scores {own:.1f} per frame, the free phone loop {loop:.1f} over the same "
                f"{frames * FRAME_S:.2f} s: {worse * frames:.0f} worse in all, "
                f"{worst[1] - total:.0f} without its worst phone {worst[0]!r}, which the loop "
                f"heard there too (limit {-limits.word_total:.0f})")
    if 0 < frames <= word.min_frames and own - loop < limits.squeezed_word:
        return (f"is squeezed into {frames * FRAME_S:.2f} s, the least its phones can last "
                f"(one 10 ms frame per HMM state), and scores {own:.1f} per frame, the free "
                f"phone loop {loop:.1f} over the same frames: {worse:.1f} worse (limit "
                f"{-limits.squeezed_word:.0f} for a word squeezed so)")
    return None


def with_edits(report: FitReport, edits: Sequence[tuple[int, str]],
               doubts: Sequence[tuple[int, str]] = ()) -> FitReport:
    """``report`` with each edit (word index, why) of :mod:`.edits` named on its word as a
    problem, and each of ``doubts`` as a doubt."""
    if not edits and not doubts:
        return report
    words = list(report.words)
    for index, why in edits:
        for k, w in enumerate(words):
            if w.index == index:
                problem = why if w.problem is None else f"{w.problem}; {why}"
                words[k] = replace(w, problem=problem)
    for index, why in doubts:
        for k, w in enumerate(words):
            if w.index == index:
                words[k] = replace(w, doubt=why if w.doubt is None else f"{w.doubt}; {why}")
    return replace(report, words=tuple(words))


def check_fit(report: FitReport, source: str, rate_hz: int | None = None) -> None:
    """Raise AlignmentError, with the numbers, if the transcript does not fit; a recording
    sampled at ``rate_hz`` below the model's 16 kHz is named as the likely cause."""
    if report.problems:
        doubts = report.doubts
        raise AlignmentError(f"{source}: the transcript does not fit the recording: "
                             + "; ".join(report.problems)
                             + (f"; and doubted (evidence too weak alone to refuse on): "
                                + "; ".join(doubts) if doubts else "")
                             + (narrow_band_note(rate_hz) if rate_hz is not None else "")
                             + " (--force aligns anyway and marks the words)")


NARROW_BAND_HZ = 16000  # pocketsphinx's en-us model: 16 kHz speech, filters up to 6.8 kHz


def narrow_band_note(rate_hz: int) -> str:
    """Why a right transcript of telephone speech may be refused (docs/alignment.md: 28 of
    40 of Asterisk's 8 kHz prompts; the same 28 recordings that all pass at their own rate
    refuse 16 once cut to 8 kHz; the boundaries of praatio's three, cut so, stay within
    10 ms median). The check is not loosened for it: its limits were never calibrated on
    narrow-band speech."""
    if rate_hz >= NARROW_BAND_HZ:
        return ""
    return (f". The recording is sampled at {rate_hz} Hz: it has no sound above "
            f"{rate_hz // 2} Hz, where the acoustic model (16 kHz speech) expects some, and "
            f"the fit check refuses most right transcripts of such (telephone) speech, "
            f"while its boundaries hold up (docs/alignment.md)")
