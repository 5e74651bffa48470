"""``ruth export``, ``ruth import-bml`` and ``ruth import-openface``: the command lines.

``export_outputs`` is also what ``ruth batch --export`` and the workbench's File > Export call:
a schedule file and settings in, the files of the format out (nothing written on error).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ruth_engine.export import FORMATS
from ruth_engine.export.errors import ExportError

if TYPE_CHECKING:
    from ruth_engine.animate.settings import Coarticulation, Jogs
    from ruth_engine.schedule.model import Schedule

ANIMATE_MODES = ("rule", "coded", "measured")
DEFAULT_FPS = 30.0
SUFFIXES = {"gltf": ".glb", "arkit": ".csv", "mouth-cues": ".json", "bml": ".xml", "web": ""}


@dataclass(frozen=True)
class ExportRequest:
    fmt: str
    schedule: Path
    out: Path
    fps: float = DEFAULT_FPS
    animate: str = "rule"
    tsv: bool = False
    measured: Path | None = None
    coarticulation: str | None = None
    jogs: str | None = None


def default_output(fmt: str, folder: Path, stem: str = "ruth") -> Path:
    """Where batch and the workbench put a format's export: FOLDER/ruth.glb, FOLDER/web/, ..."""
    return folder / ("web" if fmt == "web" else stem + SUFFIXES[fmt])


def export_outputs(req: ExportRequest) -> dict[str, bytes]:
    """The export's files by name (a single file's name is ``req.out.name``)."""
    from ruth_engine.animate.settings import load_coarticulation, load_jogs
    from ruth_engine.schedule.coded import animated
    from ruth_engine.schedule.io import load_schedule

    check_request(req.fmt, req.animate)
    base = load_schedule(req.schedule)
    schedule = animated(base, "rule" if req.animate == "measured" else req.animate)
    settings: dict[str, Any] = {"fps": req.fps, "animate": req.animate,
                                "coarticulation": req.coarticulation, "jogs": req.jogs,
                                "schedule": req.schedule.name}
    return export_schedule(schedule, req.fmt, req.out.name, req.schedule.parent / schedule.audio,
                           fps=req.fps, tsv=req.tsv,
                           measured=_measured(req) if req.animate == "measured" else None,
                           coarticulation=load_coarticulation(req.coarticulation),
                           jogs=load_jogs(req.jogs), settings=settings)


def check_request(fmt: str, animate: str) -> None:
    if fmt not in FORMATS:
        raise ExportError(f"unknown export format {fmt!r}; expected one of {', '.join(FORMATS)}")
    if animate not in ANIMATE_MODES:
        raise ExportError(f"--animate {animate!r}: expected one of {', '.join(ANIMATE_MODES)}")


def export_schedule(schedule: Schedule, fmt: str, name: str, audio: Path | None, *,
                    fps: float = DEFAULT_FPS, tsv: bool = False, measured: object = None,
                    coarticulation: Coarticulation | None = None, jogs: Jogs | None = None,
                    settings: dict[str, Any] | None = None) -> dict[str, bytes]:
    """A schedule (its actions already the ones that drive the face) in format ``fmt``: the
    file ``name``, or the web folder's files. ``audio`` is needed by ``web`` only."""
    from ruth_engine.export import arkit, bml, gltf, mouth_cues, web
    from ruth_engine.export.frames import sample, with_measured

    check_request(fmt, "rule")
    if fmt == "mouth-cues":
        return {name: mouth_cues.export_tsv(schedule) if tsv else mouth_cues.export_json(schedule)}
    if fmt == "bml":
        return {name: bml.export_bml(schedule)}
    frames = sample(schedule, fps, coarticulation=coarticulation, jogs=jogs,
                    through_end=fmt != "arkit")
    if measured is not None:
        frames = with_measured(frames, measured)
    if fmt == "arkit":
        return {name: arkit.export_arkit(frames)}
    glb = gltf.export_gltf(schedule, frames)
    if fmt == "gltf":
        return {name: glb}
    if audio is None:
        raise ExportError("a web export needs the speech's audio file")
    return web.web_files(schedule, frames, glb, audio, settings or {"fps": fps})


def _measured(req: ExportRequest) -> object:
    from ruth_engine.importers.openface import MEASURED_NAME, load_measured

    path = req.measured or req.schedule.parent / MEASURED_NAME
    if not path.is_file():
        raise ExportError(f"--animate measured: no measured tracks at {path}; make them with "
                          "`ruth import-openface CSV SCHEDULE` or name them with --measured")
    return load_measured(path)


def write_export(req: ExportRequest) -> list[str]:
    """Write the export (atomically); the lines to print."""
    from ruth_engine.export.web import write_folder
    from ruth_engine.fileio import atomic_write_bytes

    files = export_outputs(req)
    if req.fmt == "web":
        write_folder(req.out, files)
        return [f"web page: {req.out / 'index.html'} ({len(files)} files; serve the folder, "
                f"e.g. python3 -m http.server -d {req.out})"]
    atomic_write_bytes(req.out, files[req.out.name])
    return [f"{req.fmt}: {req.out}"]


# -- the parsers --------------------------------------------------------------------------

