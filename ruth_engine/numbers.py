"""Whole numbers as English words, so that digits in a transcript can be spoken."""

from __future__ import annotations

_ONES = ("zero one two three four five six seven eight nine ten eleven twelve thirteen "
         "fourteen fifteen sixteen seventeen eighteen nineteen").split()
_TENS = "_ _ twenty thirty forty fifty sixty seventy eighty ninety".split()
_SCALES = ((10**12, "trillion"), (10**9, "billion"), (10**6, "million"), (1000, "thousand"))


def number_words(n: int) -> list[str]:
    """``500`` -> ``["five", "hundred"]``; numbers of 10**15 and over are read digit by digit."""
    if n < 0:
        raise ValueError(f"negative number: {n}")
    if n >= 10**15:
        return [_ONES[int(d)] for d in str(n)]
    if n == 0:
        return ["zero"]
    return _below_quadrillion(n)


def _below_quadrillion(n: int) -> list[str]:
    words: list[str] = []
    for scale, name in _SCALES:
        if n >= scale:
            words += _below_thousand(n // scale) + [name]
            n %= scale
    return words + (_below_thousand(n) if n else [])


def _below_thousand(n: int) -> list[str]:
    words: list[str] = []
    if n >= 100:
        words += [_ONES[n // 100], "hundred"]
        n %= 100
    if n >= 20:
        words.append(_TENS[n // 10])
        n %= 10
        if n:
            words.append(_ONES[n])
    elif n:
        words.append(_ONES[n])
    return words


def spell_number(digits: str) -> list[str]:
    """English words for a digit string such as "500", "1,250", "3.14" or "007"."""
    whole, _, fraction = digits.replace(",", "").partition(".")
    words = _spell_integer(whole) if whole else ["zero"]
    if fraction:
        words += ["point"] + [_ONES[int(d)] for d in fraction]
    return words


def _spell_integer(digits: str) -> list[str]:
    # Leading zeros (codes like "007") are read digit by digit.
    # So are numbers of 16 digits and more (without int(): Python refuses 4301 digits).
    if len(digits) > 1 and digits[0] == "0" or len(digits) > 15:
        return [_ONES[int(d)] for d in digits]
    return number_words(int(digits))
