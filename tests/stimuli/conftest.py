"""A small design on real files: two synthesised items and two recordings with codings."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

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


def make_design(folder: Path, design: str = DESIGN) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in MARKUP.items():
        (folder / f"{name}.ruth").write_text(text)
    shutil.copy(FIXTURES / "recordings" / "bobby.wav", folder / "bobby.wav")
    shutil.copy(FIXTURES / "stimuli" / "bobby.TextGrid", folder / "bobby.TextGrid")
    path = folder / "design.toml"
    path.write_text(design)
    return path


@pytest.fixture()
def design_file(tmp_path: Path) -> Path:
    return make_design(tmp_path / "design")
