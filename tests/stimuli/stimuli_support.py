"""The stimuli and cluster tests' small design on real files (two synthesised items, two
recordings with codings), and what a finished stimulus folder must hold, checked with
independent readers (csv, hashlib, PyAV)."""

from __future__ import annotations

import csv
import hashlib
import json
import shutil
from collections import Counter
from pathlib import Path

import subprocess

import av
import soundfile

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
MARKUP = {
    "bobby": """((Bobby ((accent "H*") (brow "1+2") (jog "D*")))
 (ripped ((accent "H*") (tone "L-")))
 (the ())
 (ledger ((accent "L+H*") (tone "L-L%") (brow) (blink))))
""",
    "mary": """((Mary ((accent "H*") (brow "1+2") (smile "S")))
 (rolled ((accent "H*") (tone "L-L%") (brow) (smile) (jog "U*"))))
""",
}
DESIGN = """# two synthesised items, two recordings with their codings
items = ["bobby.ruth", "mary.ruth",
         { audio = "bobby.wav", coding = "bobby.TextGrid", name = "rec-bobby" },
         { audio = "bobby.wav", coding = "bobby.ruth", name = "rec-bobby-markup" }]
[factors]
brow = ["on", "off"]
jog = ["on", "off"]
[lists]
scheme = "latin-square"
seed = 7
[render]
size = "96x72"
fps = 10
"""

# One synthesised item and one recording in two conditions (the cluster tests).
SMALL_DESIGN = """items = ["bobby.ruth",
         { audio = "bobby.wav", coding = "bobby.TextGrid", name = "rec" }]
factors = { brow = ["on", "off"] }
lists = { seed = 2 }
render = { size = "96x72", fps = 10 }
"""


def make_design(folder: Path, design: str = DESIGN) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in MARKUP.items():
        (folder / f"{name}.ruth").write_text(text)
    shutil.copy(FIXTURES / "recordings" / "bobby.wav", folder / "bobby.wav")
    shutil.copy(FIXTURES / "stimuli" / "bobby.TextGrid", folder / "bobby.TextGrid")
    path = folder / "design.toml"
    path.write_text(design)
    return path



def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def check_stimuli(out: Path, items: list[str], conditions: list[str]) -> list[dict[str, str]]:
    """Every item x condition file exists, plays, and is in the manifest once with its
    checksum; every list is a proper Latin square. Returns the manifest's rows."""
    rows = read_csv(out / "manifest.csv")
    assert Counter((r["item"], r["condition"]) for r in rows) == Counter(
        (i, c) for i in items for c in conditions)
    for row in rows:
        path = out / row["file"]
        if path.is_dir():
            check_web(path, row)
            continue
        assert hashlib.sha256(path.read_bytes()).hexdigest() == row["sha256"]
        with av.open(str(path)) as container:
            video, audio = container.streams.video[0], container.streams.audio[0]
            frames = sum(1 for _ in container.decode(video))
            assert frames >= 5
            assert abs(frames / float(video.average_rate) - float(row["duration_s"])) < 0.15
            assert audio.codec_context.name == "aac"
    lists = sorted((out / "lists").glob("list-*.csv"))
    assert len(lists) == len(conditions)
    seen: Counter[tuple[str, str]] = Counter()
    for path in lists:
        entries = read_csv(path)
        assert sorted(e["item"] for e in entries) == sorted(items)
        per_condition = Counter(e["condition"] for e in entries)
        assert set(per_condition) == set(conditions)
        assert len(set(per_condition.values())) == 1
        assert [int(e["position"]) for e in entries] == list(range(1, len(items) + 1))
        assert all((out / e["file"]).exists() for e in entries)
        seen.update((e["item"], e["condition"]) for e in entries)
    assert set(seen.values()) == {1} and len(seen) == len(items) * len(conditions)
    return rows


WEB_FILES = ["index.html", "player.js", "ruth.glb", "speech.wav", "stimulus.json",
             "three/LICENSE", "three/addons/loaders/GLTFLoader.js",
             "three/addons/utils/BufferGeometryUtils.js", "three/package.json",
             "three/three.module.js"]


def check_web(folder: Path, row: dict[str, str]) -> None:
    """A web stimulus: the folder `ruth export web` writes, its checksum as
    docs/corpus-scale.md defines it (computed here by coreutils), its duration the page's."""
    names = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())
    assert names == WEB_FILES
    digest = subprocess.run("find . -type f -printf '%P\\n' | LC_ALL=C sort | xargs sha256sum "
                            "| sha256sum", shell=True, cwd=folder, capture_output=True,
                            text=True, check=True).stdout.split()[0]
    assert digest == row["sha256"]
    stimulus = json.loads((folder / "stimulus.json").read_text())
    assert abs(stimulus["duration"] - float(row["duration_s"])) < 0.001
    info = soundfile.info(str(folder / "speech.wav"))
    assert abs(info.duration - stimulus["duration"]) < 0.1
    assert stimulus["parameters"]["condition"] == row["condition"]
