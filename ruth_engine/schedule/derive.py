"""Timed utterance + markup -> animation schedule, by the paper's rules (Figure 5).

Underliners span complete phrases: whatever word an underliner opens and closes on, it
covers the phrases holding those words, peaks from the start of their first accented
syllable to the end of their last, ramps up from the first phrase's start and falls off
to the last phrase's end. Batons peak on the stressed (accented) vowel of their word. A
blink closes just at the end of the accented vowel of a word marked ``(blink)``.
"""

from __future__ import annotations

from ruth_engine.errors import ScheduleError
from ruth_engine.markup.model import Markup
from ruth_engine.markup.spans import underliner_spans
from ruth_engine.markup.validate import phrase_spans
from ruth_engine.schedule.model import Action, Phone, Phrase, Schedule, Syllable, Tone, Word
from ruth_engine.schedule.rules import BatonRule, Rules, UnderlinerRule, default_rules
from ruth_engine.schedule.visemes import visemes_for
from ruth_engine.timed import TimedSyllable, TimedUtterance
from ruth_engine.vocab import DEFAULT_REGISTER, ACTION_CODES, Channel, is_baton


def derive_schedule(markup: Markup, utterance: TimedUtterance, audio: str,
                    rules: Rules | None = None, voice: str | None = None) -> Schedule:
    """The schedule of an utterance whose words are the markup's words, in order."""
    if len(markup.words) != len(utterance.words):
        raise ScheduleError(f"the markup has {len(markup.words)} words but the timed "
                            f"utterance {len(utterance.words)}")
    rules = rules or default_rules()
    phones = tuple(Phone(p.phone, p.start, p.end, p.word) for p in utterance.phones)
    phrases = _phrases(markup, utterance)
    return Schedule(
        audio=audio,
        duration=utterance.duration,
        words=tuple(
            Word(w.text, t.start, t.end, tuple((a.name, a.value) for a in w.attributes))
            for w, t in zip(markup.words, utterance.words)
        ),
        syllables=tuple(Syllable(s.word, s.start, s.end, s.stress, s.accent, s.vowel_mid)
                        for s in utterance.syllables),
        phones=phones,
        tones=tuple(Tone(e.label, e.time, utterance.syllables[e.syllable].word)
                    for e in utterance.events),
        phrases=phrases,
        visemes=visemes_for(phones),
        actions=_actions(markup, utterance, phrases, rules),
        voice=voice,
    )


def _phrases(markup: Markup, utterance: TimedUtterance) -> tuple[Phrase, ...]:
    words = utterance.words
    return tuple(
        Phrase(words[a].start, words[b].end, a, b,
               markup.words[a].value("register") or DEFAULT_REGISTER)
        for a, b in phrase_spans(markup)
    )


def _actions(markup: Markup, utterance: TimedUtterance, phrases: tuple[Phrase, ...],
             rules: Rules) -> tuple[Action, ...]:
    actions: list[Action] = []
    for channel in ACTION_CODES:
        actions += _underliners(markup, utterance, phrases, channel,
                                rules.underliners[channel.value])
        actions += _batons(markup, utterance, channel, rules.batons[channel.value])
    actions += _blinks(markup, utterance, rules)
    return tuple(sorted(actions, key=lambda a: (a.start, a.channel)))


def _underliners(markup: Markup, utterance: TimedUtterance, phrases: tuple[Phrase, ...],
                 channel: Channel, rule: UnderlinerRule) -> list[Action]:
    return [_underliner(utterance, phrases, channel, span.label, span.first_word,
                        span.last_word, rule)
            for span in underliner_spans(markup, channel)]


def _underliner(utterance: TimedUtterance, phrases: tuple[Phrase, ...], channel: Channel,
                label: str, first: int, last: int, rule: UnderlinerRule) -> Action:
    span = [p for p in phrases if p.last_word >= first and p.first_word <= last]
    words = range(span[0].first_word, span[-1].last_word + 1)
    accented = [utterance.syllables[i] for w in words
                if (i := utterance.accented_syllable(w)) is not None]
    if not accented:  # validated markup has an accent in every phrase; recordings may not
        accented = [utterance.syllables[i] for w in words
                    if (i := utterance.stressed_syllable(w)) is not None]
    peak_start, peak_end = accented[0].start, accented[-1].end
    start = min(span[0].start - rule.lead, peak_start - rule.min_attack)
    end = max(span[-1].end + rule.lag, peak_end + rule.min_decay)
    return _clamped(channel.value, label, "underliner", start, peak_start, peak_end, end,
                    rule.intensity, words[0], words[-1], rule.shape, utterance.duration)


def _batons(markup: Markup, utterance: TimedUtterance, channel: Channel,
            rule: BatonRule) -> list[Action]:
    actions = []
    for index, word in enumerate(markup.words):
        label = word.value(channel.value)
        if label is None or not is_baton(label):
            continue
        syllable = _peak_syllable(utterance, index)
        if rule.peak == "vowel":
            peak_start, peak_end = syllable.vowel_start, syllable.vowel_end
        else:
            peak_start = peak_end = syllable.vowel_mid
        actions.append(_clamped(channel.value, label, "baton", peak_start - rule.attack,
                                peak_start, peak_end, peak_end + rule.decay, rule.intensity,
                                index, index, rule.shape, utterance.duration))
    return actions


def _blinks(markup: Markup, utterance: TimedUtterance, rules: Rules) -> list[Action]:
    rule = rules.blink
    actions = []
    for index, word in enumerate(markup.words):
        if word.has(Channel.BLINK.value):
            closed_at = _peak_syllable(utterance, index).vowel_end
            actions.append(_clamped("blink", "blink", "blink", closed_at - rule.close, closed_at,
                                    closed_at + rule.closed, closed_at + rule.closed + rule.open,
                                    rule.intensity, index, index, rule.shape,
                                    utterance.duration))
    return actions


def _peak_syllable(utterance: TimedUtterance, word: int) -> TimedSyllable:
    index = utterance.stressed_syllable(word)
    if index is None:
        raise ScheduleError(f"word {word} ({utterance.words[word].text!r}) has no syllables")
    return utterance.syllables[index]


def _clamped(channel: str, label: str, kind: str, start: float, peak_start: float,
             peak_end: float, end: float, intensity: float, first_word: int, last_word: int,
             shape: str, duration: float) -> Action:
    """An action kept inside the audio, its four times in order."""
    peak_start = min(max(peak_start, 0.0), duration)
    peak_end = min(max(peak_end, peak_start), duration)
    start = min(max(_t(start), 0.0), peak_start)
    end = max(min(_t(end), duration), peak_end)
    return Action(channel, label, kind, start, peak_start, peak_end, end, intensity,
                  first_word, last_word, shape)


def _t(seconds: float) -> float:
    """Derived times to the microsecond: sums such as ``start - lead`` carry float noise."""
    return round(seconds, 6)
