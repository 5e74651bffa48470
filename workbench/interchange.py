"""File ▸ Export ▸ glTF / ARKit CSV / mouth cues / BML / web page: the loaded document's
schedule through ``ruth_engine.export`` (Qt-free; the menu only asks for the path)."""

from __future__ import annotations

import io
import tempfile
from pathlib import Path

from ruth_engine.export.command import export_schedule
from ruth_engine.export.web import write_folder
from ruth_engine.fileio import atomic_write_bytes
from workbench.document import Loaded

# format -> (menu text, file dialog filter, suffix added when the name has none)
INTERCHANGE: dict[str, tuple[str, str, str]] = {
    "gltf": ("glTF (.glb)…", "glTF binary (*.glb)", ".glb"),
    "arkit": ("ARKit blendshapes (Live Link Face CSV)…", "CSV (*.csv)", ".csv"),
    "mouth-cues": ("Mouth cues (Rhubarb JSON)…", "Rhubarb JSON (*.json)", ".json"),
    "bml": ("BML 1.0…", "BML (*.xml *.bml)", ".xml"),
    "web": ("Web page (folder)…", "Folder (*)", ""),
}


def export_interchange(loaded: Loaded, fmt: str, path: Path) -> Path:
    """Write the document's face and speech as ``fmt`` to ``path`` (a folder for ``web``)."""
    import soundfile

    _, _, suffix = INTERCHANGE[fmt]
    if suffix and not path.suffix:
        path = path.with_suffix(suffix)
    with tempfile.TemporaryDirectory(prefix="ruth-export-") as tmp:
        audio = None
        if fmt == "web":
            wav = io.BytesIO()
            soundfile.write(wav, loaded.samples, loaded.sample_rate_hz, format="WAV", subtype="PCM_16")
            audio = Path(tmp) / "speech.wav"
            audio.write_bytes(wav.getvalue())
        files = export_schedule(loaded.schedule, fmt, path.name, audio)
    if fmt == "web":
        write_folder(path, files)
    else:
        atomic_write_bytes(path, files[path.name])
    return path
