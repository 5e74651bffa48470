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


def test_by_rule_an_edit_of_the_tiers_before_its_speech_keeps_the_face(loaded: Loaded) -> None:
    from workbench.edits import Relabel

    doc = Document()
    doc.set_markup(figure6_markup())
    doc.accept(Reply(doc.new_request(), loaded))
    brow = doc.tiers.interval_tier("brow")
    index = next(i for i, item in enumerate(brow.items) if item.label == "1+2")
    before = doc.face_at(1.9)
    assert doc.edit(Relabel("brow", index, "4"))
    assert doc.face_at(1.9) is before  # the speech's schedule, not evaluated again
    doc.set_animate("coded")  # as coded, the tiers drive the face: the frown is there
    assert doc.face_at(1.9).frown > 0.5 and doc.face_at(1.9) is not before


def test_the_cursor_placed_for_the_next_speech_is_there_when_the_views_hear_of_it(
        loaded: Loaded) -> None:
    doc = Document()
    heard: list[float] = []
    doc.loaded_changed.connect(lambda _: heard.append(doc.cursor))
    doc.place_when_loaded(99.0)  # (clamped to the speech)
    doc.accept(Reply(doc.new_request(), loaded))
    assert heard == [loaded.duration] and doc.cursor == loaded.duration
    doc.accept(Reply(doc.new_request(), loaded))  # once: the next speech keeps the cursor
    doc.set_cursor(1.0)
    doc.accept(Reply(doc.new_request(), loaded))
    assert doc.cursor == 1.0


def test_by_rule_the_new_speechs_face_at_the_cursor_is_told_before_the_tiers(
        loaded: Loaded) -> None:
    doc = Document()
    doc.set_markup(figure6_markup())
    doc.set_cursor(0.0)
    seen: list[tuple[str, float]] = []
    doc.cursor_changed.connect(lambda t: seen.append(("cursor", doc.face_at(t).brow_inner)))
    doc.tiers_changed.connect(lambda _: seen.append(("tiers", 0.0)))
    brow = next(a for a in loaded.schedule.actions if a.channel == "brow")
    doc.place_when_loaded((brow.peak_start + brow.peak_end) / 2)
    doc.accept(Reply(doc.new_request(), loaded))
    assert seen[0][0] == "cursor" and seen[0][1] > 0.5  # the new face, raised brows
    assert ("tiers", 0.0) in seen[1:]
