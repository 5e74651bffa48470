"""The controlled vocabularies of RUTH markup, after DeCarlo et al. (2004).

One place for every inventory: ToBI pitch accents and edge tones, pitch-range registers
(Figure 7), brow action units, smiles and head-movement ("jog") codes (Figure 8).
Underliner labels span phrases; the same label ending in ``*`` is a baton on one word.
"""

from __future__ import annotations

from enum import Enum

# ToBI pitch accents that Festival's tobi_rules.scm realises, with their downstepped forms.
ACCENTS: tuple[str, ...] = ("H*", "!H*", "L*", "L+H*", "L+!H*", "L*+H", "L*+!H", "H+!H*")

# Tones that close a phrase: a phrase accent alone ends an intermediate phrase; a phrase
# accent with a boundary tone ends an intonation phrase.
PHRASE_ACCENTS: tuple[str, ...] = ("L-", "H-", "!H-")
BOUNDARY_TONES: tuple[str, ...] = ("L-L%", "L-H%", "H-L%", "!H-L%", "H-H%")
FINAL_TONES: tuple[str, ...] = PHRASE_ACCENTS + BOUNDARY_TONES
# An initial boundary tone opens a phrase; it does not close one.
INITIAL_TONES: tuple[str, ...] = ("%H",)
TONES: tuple[str, ...] = FINAL_TONES + INITIAL_TONES

# Pitch range of a phrase, set on its first word (Figure 7, after Moehler and Mayer).
REGISTERS: dict[str, str] = {
    "H": "primary high register (default)",
    "H-H": "expanded high register",
    "H-L": "compressed high register",
    "L": "primary low register",
    "L-L": "compressed low register",
    "HL": "expanded register including lows and highs",
    "HL-H": "full pitch range",
}
DEFAULT_REGISTER = "H"

BROW_CODES: dict[str, str] = {
    "1+2": "AU 1+2, the neutral brow raise",
    "4": "AU 4, the neutral frown",
}
SMILE_CODES: dict[str, str] = {"S": "smile"}

# Figure 8: head movements, with the paper's rough guesses at their functions.
JOG_CODES: dict[str, str] = {
    "D": "nods downward",
    "U": "nods upward",
    "F": "brings the whole head forward",
    "B": "brings the whole head backward",
    "R": "turns to model's right",
    "L": "turns to model's left",
    "J": "tilts whole head clockwise (around nose)",
    "C": "tilts whole head counterclockwise",
    "DR": "nods downward with some rightward movement",
    "UR": "nods upward with some rightward movement",
    "DL": "nods downward with some leftward movement",
    "UL": "nods upward with some leftward movement",
    "TL": "tilts clockwise with downward nodding",
    "TR": "tilts counterclockwise with downward nodding",
}

BATON_MARK = "*"


class Channel(str, Enum):
    """An independent dimension of facial movement, one markup attribute each."""

    BROW = "brow"
    SMILE = "smile"
    JOG = "jog"
    BLINK = "blink"


class ActionKind(str, Enum):
    UNDERLINER = "underliner"
    BATON = "baton"
    BLINK = "blink"


# Underliner codes per action channel (batons are the same codes with a trailing "*").
ACTION_CODES: dict[Channel, tuple[str, ...]] = {
    Channel.BROW: tuple(BROW_CODES),
    Channel.SMILE: tuple(SMILE_CODES),
    Channel.JOG: tuple(JOG_CODES),
}

# The attributes the paper defines. Any other attribute is carried through untouched.
PROSODY_ATTRIBUTES: tuple[str, ...] = ("accent", "tone", "register")
ACTION_ATTRIBUTES: tuple[str, ...] = tuple(c.value for c in Channel)
KNOWN_ATTRIBUTES: tuple[str, ...] = PROSODY_ATTRIBUTES + ACTION_ATTRIBUTES


def is_baton(label: str) -> bool:
    return label.endswith(BATON_MARK)


def underliner_code(label: str) -> str:
    """The code of a label without its baton mark: ``"D*"`` -> ``"D"``."""
    return label[:-1] if is_baton(label) else label


def accepted_labels(channel: Channel) -> tuple[str, ...]:
    """Every label a channel's attribute accepts, underliners first, then batons."""
    codes = ACTION_CODES.get(channel, ())
    return codes + tuple(c + BATON_MARK for c in codes)
