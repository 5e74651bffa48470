"""``ruth pose "jaw=1,brow_inner=0.5" -o FILE.png``: a still of any named face parameters.

The lead wires :func:`add_pose_parser` into ``ruth_engine.cli``. Rendering is imported
only when the command runs, so the engine's other commands never load OpenGL.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ruth_engine.fileio import OutputPathError
from ruth_engine.errors import RuthError
from ruth_engine.face.params import PARAMETER_NAMES, POSE, ParamError, parse_params
from ruth_engine.render.camera import VIEW_NAMES as VIEW_NAMES  # re-exported for the CLI

EXIT_USAGE = 2
EXIT_FAILURE = 1


def parse_size(text: str) -> tuple[int, int]:
    w, x, h = text.lower().partition("x")
    try:
        size = (int(w), int(h)) if x else (0, 0)
    except ValueError:
        size = (0, 0)
    if not (16 <= size[0] <= 8192 and 16 <= size[1] <= 8192):
        raise argparse.ArgumentTypeError(f"size must be WxH in pixels, 16 to 8192 each, not {text!r}")
    return size


def add_pose_parser(subparsers: "argparse._SubParsersAction[Any]") -> argparse.ArgumentParser:
    """Register ``pose`` on an argparse subparsers object; it sets ``func`` to run it."""
    deform_help = ", ".join(n for n in PARAMETER_NAMES if n not in POSE)
    p: argparse.ArgumentParser = subparsers.add_parser(
        "pose", help="render a still of named face deformations and head angles",
        description="Render one still of the RUTH head. Deformations take 0..1: " + deform_help
        + ". Pose: " + "; ".join(f"{k} ({v})" for k, v in POSE.items()) + ".")
    p.add_argument("params", help='comma-separated name=value pairs, e.g. "jaw=1,brow_inner=0.5" (may be empty)')
    p.add_argument("-o", "--output", required=True, help="PNG file to write")
    p.add_argument("--size", type=parse_size, default=(640, 480), help="WxH in pixels (default 640x480)")
    p.add_argument("--view", choices=VIEW_NAMES, default="front", help="camera (default front)")
    p.set_defaults(func=run_pose)
    return p


def run_pose(args: argparse.Namespace) -> int:
    try:
        params = parse_params(args.params)
    except ParamError as exc:
        print(f"ruth pose: {exc}", file=sys.stderr)
        return EXIT_USAGE
    try:
        from ruth_engine.render.offscreen import render_png

        render_png(params, args.output, size=args.size, view=args.view)
    except OutputPathError as exc:
        print(f"ruth pose: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except (RuthError, OSError) as exc:
        print(f"ruth pose: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    print(f"wrote {args.output}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Stand-alone entry (``python -m ruth_engine.render.pose_cli pose ...``), for tests and tools."""
    parser = argparse.ArgumentParser(prog="ruth")
    add_pose_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    code: int = args.func(args)
    return code


if __name__ == "__main__":
    raise SystemExit(main())
