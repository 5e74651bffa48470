"""The real Festival, in the loader thread: a markup file loads, and of two requests
in a row only the second one's result is shown."""

from __future__ import annotations

import pytest

from workbench.qt.build import Workbench, build_workbench
from workbench_fakes import EXAMPLE, close_workbench, figure6_markup

pytestmark = [pytest.mark.festival, pytest.mark.usefixtures("qapp")]


@pytest.fixture
def festival_workbench(qtbot) -> Workbench:  # type: ignore[no-untyped-def]
    wb = build_workbench("kal")
    wb.window.show()
    yield wb  # type: ignore[misc]
    close_workbench(wb)


def test_a_markup_file_is_synthesised_off_the_gui_thread(festival_workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb = festival_workbench
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=30000) as blocker:
        wb.session.open(EXAMPLE)
        assert wb.document.busy  # open returned before Festival answered
    loaded = blocker.args[0]
    assert loaded.schedule.voice == "kal" and len(loaded.schedule.words) == 8
    assert 3.0 < loaded.duration < 6.0 and loaded.sample_rate_hz == 16000
    assert "(kal)" in wb.window.statusBar().currentMessage()


def test_with_real_festival_only_the_latest_request_is_shown(festival_workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb = festival_workbench
    dropped: list[int] = []
    accept = wb.document.accept

    def spy(reply):  # type: ignore[no-untyped-def]
        taken = accept(reply)
        if not taken:
            dropped.append(reply.request_id)
        return taken
    wb.document.accept = spy  # type: ignore[method-assign]
    first = wb.session.open(EXAMPLE)
    newer = figure6_markup()
    wb.document.set_markup(newer)
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=30000) as blocker:
        latest = wb.session.resynthesise()
    qtbot.waitUntil(lambda: not wb.document.busy, timeout=30000)
    assert first is not None and latest is not None and latest > first
    assert blocker.args[0].markup is newer and wb.document.loaded.markup is newer
    assert set(dropped) <= {first}
