"""Schedule -> a self-contained web page that plays RUTH's face with its speech (three.js).

The folder holds ``index.html`` and ``player.js`` (from ``ruth_engine/data/web``), ``ruth.glb``
(``ruth_engine.export.gltf``), the speech, ``stimulus.json`` (duration, frame rate, the
words and actions, the settings it was made with, the camera) and ``three/``: the three.js
modules the page imports, copied from the npm package ``three`` (tools/node, installed by
``make setup``) with its licence. Nothing is fetched from the network. Browsers refuse ES
modules from ``file://``, so the folder is opened through any static web server (an
experiment's own, or ``python3 -m http.server`` in the folder, offline).
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Any

from ruth_engine.export.errors import ExportError
from ruth_engine.export.frames import Frames
from ruth_engine.export.gltf import METRES_PER_UNIT
from ruth_engine.schedule.model import Schedule

PAGE_DIR = Path(__file__).resolve().parents[1] / "data" / "web"
THREE_ENV = "RUTH_THREE_DIR"  # where the npm package `three` is, if not tools/node's
DEFAULT_THREE = Path(__file__).resolve().parents[2] / "tools" / "node" / "node_modules" / "three"
MODEL_NAME, STIMULUS_NAME = "ruth.glb", "stimulus.json"
# What the page imports, from the package's folder -> into the export's three/ folder.
THREE_FILES: dict[str, str] = {
    "build/three.module.js": "three.module.js",
    "examples/jsm/loaders/GLTFLoader.js": "addons/loaders/GLTFLoader.js",
    "examples/jsm/utils/BufferGeometryUtils.js": "addons/utils/BufferGeometryUtils.js",
    "LICENSE": "LICENSE",
    "package.json": "package.json",
}
# RUTH's front camera (ruth_engine/render/camera.py), in metres.
CAMERA_TARGET = (0.0, -0.24 * METRES_PER_UNIT, 0.1 * METRES_PER_UNIT)
CAMERA_DISTANCE = 10.0 * METRES_PER_UNIT
CAMERA_FOV_Y_DEG = 19.0


def three_dir() -> Path:
    folder = Path(os.environ.get(THREE_ENV) or DEFAULT_THREE)
    missing = [src for src in THREE_FILES if not (folder / src).is_file()]
    if missing:
        raise ExportError(f"three.js is not installed at {folder} (missing {missing[0]}); run "
                          f"`make setup` (npm ci in tools/node) or set {THREE_ENV}")
    return folder


def stimulus(schedule: Schedule, frames: Frames, audio_name: str,
             settings: dict[str, Any]) -> dict[str, Any]:
    """What an experiment script needs to know about the stimulus (stimulus.json)."""
    t = CAMERA_TARGET
    return {
        "format": "ruth-stimulus", "version": 1,
        "duration": schedule.duration, "fps": frames.fps, "frames": frames.n_frames - 1,
        "audio": audio_name, "model": MODEL_NAME, "voice": schedule.voice,
        "words": [{"text": w.text, "start": w.start, "end": w.end} for w in schedule.words],
        "actions": [{"channel": a.channel, "label": a.label, "kind": a.kind, "start": a.start,
                     "peak_start": a.peak_start, "peak_end": a.peak_end, "end": a.end,
                     "intensity": a.intensity} for a in schedule.actions],
        "parameters": settings,
        "camera": {"target": list(t), "eye": [t[0], t[1] + 0.08 * CAMERA_DISTANCE,
                                              t[2] + CAMERA_DISTANCE],
                   "fov_y_deg": CAMERA_FOV_Y_DEG},
    }


def web_files(schedule: Schedule, frames: Frames, glb: bytes, audio: Path,
              settings: dict[str, Any]) -> dict[str, bytes]:
    """Every file of the folder, by its path inside it."""
    three = three_dir()
    if not audio.is_file():
        raise ExportError(f"{audio}: the schedule's audio is missing")
    audio_name = "speech" + audio.suffix.lower()
    files = {
        "index.html": (PAGE_DIR / "index.html").read_bytes(),
        "player.js": (PAGE_DIR / "player.js").read_bytes(),
        MODEL_NAME: glb,
        audio_name: audio.read_bytes(),
        STIMULUS_NAME: (json.dumps(stimulus(schedule, frames, audio_name, settings), indent=1)
                        + "\n").encode("utf-8"),
    }
    for src, dst in THREE_FILES.items():
        files[f"three/{dst}"] = (three / src).read_bytes()
    return files


def write_folder(folder: Path, files: dict[str, bytes]) -> None:
    """Write the folder whole or not at all: built beside it, then renamed into place
    (an existing folder of that name is replaced only once the new one is complete)."""
    folder = folder.resolve()
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    try:
        for name, data in files.items():
            path = tmp / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        os.chmod(tmp, 0o755)
        if folder.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{folder.name}.old.", dir=folder.parent))
            os.replace(folder, old / folder.name)
            os.replace(tmp, folder)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
