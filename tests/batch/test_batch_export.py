"""``ruth batch --export``: every finished item's schedule also leaves in the named formats."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"
BOBBY = """((Bobby ((accent "H*") (brow "1+2") (jog "D*")))
 (ripped ((accent "H*") (tone "L-")))
 (the ())
 (ledger ((accent "L+H*") (tone "L-L%") (brow) (blink))))
"""


def test_batch_exports_each_finished_item(tmp_path: Path) -> None:
    corpus = tmp_path / "corpus"
    corpus.mkdir()
    shutil.copy(RECORDINGS / "bobby.wav", corpus / "bobby.wav")
    (corpus / "bobby.ruth").write_text(BOBBY)
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, "-m", "ruth_engine", "batch", str(corpus), "-o",
                             str(out), "--jobs", "1", "--export", "gltf", "--export", "mouth-cues",
                             "--export", "bml"], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    item = out / "bobby"
    assert (item / "ruth.glb").read_bytes()[:4] == b"glTF"
    cues = json.loads((item / "ruth.json").read_text())["mouthCues"]
    assert cues[0]["start"] == 0.0 and {c["value"] for c in cues} & {"A"}  # the b of Bobby
    assert b"RAISE_BROWS" in (item / "ruth.xml").read_bytes()
