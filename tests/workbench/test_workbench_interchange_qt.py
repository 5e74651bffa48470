"""File ▸ Export ▸ glTF, ARKit CSV, mouth cues, BML, web page: the loaded document leaves
through ruth_engine.export (docs/interchange.md)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ruth_engine.export.gltf import read_glb
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE


# Qt 6.12's multimedia probes for libpipewire-0.3 whenever a media player is made and warns
# where it is absent (this machine; every window test that plays sound sees it): not ours.
@pytest.mark.qt_log_ignore("Couldn't load pipewire-0.3 library", "Couldn't resolve pipewire-0.3 symbols")
def test_the_export_menu_writes_every_interchange_format(workbench, qtbot, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    try:
        assert actions.export_interchange("gltf", tmp_path / "early") is None  # nothing loaded
        with qtbot.waitSignal(workbench.qdoc.busy, check_params_cb=lambda busy: not busy,
                              timeout=10000):
            workbench.session.open(EXAMPLE)
        assert {"export_gltf", "export_arkit", "export_mouth-cues", "export_bml",
                "export_web"} <= set(actions.actions)
        assert actions.actions["export_gltf"].text() == "glTF (.glb)…"
        glb = actions.export_interchange("gltf", tmp_path / "face")
        assert glb == tmp_path / "face.glb"
        doc, _ = read_glb(glb.read_bytes())
        duration = workbench.session.document.loaded.schedule.duration
        assert doc["animations"][0]["extras"]["duration"] == duration
        csv = actions.export_interchange("arkit", tmp_path / "face")
        assert csv is not None and csv.read_text().startswith("Timecode,BlendShapeCount,EyeBlinkLeft")
        web = actions.export_interchange("web", tmp_path / "page")
        assert web is not None and (web / "index.html").is_file() and (web / "speech.wav").is_file()
        assert json.loads((web / "stimulus.json").read_text())["duration"] == duration
    finally:
        actions.close()
