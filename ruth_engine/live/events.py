"""What a live RUTH says back: one frozen event per happening, one JSON object per line."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

EVENTS = ("queued", "started", "finished", "interrupted", "saved", "error")


@dataclass(frozen=True)
class LiveEvent:
    """``request_id``: the request's number (0 for a line refused before it had one is never
    used: every line gets a number). ``t``: the animation clock (seconds into the
    utterance played or last played). ``wall``: seconds since this RUTH started."""

    request_id: int
    command: str
    event: str  # one of EVENTS
    t: float
    wall: float
    fields: tuple[tuple[str, Any], ...] = ()

    def get(self, name: str) -> Any:
        return dict(self.fields).get(name)

    def to_dict(self) -> dict[str, Any]:
        head: dict[str, Any] = {"id": self.request_id, "command": self.command,
                                "event": self.event, "t": round(self.t, 4),
                                "wall": round(self.wall, 4)}
        head.update(self.fields)
        return head

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), ensure_ascii=False, separators=(", ", ": "))


def event_from_json(line: str) -> LiveEvent:
    """The reverse of :meth:`LiveEvent.to_json` (for clients)."""
    raw = json.loads(line)
    if not isinstance(raw, dict) or raw.get("event") not in EVENTS:
        raise ValueError(f"not a RUTH live event: {line[:80]!r}")
    known = {"id", "command", "event", "t", "wall"}
    return LiveEvent(int(raw["id"]), str(raw["command"]), str(raw["event"]), float(raw["t"]),
                     float(raw.get("wall", 0.0)),
                     tuple((k, v) for k, v in raw.items() if k not in known))
