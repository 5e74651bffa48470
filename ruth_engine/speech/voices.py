"""The Festival voices RUTH speaks with (Debian 12 packages)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ruth_engine.errors import RuthError
from ruth_engine.speech.scheme import scheme_number, scheme_string

FESTIVAL_VOICES = Path("/usr/share/festival/voices")


@dataclass(frozen=True)
class Voice:
    name: str  # as given to `ruth synth --voice`
    description: str
    debian_package: str
    directory: str  # under /usr/share/festival/voices
    follows_f0: bool  # False: Festival ignores F0 targets; RUTH imposes them with Praat
    # The pitch range tobi_rules scales by register (Default_Topline, Default_Start_Baseline).
    topline_hz: float
    baseline_hz: float

    @property
    def installed(self) -> bool:
        return (FESTIVAL_VOICES / self.directory).is_dir()

    def scheme_arguments(self) -> str:
        """The voice's arguments to the RUTH layer: name, topline and baseline."""
        return (f"{scheme_string(self.name)} {scheme_number(self.topline_hz)} "
                f"{scheme_number(self.baseline_hz)}")

    def selection_call(self) -> str:
        """Scheme that loads the voice ahead of a request (it prints nothing)."""
        return f"(ruth_use_voice {self.scheme_arguments()})"


VOICES: dict[str, Voice] = {
    v.name: v
    for v in (
        Voice("kal", "American English male, LPC diphone, 16 kHz", "festvox-kallpc16k",
              "english/kal_diphone", True, 146.0, 61.0),
        Voice("ked", "American English male, LPC diphone, 16 kHz", "festvox-kdlpc16k",
              "english/ked_diphone", True, 146.0, 61.0),
        # slt's own speech lies around 150-250 Hz: a female range for the imposed targets.
        Voice("slt", "American English female, HTS statistical, 32 kHz; pitch imposed by Praat",
              "festvox-us-slt-hts", "us/cmu_us_slt_arctic_hts", False, 270.0, 120.0),
    )
}
DEFAULT_VOICE = "kal"


class UnknownVoice(RuthError):
    pass


def get_voice(name: str) -> Voice:
    try:
        return VOICES[name]
    except KeyError:
        raise UnknownVoice(f"unknown voice {name!r}; expected one of {', '.join(VOICES)}") from None
