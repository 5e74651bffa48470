"""A time source the test moves by hand (``fake.t += 0.2``), for the animation clock."""

from __future__ import annotations


class FakeTime:
    def __init__(self, start: float = 0.0) -> None:
        self.t = start

    def __call__(self) -> float:
        return self.t
