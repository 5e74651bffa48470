"""The Qt-free document: request ids, stale replies, the cursor and the face."""

from __future__ import annotations

import pytest

from ruth_engine.face.params import FaceParams
from workbench.document import Document, Loaded, Reply
from workbench.sources import synthesis_job
from workbench_fakes import FakeSynthesiser, figure6_markup


@pytest.fixture(scope="module")
def loaded() -> Loaded:
    return synthesis_job(figure6_markup(), FakeSynthesiser())()


def record(doc: Document) -> list[str]:
    seen: list[str] = []
    doc.loaded_changed.connect(lambda _: seen.append("loaded"))
    doc.busy_changed.connect(lambda b: seen.append(f"busy={b}"))
    doc.status_changed.connect(lambda s: seen.append(f"status:{s}"))
    return seen


def test_the_reply_to_the_latest_request_is_shown(loaded: Loaded) -> None:
    doc = Document()
    seen = record(doc)
    rid = doc.new_request()
    assert doc.accept(Reply(rid, loaded))
    assert doc.loaded is loaded and not doc.busy
    assert seen[0] == "busy=True" and seen[-1] == "busy=False" and "loaded" in seen


def test_a_stale_reply_is_dropped_before_the_newer_one(loaded: Loaded) -> None:
    doc = Document()
    old, new = doc.new_request(), doc.new_request()
    assert not doc.accept(Reply(old, loaded))
    assert doc.loaded is None and doc.busy
    assert doc.accept(Reply(new, loaded))


def test_a_stale_reply_after_the_newer_one_never_replaces_it(loaded: Loaded) -> None:
    doc = Document()
    old, new = doc.new_request(), doc.new_request()
    newer = Loaded(loaded.schedule, loaded.samples[:100], loaded.sample_rate_hz, loaded.pitch)
    doc.accept(Reply(new, newer))
    assert not doc.accept(Reply(old, loaded))
    assert doc.loaded is newer


def test_a_failure_keeps_the_previous_result_and_says_why(loaded: Loaded) -> None:
    doc = Document()
    doc.accept(Reply(doc.new_request(), loaded))
    seen = record(doc)
    doc.accept(Reply(doc.new_request(), error="MarkupError: line 3: no such accent"))
    assert doc.loaded is loaded
    assert "status:MarkupError: line 3: no such accent" in seen


def test_cursor_and_selection_stay_inside_the_speech(loaded: Loaded) -> None:
    doc = Document()
    doc.accept(Reply(doc.new_request(), loaded))
    doc.set_cursor(99.0)
    assert doc.cursor == pytest.approx(loaded.duration)
    doc.set_selection((3.0, -1.0))
    assert doc.selection == (0.0, 3.0)
    doc.set_selection((1.0, 1.0))
    assert doc.selection is None


def test_the_face_is_neutral_before_anything_is_loaded_and_raised_at_the_brow_peak(
        loaded: Loaded) -> None:
    doc = Document()
    assert doc.face_at(1.9) == FaceParams()
    doc.accept(Reply(doc.new_request(), loaded))
    brow = next(a for a in loaded.schedule.actions if a.channel == "brow")
    peak = doc.face_at((brow.peak_start + brow.peak_end) / 2)
    rest = doc.face_at(brow.start - 0.05)
    assert peak.brow_inner > 0.5 and rest.brow_inner == pytest.approx(0.0, abs=1e-6)
