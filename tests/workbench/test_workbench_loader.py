"""The loader thread: replies carry their request ids; superseded requests never run."""

from __future__ import annotations

import queue

from workbench.document import Document, Loaded, Reply
from workbench.loader import Loader, Request, SyncLoader
from workbench.session import Session
from workbench_fakes import FakeSynthesiser, figure6_markup, schedule_folder


def test_queued_requests_are_superseded_by_the_newest(fake_synth: FakeSynthesiser) -> None:
    from workbench.sources import synthesis_job

    replies: queue.Queue[Reply] = queue.Queue()
    loader = Loader(replies.put)
    job = synthesis_job(figure6_markup(), fake_synth)
    try:
        fake_synth.hold()
        loader.submit(Request(1, job))
        assert fake_synth.started.acquire(timeout=10)  # 1 is running, 2 and 3 wait
        loader.submit(Request(2, job))
        loader.submit(Request(3, job))
        fake_synth.release()
        ids = [replies.get(timeout=10).request_id, replies.get(timeout=10).request_id]
    finally:
        loader.close()
    assert ids == [1, 3] and fake_synth.calls == 2


def test_a_slow_stale_result_never_replaces_a_newer_one(fake_synth: FakeSynthesiser) -> None:
    doc = Document()
    replies: queue.Queue[Reply] = queue.Queue()
    loader = Loader(replies.put)
    session = Session(doc, loader.submit, fake_synth)
    first, second = figure6_markup(), figure6_markup()
    try:
        fake_synth.hold()
        doc.set_markup(first)
        old = session.resynthesise()
        assert fake_synth.started.acquire(timeout=10)
        doc.set_markup(second)
        new = session.resynthesise()
        fake_synth.release()
        taken = [doc.accept(replies.get(timeout=10)) for _ in range(2)]
    finally:
        loader.close()
    assert old is not None and new is not None and new > old
    assert taken == [False, True]
    assert doc.loaded is not None and doc.loaded.markup is second


def test_a_failing_job_becomes_an_error_reply() -> None:
    replies: list[Reply] = []

    def broken() -> Loaded:
        raise RuntimeError("Festival went away")
    SyncLoader(replies.append).submit(Request(7, broken))
    assert replies == [Reply(7, error="RuntimeError: Festival went away")]


def test_a_schedule_file_loads_with_its_audio_and_pitch(tmp_path, fake_synth) -> None:  # type: ignore[no-untyped-def]
    doc = Document()
    session = Session(doc, SyncLoader(doc.accept).submit, fake_synth)
    session.open(schedule_folder(tmp_path))
    assert doc.loaded is not None and doc.markup is None
    assert len(doc.loaded.schedule.words) == 8
    f0 = doc.loaded.pitch.values
    voiced = f0[f0 == f0]
    assert len(voiced) > 50 and abs(float(voiced.mean()) - 120.0) < 5.0


def test_an_unreadable_markup_file_says_so(tmp_path, fake_synth) -> None:  # type: ignore[no-untyped-def]
    doc = Document()
    said: list[str] = []
    doc.status_changed.connect(said.append)
    bad = tmp_path / "bad.ruth"
    bad.write_text("((far ((accent \"Q*\")))")
    assert Session(doc, SyncLoader(doc.accept).submit, fake_synth).open(bad) is None
    assert said and said[0].startswith(f"Cannot open {bad}")