def add_interchange_parsers(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("export", help="export a schedule's animation to glTF, ARKit CSV, "
                            "BML, mouth cues or a web page",
                            description="Write SCHEDULE's face in another tool's format "
                            "(docs/interchange.md): gltf (.glb), arkit (Live Link Face CSV), "
                            "mouth-cues (Rhubarb JSON, or TSV with --tsv), bml (BML 1.0), web "
                            "(a folder with index.html). On error nothing is written.")
    p.add_argument("format", choices=FORMATS, metavar="FORMAT", help=", ".join(FORMATS))
    p.add_argument("schedule", help="a schedule.json (its audio is found beside it)")
    p.add_argument("-o", "--out", required=True, metavar="OUT", help="file (or folder for web)")
    p.add_argument("--fps", type=float, default=DEFAULT_FPS, help="frames per second of the "
                   "sampled curves (gltf, arkit, web; default 30)")
    p.add_argument("--animate", choices=ANIMATE_MODES, default="rule", help="actions by RUTH's "
                   "rules (default), as coded (the coder's actions the schedule carries), or "
                   "measured (brows, smile, blink and head from ruth import-openface's tracks)")
    p.add_argument("--measured", metavar="FILE", help="measured tracks for --animate measured "
                   "(default: measured.json beside the schedule)")
    p.add_argument("--tsv", action="store_true", help="mouth-cues: Rhubarb's TSV, not JSON")
    p.add_argument("--coarticulation", metavar="FILE", help="lip coarticulation settings (TOML)")
    p.add_argument("--jogs", metavar="FILE", help="head-movement settings (TOML)")
    p.set_defaults(run=_export)

    b = commands.add_parser("import-bml", help="BML 1.0 -> RUTH markup (the part RUTH can express)",
                            description="Read a BML 1.0 block (one speech with sync points; "
                            "faceLexeme, faceFacs and head behaviours tied to them) and write "
                            "RUTH markup. Everything else is refused, by element and line.")
    b.add_argument("bml", metavar="FILE", help="the BML file")
    b.add_argument("-o", "--out", metavar="FILE.ruth", help="markup file (default: print it)")
    b.set_defaults(run=_import_bml)

    o = commands.add_parser("import-openface", help="OpenFace 2 CSV -> measured tracks beside a schedule",
                            description="Read OpenFace 2 FeatureExtraction output (AU "
                            "intensities, head pose, gaze) into measured tracks (brow raise, "
                            "frown, smile, blink, head pitch/yaw/roll), written as measured.json "
                            "beside SCHEDULE. Frames with success 0 or low confidence are gaps.")
    o.add_argument("csv", metavar="CSV", help="OpenFace's CSV")
    o.add_argument("schedule", help="the schedule.json the footage belongs to")
    o.add_argument("--offset", type=float, default=0.0, metavar="SECONDS",
                   help="the footage's time 0 in the schedule's audio (default 0)")
    o.add_argument("--min-confidence", type=float, default=None, metavar="C",
                   help="frames below this confidence are gaps (default 0.75)")
    o.add_argument("-o", "--out", metavar="FILE", help="where to write (default measured.json beside SCHEDULE)")
    o.set_defaults(run=_import_openface)


def _export(args: argparse.Namespace) -> int:
    from ruth_engine.export.frames import check_fps

    req = ExportRequest(args.format, Path(args.schedule), Path(args.out), check_fps(args.fps),
                        args.animate, args.tsv, Path(args.measured) if args.measured else None,
                        args.coarticulation, args.jogs)
    for line in write_export(req):
        print(line)
    return 0


def _import_bml(args: argparse.Namespace) -> int:
    import sys

    from ruth_engine.fileio import atomic_write_text
    from ruth_engine.importers.bml import read_bml
    from ruth_engine.markup.validate import validate
    from ruth_engine.markup.writer import format_markup

    markup, warnings = read_bml(args.bml)
    validate(markup)
    for warning in warnings:
        print(f"ruth: warning: {warning}", file=sys.stderr)
    text = format_markup(markup)
    if args.out:
        atomic_write_text(args.out, text)
        print(f"markup: {args.out} ({len(markup.words)} words)")
    else:
        sys.stdout.write(text)
    return 0


def _import_openface(args: argparse.Namespace) -> int:
    import math

    from ruth_engine.fileio import atomic_write_text
    from ruth_engine.importers.openface import (DEFAULT_MIN_CONFIDENCE, MEASURED_NAME,
                                                measured_to_json, read_openface)
    from ruth_engine.schedule.io import load_schedule

    schedule = load_schedule(args.schedule)
    threshold = DEFAULT_MIN_CONFIDENCE if args.min_confidence is None else args.min_confidence
    if not (math.isfinite(args.offset) and 0.0 <= threshold <= 1.0):
        raise ExportError("--offset must be a number of seconds and --min-confidence lie in 0..1")
    measured = read_openface(args.csv, offset=args.offset, min_confidence=threshold)
    out = Path(args.out) if args.out else Path(args.schedule).parent / MEASURED_NAME
    atomic_write_text(out, measured_to_json(measured))
    n = len(measured.times)
    gaps = sum(1 for i in range(n) if any(math.isnan(v[i]) for v in measured.tracks.values()))
    span = (f"{measured.times[0]:.2f}-{measured.times[-1]:.2f} s" if n else "no frames")
    print(f"measured: {out} ({n} frames, {span}, {gaps} gaps; tracks "
          f"{', '.join(measured.tracks)}; schedule {schedule.duration:.2f} s)")
    return 0
