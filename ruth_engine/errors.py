"""Domain errors. Every error the engine raises derives from :class:`RuthError`
and carries the facts needed to act on it; exit codes exist only in the CLI."""

from __future__ import annotations

from dataclasses import dataclass


class RuthError(Exception):
    """Base class of every error the engine raises on purpose."""


@dataclass(frozen=True)
class Problem:
    """One problem found in an input file, located by line and column (both 1-based)."""

    source: str  # file name, or "<string>" for text not read from a file
    line: int
    column: int
    token: str  # the offending token as written ("" at end of input)
    message: str  # what is wrong, in words
    expected: tuple[str, ...] = ()  # what would have been accepted there

    def __str__(self) -> str:
        # line 0: not known (markup made from tiers); the file is named alone then
        where = f"{self.source}:{self.line}:{self.column}" if self.line else self.source
        text = f"{where}: {self.message}"
        if self.token:
            text += f" (found {self.token!r})"
        if self.expected:
            text += "; expected " + _one_of(self.expected)
        return text


def _one_of(values: tuple[str, ...]) -> str:
    if len(values) == 1:
        return values[0]
    return "one of " + ", ".join(values)


class MarkupError(RuthError):
    """RUTH markup that cannot be read or breaks the paper's rules. Holds every problem."""

    def __init__(self, problems: list[Problem] | tuple[Problem, ...]) -> None:
        self.problems: tuple[Problem, ...] = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class FestivalError(RuthError):
    """Festival is missing, failed, hung or died. The message says which and what to do."""


class ScheduleError(RuthError):
    """A schedule file that cannot be read, or a timed utterance a schedule cannot come from."""


class RulesError(RuthError):
    """A timing-rules file that cannot be read or holds values out of range."""


class CorpusError(RuthError):
    """A corpus folder that is missing or holds nothing to do (``ruth batch``)."""
