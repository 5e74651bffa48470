"""Measured face tracks as rows under the tiers (workbench.qt.measured): File ▸ Import ▸
OpenFace CSV… / Measured tracks…, on the timeline's time axis, with the footage's offset
applied while footage is open, low-confidence frames as gaps (tests/fixtures/interchange/
bobby.openface.csv, OpenFace 2.2's real column layout)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_workbench_footage import make_counter_video, open_example

from ruth_engine.importers.openface import measured_to_json, read_openface
from workbench import files
from workbench.qt.measured import ROWS
from workbench.qt.menus import FileActions

CSV = Path(__file__).resolve().parents[1] / "fixtures" / "interchange" / "bobby.openface.csv"
STAMPS = np.round(np.arange(40) / 30, 3)  # the fixture's timestamps (footage seconds)
GAP_FRAMES = {4, 5, 20}  # confidence 0.4, 0.4, and not tracked


def _xy(curve: object) -> tuple[np.ndarray, np.ndarray]:
    x, y = curve.getData()  # type: ignore[attr-defined]
    return np.asarray(x, float), np.asarray(y, float)


@pytest.mark.qt_log_ignore("Couldn't load pipewire-0.3 library", "Couldn't resolve pipewire-0.3 symbols")
def test_openface_rows_under_the_tiers_with_gaps_and_the_footage_offset(  # type: ignore[no-untyped-def]
        workbench, qtbot, tmp_path: Path) -> None:
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    timeline = workbench.window.timeline
    rows = timeline.measured
    try:
        open_example(workbench, qtbot)
        assert not rows.plot.isVisible()  # nothing measured: no rows, the axis under the tiers
        assert timeline.tiers.getAxis("bottom").isVisible()
        assert actions.actions["import_openface"].text() == "OpenFace CSV…"
        assert {"import_measured", "remove_measured"} <= set(actions.actions)

        assert actions.measured.load(CSV)
        qtbot.waitUntil(lambda: rows.plot.isVisible())
        assert list(rows.curves) == [k for k, _ in ROWS]
        assert not timeline.tiers.getAxis("bottom").isVisible()
        assert rows.plot.getAxis("bottom").isVisible()
        workbench.document.set_cursor(0.5)  # the cursor and the selection reach it too
        workbench.document.set_selection((0.3, 0.45))
        assert timeline.measured_cursor.value() == 0.5
        assert timeline.measured_region.isVisible()
        assert timeline.measured_region.getRegion() == pytest.approx((0.3, 0.45))
        labels = [label for _, label in rows.plot.getAxis("left")._tickLevels[0]]
        assert labels[:4] == ["brow raise", "frown", "smile", "blink"]
        assert labels[4].startswith("pitch ±")
        # no footage: the CSV's own times; the gaps are gaps (NaN), not zeros
        x, y = _xy(rows.curves["brow_raise"])
        assert np.allclose(x, STAMPS, atol=1e-6)
        assert set(np.nonzero(np.isnan(y))[0]) == GAP_FRAMES
        assert int(np.nanargmin(y)) == 9  # y points down: the brows highest at footage 0.30 s
        assert len(rows.gaps["brow_raise"]) == 2  # frames 4-5, frame 20
        box = rows.gaps["brow_raise"][0].rect()
        assert box.left() == pytest.approx(STAMPS[4] - 1 / 60, abs=1e-3)
        assert box.right() == pytest.approx(STAMPS[5] + 1 / 60, abs=1e-3)
        _, pitch = _xy(rows.curves["head_pitch"])
        assert int(np.nanargmin(pitch)) == 26  # the nod, furthest from the median

        # the same time axis: zooming the sound zooms the rows
        timeline.wave.setXRange(0.2, 0.6, padding=0)
        lo, hi = rows.plot.vb.viewRange()[0]
        assert (lo, hi) == pytest.approx((0.2, 0.6), abs=1e-6)

        # footage with an offset: a frame's measurement lies under the time it is shown
        video = make_counter_video(tmp_path / "counter.mp4", frames=60)
        files.set_footage(workbench.session, video, 0.25)  # as File > Open footage does
        x, _ = _xy(rows.curves["brow_raise"])
        assert np.allclose(x, STAMPS - 0.25, atol=1e-6)
        workbench.window.footage_panel.offset.setValue(-0.1)  # the coder moves the offset
        x, _ = _xy(rows.curves["brow_raise"])
        assert np.allclose(x, STAMPS + 0.1, atol=1e-6)
        files.set_footage(workbench.session, None)
        x, _ = _xy(rows.curves["brow_raise"])
        assert np.allclose(x, STAMPS, atol=1e-6)

        # a measured.json (ruth import-openface --offset 0.1): its times, already in the audio
        saved = tmp_path / "measured.json"
        saved.write_text(measured_to_json(read_openface(CSV, offset=0.1)), "utf-8")
        assert actions.measured.load(saved)
        x, y = _xy(rows.curves["brow_raise"])
        assert np.allclose(x, STAMPS + 0.1, atol=1e-5)
        assert set(np.nonzero(np.isnan(y))[0]) == GAP_FRAMES

        # a bad file is said, and what was shown stays
        said: list[str] = []
        workbench.session.document.status_changed.connect(said.append)
        bad = tmp_path / "not-openface.csv"
        bad.write_text("a,b\n1,2\n", "utf-8")
        assert not actions.measured.load(bad)
        assert any("missing column(s) timestamp" in s for s in said)
        assert rows.measured is not None and "brow_raise" in rows.curves

        actions.actions["remove_measured"].trigger()
        assert not rows.plot.isVisible() and not rows.curves
        assert timeline.tiers.getAxis("bottom").isVisible()
        # opening another file takes the previous file's measurements away
        assert actions.measured.load(CSV) and rows.plot.isVisible()
        open_example(workbench, qtbot)
        assert not rows.plot.isVisible() and actions.measured.measured is None
        assert any("belonged to the previous file" in s for s in said)
    finally:
        actions.close()
