"""The ``ruth`` command line. Exit codes: 0 done, 1 failed (e.g. Festival), 2 bad input."""

from __future__ import annotations

import argparse
import io
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from ruth_engine.speech import early

early.start_for_command(sys.argv)  # ruth synth: Festival loads while the rest is imported

from ruth_engine.align.errors import AlignmentError
from ruth_engine.animate.errors import AnimationConfigError, AnimationError
from ruth_engine.audio import AudioError
from ruth_engine.face.params import ParamError
from ruth_engine.errors import CorpusError, MarkupError, RuthError, RulesError, ScheduleError
from ruth_engine.export.command import add_interchange_parsers
from ruth_engine.export.errors import ExportError, ImportRefused
from ruth_engine.render.pose_cli import VIEW_NAMES, add_pose_parser, parse_size
from ruth_engine.fileio import OutputPathError, atomic_write_text, write_files
from ruth_engine.markup.reader import read_markup
from ruth_engine.markup.validate import check_markup, phrase_spans
from ruth_engine.markup.writer import format_markup
from ruth_engine.schedule.rules import load_rules
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.spoken import spoken_words
from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES, UnknownVoice
from ruth_engine.tiers.errors import TierError

if TYPE_CHECKING:
    from ruth_engine.animate.settings import Coarticulation, Jogs
    from ruth_engine.schedule.model import Schedule
    from ruth_engine.animate.gaze import Gaze

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
BAD_INPUT = (MarkupError, RulesError, ScheduleError, UnknownVoice, AlignmentError, AudioError,
             TierError, CorpusError, AnimationConfigError, ParamError, ExportError, ImportRefused,
             OutputPathError, AnimationError)
AUDIO_NAME, SCHEDULE_NAME = "speech.wav", "schedule.json"
MAX_VIDEO_FRAMES = 24 * 3600 * 30  # a day at 30 fps


def main(argv: Sequence[str] | None = None) -> int:
    given = list(sys.argv[1:] if argv is None else argv)
    # ``ruth synth``: only its own parser (the others import the live engine: 0.3 s)
    parser = build_parser(only_synth=given[:1] == ["synth"])
    args = parser.parse_args(given)
    run = getattr(args, "run", None) or getattr(args, "func", None)
    if run is None:
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        code: int = run(args)
        return code
    except BAD_INPUT as exc:
        print(f"ruth: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (RuthError, OSError) as exc:
        print(f"ruth: error: {exc}", file=sys.stderr)
        return EXIT_FAILED
    except RecursionError:
        print("ruth: error: the input is nested too deeply to read", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # a bug: said in one line, never a traceback (tests/fuzz finds them)
        print(f"ruth: internal error (please report it): {type(exc).__name__}: {exc}",
              file=sys.stderr)
        return EXIT_FAILED


def build_parser(only_synth: bool = False) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ruth", description="RUTH: annotated text to speech and a timed facial-animation "
        "schedule (DeCarlo, Stone, Revilla and Venditti 2004).")
    parser.add_argument("--version", action=_Version, nargs=0, default=argparse.SUPPRESS,
                        help="show the version and exit")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND")
    _add_synth(commands)
    if only_synth:
        return parser
    _add_align(commands)
    _add_batch(commands)
    _add_stimuli(commands)
    _add_check(commands)
    _add_annotate(commands)
    _add_voices(commands)
    _add_still(commands)
    _add_render(commands)
    add_pose_parser(commands)
    _add_convert(commands)
    _add_template(commands)
    add_interchange_parsers(commands)
    _add_live_and_applications(commands)
    _add_compare(commands)
    return parser


class _Version(argparse.Action):
    """``--version``, the installed metadata read only when asked for (0.1 s to import)."""

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> None:
        from ruth_engine import __version__

        print(f"ruth {__version__}")
        parser.exit()


def _add_live_and_applications(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """``ruth live`` (docs/live.md) and the paper's two applications piped into it."""
    from ruth_engine.apps.cli import add_application_parsers
    from ruth_engine.live.cli import add_live_parser

    add_live_parser(commands)
    add_application_parsers(commands)


# -- synth ------------------------------------------------------------------------------

def _add_synth(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("synth", help="speak RUTH markup: DIR/speech.wav and DIR/schedule.json",
                            description="Synthesise RUTH markup through Festival and derive its "
                            "animation schedule. On any error nothing is written.")
    p.add_argument("markup", help="a RUTH markup file (the s-expression of the paper's Figure 6)")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--voice", default=DEFAULT_VOICE, choices=sorted(VOICES),
                   help=f"Festival voice (default {DEFAULT_VOICE})")
    p.add_argument("--rules", metavar="FILE", help="a timing-rules TOML file laid over the defaults")
    p.set_defaults(run=_synth)


def _synth(args: argparse.Namespace) -> int:
    # Festival loads (0.2-0.4 s) while Python imports numpy and reads the markup.
    with early.take(args.voice) or FestivalProcess() as festival:
        festival.start(preload=VOICES[args.voice].selection_call())  # (if not yet started)
        return _synth_with(args, festival)


def _synth_with(args: argparse.Namespace, festival: FestivalProcess) -> int:
    import soundfile

    from ruth_engine.schedule.derive import derive_schedule
    from ruth_engine.schedule.io import schedule_to_json
    from ruth_engine.speech.synthesize import synthesize

    markup = read_markup(args.markup)
    rules = load_rules(args.rules)
    speech = synthesize(markup, args.voice, festival)
    schedule = derive_schedule(markup, speech.utterance, AUDIO_NAME, rules, voice=speech.voice)
    wav = io.BytesIO()
    soundfile.write(wav, speech.samples, speech.sample_rate_hz, format="WAV", subtype="PCM_16")
    write_files(Path(args.out), {AUDIO_NAME: wav.getvalue(),
                                    SCHEDULE_NAME: schedule_to_json(schedule).encode("utf-8")})
    for warning in speech.warnings:
        print(f"ruth: warning: {warning}", file=sys.stderr)
    out = Path(args.out)
    print(f"{len(markup.words)} words, {len(schedule.phrases)} phrases, "
          f"{len(schedule.actions)} actions, {schedule.duration:.2f} s of speech ({speech.voice})")
    print(f"speech:   {out / AUDIO_NAME}")
    print(f"schedule: {out / SCHEDULE_NAME}")
    return EXIT_OK


# -- align ------------------------------------------------------------------------------

def _add_align(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("align", help="align a recording with its transcript: "
                            "DIR/schedule.json, DIR/tracks.json and the audio",
                            description="Find the words, syllables and phones of a recording "
                            "(pocketsphinx; stress from Festival's lexicon; other languages "
                            "with Praat's aligner) and derive its animation schedule. A "
                            "transcript that does not fit (scored against a free phone loop) "
                            "is refused (exit 2; --force aligns anyway). See docs/alignment.md.")
    p.add_argument("audio", nargs="?", help="the recording (WAV, FLAC, OGG, MP3, M4A, or a video)")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--languages", action="store_true",
                        help="list the languages --language takes (eSpeak's, through Praat)")
    source.add_argument("--text", help="plain transcript: phrases from punctuation, no accents")
    source.add_argument("--markup", metavar="FILE", help="RUTH markup of what is said")
    source.add_argument("--textgrid", metavar="FILE", help="a coding (TextGrid or EAF) with a "
                        "words tier: its word and phone times are kept, what has none aligned")
    p.add_argument("-o", "--out", metavar="DIR", help="output folder (required to align)")
    p.add_argument("--rules", metavar="FILE", help="a timing-rules TOML file laid over the defaults")
    p.add_argument("--words-tier", metavar="NAME", help="with --textgrid: the tier of words "
                   "(default: words, word, orthography, ... or the only interval tier)")
    p.add_argument("--realign", action="store_true", help="with --textgrid: align every word "
                   "and phone again instead of keeping the coding's times")
    p.add_argument("--language", metavar="LANG", help="the recording's language, as --languages "
                   "lists it (default English; other languages use Praat's aligner)")
    p.add_argument("--aligner", choices=("sphinx", "praat"), help="sphinx: pocketsphinx, "
                   "English, with the fit check (default for English); praat: Praat's "
                   "eSpeak-based aligner (default for other languages)")
    p.add_argument("--force", action="store_true", help="align a transcript that does not fit "
                   "all the same: each word that did not fit gets a warning and a `fit` attribute")
    _add_channel_option(p)
    p.set_defaults(run=_align)


def _add_channel_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--channel", type=int, metavar="N", help="use channel N (1-based) of a "
                   "multichannel recording; default: the channels mixed, or the channel with "
                   "the most speech energy where mixing loses it (antiphase, noise on one)")


def _align(args: argparse.Namespace) -> int:
    from ruth_engine.align.command import align_outputs

    if args.languages:
        from ruth_engine.align.languages import languages

        print("\n".join(languages()))
        return EXIT_OK
    if args.audio is None or args.out is None:
        raise AlignmentError("ruth align: give a recording, a transcript and -o DIR")
    files, lines = align_outputs(args)
    write_files(Path(args.out), files)
    for line in lines:
        if line.startswith("warning: "):
            print(f"ruth: {line}", file=sys.stderr)
        else:
            print(line)
    return EXIT_OK


# -- check ------------------------------------------------------------------------------

def _add_check(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("check", help="list every problem in a markup file",
                            description="Check RUTH markup against the paper's rules and list "
                            "every problem with its line and column. Exit 2 if there are any.")
    p.add_argument("markup", help="a RUTH markup file")
    p.set_defaults(run=_check)


def _check(args: argparse.Namespace) -> int:
    try:
        markup = read_markup(args.markup)
    except MarkupError as exc:
        return _report(exc)
    problems = check_markup(markup)
    try:
        spoken_words(markup)  # what Festival could not be asked to say
    except MarkupError as exc:
        problems += exc.problems
    from ruth_engine.markup.spelling import misspelled_attributes

    for warning in misspelled_attributes(markup):
        print(f"warning: {warning}", file=sys.stderr)
    if problems:
        return _report(MarkupError(sorted(problems, key=lambda p: (p.line, p.column))))
    print(f"{args.markup}: OK: {len(markup.words)} words, {len(phrase_spans(markup))} phrases")
    return EXIT_OK


def _report(exc: MarkupError) -> int:
    for problem in exc.problems:
        print(problem, file=sys.stderr)
    n = len(exc.problems)
    print(f"{n} problem{'s' if n != 1 else ''}", file=sys.stderr)
    return EXIT_BAD_INPUT


# -- annotate ---------------------------------------------------------------------------

def _add_annotate(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("annotate", help="mark up plain text by the paper's heuristics",
                            description="Print RUTH markup for plain text: H* on content words "
                            "new to the discourse, L- after every few content words, L-L% at "
                            "sentence ends (H-H% for yes-no questions).")
    p.add_argument("text", help="the plain text (quote it)")
    p.add_argument("-o", "--out", metavar="FILE", help="write the markup here instead of printing")
    p.set_defaults(run=_annotate)


def _annotate(args: argparse.Namespace) -> int:
    from ruth_engine.annotate import annotate

    text = format_markup(annotate(args.text))
    if args.out:
        atomic_write_text(args.out, text)
        print(f"markup: {args.out}")
    else:
        sys.stdout.write(text)
    return EXIT_OK


# -- voices -----------------------------------------------------------------------------

def _add_voices(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("voices", help="list the Festival voices",
                            description="List the voices `ruth synth --voice` accepts.")
    p.set_defaults(run=_voices)


def _voices(args: argparse.Namespace) -> int:
    for voice in VOICES.values():
        state = "installed" if voice.installed else f"missing (apt-get install {voice.debian_package})"
        default = " (default)" if voice.name == DEFAULT_VOICE else ""
        print(f"{voice.name}{default}: {voice.description} [{state}]")
    return EXIT_OK


# -- still and render -------------------------------------------------------------------

def _add_still(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("still", help="render the face of a schedule at one instant",
                            description="Render the RUTH head as it is at SECONDS into the "
                            "schedule's audio, to a PNG file.")
    p.add_argument("schedule", help="a schedule.json (from ruth synth or ruth align)")
    p.add_argument("--at", type=float, required=True, metavar="SECONDS", help="time in the audio")
    p.add_argument("-o", "--out", required=True, metavar="FILE.png", help="PNG file to write")
    p.add_argument("--size", type=parse_size, default=(640, 480), help="WxH (default 640x480)")
    p.add_argument("--view", choices=VIEW_NAMES, default="front", help="camera (default front)")
    _add_animation_options(p)
    p.set_defaults(run=_still)


def _still(args: argparse.Namespace) -> int:
    from ruth_engine.animate.track import params_at
    from ruth_engine.render.offscreen import render_png

    schedule = _animated_schedule(args)
    if not 0.0 <= args.at <= schedule.duration:
        raise ScheduleError(f"--at {args.at} lies outside the schedule's audio "
                            f"(0 to {schedule.duration:.3f} s)")
    coarticulation, jogs = _animation_settings(args)
    params = params_at(schedule, args.at, coarticulation=coarticulation, jogs=jogs,
                       gaze=_gaze_settings(args))
    render_png(params, args.out, size=args.size, view=args.view)
    print(f"still: {args.out}")
    return EXIT_OK


def _add_render(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("render", help="render a schedule as video with its speech",
                            description="Render a schedule as H.264 video with its speech as "
                            "AAC audio, in sync. On error no half-written file is left behind.")
    p.add_argument("schedule", help="a schedule.json (its audio is found beside it)")
    p.add_argument("-o", "--out", required=True, metavar="FILE.mp4", help="video file to write")
    p.add_argument("--size", type=parse_size, default=(640, 480), help="WxH (default 640x480)")
    p.add_argument("--fps", type=int, default=30, help="frames per second (default 30)")
    p.add_argument("--view", choices=VIEW_NAMES, default="front", help="camera (default front)")
    _add_animation_options(p)
    p.set_defaults(run=_render)


def _render(args: argparse.Namespace) -> int:
    import time

    from ruth_engine.render.video import render_video

    if not 1 <= args.fps <= 120:
        raise ScheduleError(f"--fps {args.fps}: expected 1 to 120 frames per second")
    schedule = _animated_schedule(args)
    if schedule.duration * args.fps > MAX_VIDEO_FRAMES:  # a schedule may say any duration
        raise ScheduleError(f"{args.schedule}: {schedule.duration:g} s at {args.fps} fps is "
                            f"more than {MAX_VIDEO_FRAMES} frames; a video is rendered up to that")
    audio = Path(args.schedule).parent / schedule.audio
    started = time.monotonic()
    coarticulation, jogs = _animation_settings(args)
    info = render_video(schedule, audio, args.out, size=args.size, fps=args.fps,
                        view=args.view, progress=ProgressBar(sys.stderr),
                        coarticulation=coarticulation, jogs=jogs, gaze=_gaze_settings(args))
    took = time.monotonic() - started
    print(f"video: {info.path} ({info.frames} frames at {info.fps} fps, "
          f"{info.video_seconds:.2f} s; rendered in {took:.1f} s)")
    return EXIT_OK


def _add_animation_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--coarticulation", metavar="FILE", help="lip coarticulation settings (TOML) "
                   "laid over ruth_engine/data/coarticulation.toml")
    p.add_argument("--jogs", metavar="FILE", help="head-movement settings (TOML) laid over "
                   "ruth_engine/data/jogs.toml")
    p.add_argument("--animate", choices=("rule", "coded"), default="rule",
                   help="drive the face by RUTH's timing rules (default) or as coded: copy "
                   "synthesis from the coder's actions a schedule made from a coding carries")
    p.add_argument("--gaze", metavar="FILE", help="eye-movement settings (TOML) laid over "
                   "ruth_engine/data/gaze.toml")
    p.add_argument("--fixed-gaze", action="store_true", help="no idle saccades or fixation "
                   "shifts: the eyes hold the viewer (for controlled stimuli)")


def _animated_schedule(args: argparse.Namespace) -> Schedule:
    """The schedule file of ``args.schedule``, its actions as ``--animate`` chooses."""
    from ruth_engine.schedule.coded import animated
    from ruth_engine.schedule.io import load_schedule

    return animated(load_schedule(args.schedule), args.animate)


def _gaze_settings(args: argparse.Namespace) -> Gaze:
    from ruth_engine.animate.gaze import load_gaze

    return load_gaze(args.gaze, idle=False if args.fixed_gaze else None)


def _animation_settings(args: argparse.Namespace) -> tuple[Coarticulation, Jogs]:
    from ruth_engine.animate.settings import load_coarticulation, load_jogs

    return load_coarticulation(args.coarticulation), load_jogs(args.jogs)


class ProgressBar:
    """A one-line progress bar on a terminal; plain lines every 10% elsewhere (logs, CI)."""

    def __init__(self, stream: TextIO, what: str = "rendering", unit: str = "frames") -> None:
        self.stream = stream
        self.what, self.unit = what, unit
        self.tty = stream.isatty()
        self.last_tenth = -1

    def __call__(self, done: int, total: int) -> None:
        if self.tty:
            filled = 30 * done // total
            end = "\n" if done == total else ""
            self._write(f"\r{self.what} [{'#' * filled}{'.' * (30 - filled)}] {done}/{total} "
                        f"{self.unit}{end}")
        elif (tenth := 10 * done // total) != self.last_tenth:
            self.last_tenth = tenth
            self._write(f"{self.what}: {done}/{total} {self.unit}\n")

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()


# -- convert and template ---------------------------------------------------------------

def _add_convert(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("convert", help="convert between markup, TextGrid, EAF and schedule",
                            description="Convert IN to OUT, each a .ruth markup, a Praat "
                            ".TextGrid, an ELAN .eaf or a schedule .json, by their names. "
                            "Markup has no times: to tiers or a schedule it goes through "
                            "synthesis (the speech is written beside OUT as a .wav). What a "
                            "direction loses is printed as a warning (docs/tiers.md).")
    p.add_argument("input", metavar="IN", help="the file to convert")
    p.add_argument("output", metavar="OUT", help="the file to write")
    p.add_argument("--voice", default=DEFAULT_VOICE, choices=sorted(VOICES),
                   help=f"Festival voice when synthesis gives the times (default {DEFAULT_VOICE})")
    p.set_defaults(run=_convert)


def _convert(args: argparse.Namespace) -> int:
    from ruth_engine.tiers.commands import convert

    for warning in convert(Path(args.input), Path(args.output), args.voice):
        print(f"ruth: warning: {warning}", file=sys.stderr)
    print(f"{args.input} -> {args.output}")
    return EXIT_OK


def _add_template(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("template", help="start annotating a recording from a corpus template",
                            description="Write empty tiers of template NAME (corpora_templates/"
                            "NAME.toml, or a .toml path) spanning AUDIO, as a Praat .TextGrid "
                            "or an ELAN .eaf; or an ELAN template .etf (AUDIO optional). With "
                            "--text the words tier is filled (docs/templates.md).")
    p.add_argument("name", metavar="NAME", help="template name (e.g. ruth-coding, tobi-only)")
    p.add_argument("audio", metavar="AUDIO", nargs="?", help="the recording (WAV, FLAC, OGG)")
    p.add_argument("-o", "--out", required=True, metavar="FILE",
                   help="FILE.TextGrid, FILE.eaf or FILE.etf")
    p.add_argument("--text", help="the transcript, to fill the words tier")
    p.add_argument("--spread", choices=("even", "one"), default="even",
                   help="words in equal shares of the speech (even, default) or as one "
                   "interval over it (one)")
    p.set_defaults(run=_template)


def _template(args: argparse.Namespace) -> int:
    from ruth_engine.tiers.commands import make_template

    audio = Path(args.audio) if args.audio else None
    tierset = make_template(args.name, audio, Path(args.out), args.text, args.spread)
    print(f"{args.out}: {len(tierset.tiers)} tiers ({', '.join(tierset.names)})")
    return EXIT_OK


# -- batch ------------------------------------------------------------------------------

def _add_batch(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("batch", help="align a whole corpus of annotated recordings",
                            description="Every recording in CORPUS_DIR with an annotation of "
                            "the same name beside it (.ruth, .eaf, .TextGrid or .txt) becomes "
                            "OUT_DIR/<name>/ as `ruth align` writes it, in parallel. Failures "
                            "are reported (OUT_DIR/batch-report.json) and do not stop the rest; "
                            "finished items are skipped on the next run. Exit 1 if any failed.")
    p.add_argument("corpus", metavar="CORPUS_DIR", help="folder of recordings and annotations")
    p.add_argument("-o", "--out", required=True, metavar="OUT_DIR", help="output folder")
    p.add_argument("--jobs", type=int, default=0, metavar="N",
                   help="processes in parallel (default: one per core)")
    p.add_argument("--video", action="store_true", help="also render OUT_DIR/<name>/video.mp4")
    p.add_argument("--rules", metavar="FILE", help="a timing-rules TOML file laid over the defaults")
    p.add_argument("--export", action="append", default=[], metavar="FORMAT",
                   choices=("gltf", "arkit", "mouth-cues", "bml", "web"),
                   help="also export each item (gltf, arkit, mouth-cues, bml, web; repeatable): "
                   "OUT_DIR/<name>/ruth.glb, ruth.csv, ruth.json, ruth.xml, web/")
    p.add_argument("--compare", action="store_true", help="also write OUT_DIR/comparison.csv: "
                   "every coded facial action of the corpus against the rules' prediction "
                   "(and the measured peaks where an item has a measured.json: "
                   "OUT_DIR/<name>/measured.json, else <recording>.measured.json)")
    p.add_argument("--language", metavar="LANG", help="the recordings' language (ruth align "
                   "--languages); default English")
    _add_cluster_option(p)
    _add_channel_option(p)
    p.set_defaults(run=_batch)


def _add_cluster_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--cluster", metavar="ADDRESS", help="run the items on a Dask cluster: "
                   "'local' (a LocalCluster of --jobs worker processes here) or a scheduler's "
                   "address (tcp://host:8786); see docs/corpus-scale.md")


def _batch(args: argparse.Namespace) -> int:
    from ruth_engine.batch import REPORT, run_batch

    if args.jobs < 0:
        raise CorpusError(f"--jobs {args.jobs}: expected 0 (one per core) or more")
    if args.language:
        from ruth_engine.align.languages import resolve

        args.language = resolve(args.language)  # a bad name fails here, not in every item
    outcomes = run_batch(Path(args.corpus), Path(args.out), args.jobs, args.video,
                         Path(args.rules) if args.rules else None,
                         ProgressBar(sys.stderr, "batch", "items"),
                         language=args.language, cluster=args.cluster,
                         channel=args.channel)
    if args.export:
        from ruth_engine.batch import export_finished

        outcomes = outcomes + export_finished(Path(args.out), outcomes, args.export)
    if getattr(args, "compare", False):
        from ruth_engine.batch import write_comparison

        for line in write_comparison(Path(args.out), outcomes, Path(args.corpus)):
            print(line)
    for outcome in outcomes:
        if outcome.status == "failed":
            print(f"failed:  {outcome.name}: {outcome.message}", file=sys.stderr)
    counts = {s: sum(o.status == s for o in outcomes) for s in ("done", "skipped", "failed")}
    print(f"{counts['done']} done, {counts['skipped']} skipped (finished before), "
          f"{counts['failed']} failed; report: {Path(args.out) / REPORT}")
    return EXIT_FAILED if counts["failed"] else EXIT_OK


# -- compare ----------------------------------------------------------------------------

def _add_compare(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("compare", help="a coding's facial actions against the rules' "
                            "prediction: DIR/comparison.csv",
                            description="Time the recording by its coding (as `ruth align "
                            "--textgrid`: the coder's times kept), predict the facial actions "
                            "by the timing rules, and write DIR/comparison.csv (one row per "
                            "coded action: coded and predicted times, differences in ms), "
                            "DIR/comparison-summary.csv (per channel: count, median, IQR) and "
                            "the schedule. See docs/tiers.md.")
    p.add_argument("audio", help="the recording")
    p.add_argument("coding", help="its coding: a TextGrid or an EAF")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--rules", metavar="FILE", help="a timing-rules TOML file laid over the defaults")
    p.add_argument("--words-tier", metavar="NAME", help="the tier of words")
    p.add_argument("--measured", metavar="FILE", help="measured tracks (`ruth import-openface`'s "
                   "measured.json): adds each action's measured peak and its difference from "
                   "the coded time")
    p.set_defaults(run=_compare)


def _compare(args: argparse.Namespace) -> int:
    from ruth_engine.align.coding_files import coded_files
    from ruth_engine.compare import comparison_files, rows_of, summary_lines
    from ruth_engine.schedule.rules import load_rules

    out, coding = Path(args.out), Path(args.coding)
    files, schedule, timing = coded_files(Path(args.audio), coding, load_rules(args.rules),
                                          out, args.words_tier)
    rows = rows_of(coding.stem, schedule)
    if args.measured:
        from ruth_engine.compare import with_measured
        from ruth_engine.importers.openface import load_measured

        rows = with_measured(rows, load_measured(args.measured))
    files |= comparison_files(rows, measured=bool(args.measured))
    write_files(out, files)
    for note in timing.notes:
        print(f"note: {note}")
    for line in summary_lines(rows):
        print(line)
    print(f"comparison: {out / 'comparison.csv'} ({len(rows)} coded actions)")
    return EXIT_OK


# -- stimuli ----------------------------------------------------------------------------

def _add_stimuli(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = commands.add_parser("stimuli", help="render a stimulus set: every item in every "
                            "condition of a design, a manifest and presentation lists",
                            description="Render every item of DESIGN.toml in every "
                            "combination of its factors' levels into DIR/<item>/<condition>"
                            ".mp4, with DIR/manifest.csv and Latin-square lists in "
                            "DIR/lists/. A bad design is refused (exit 2) before anything "
                            "renders; finished videos are kept on the next run. Exit 1 if "
                            "any item failed. See docs/corpus-scale.md.")
    p.add_argument("design", metavar="DESIGN.toml", help="the design file")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--jobs", type=int, default=0, metavar="N",
                   help="processes in parallel (default: one per core)")
    _add_cluster_option(p)
    p.set_defaults(run=_stimuli)


def _stimuli(args: argparse.Namespace) -> int:
    from ruth_engine.stimuli.design import DesignError
    from ruth_engine.stimuli.run import LISTS, MANIFEST, run_stimuli

    if args.jobs < 0:
        raise CorpusError(f"--jobs {args.jobs}: expected 0 (one per core) or more")
    out = Path(args.out)
    try:
        outcome = run_stimuli(Path(args.design), out, args.jobs, args.cluster,
                              ProgressBar(sys.stderr, "stimuli", "items"))
    except DesignError as exc:  # every problem on a line of its own, as `ruth check`
        return _report(exc)
    for item, message in outcome.failures:
        print(f"failed:  {item}: {message}", file=sys.stderr)
    for item, conditions in outcome.same:
        print(f"note:    {item}: {', '.join(conditions)} are the same video (the item has "
              "no actions that these conditions tell apart)", file=sys.stderr)
    design = outcome.design
    total = len(design.items) * len(design.conditions)
    kind = "videos" if all(c.level("output") == "mp4" for c in design.conditions) else "stimuli"
    print(f"{len(design.items)} items x {len(design.conditions)} conditions = {total} {kind}: "
          f"{outcome.rendered} rendered, {outcome.skipped} kept (finished before), "
          f"{total - outcome.rendered - outcome.skipped} missing")
    print(f"manifest: {out / MANIFEST}")
    if outcome.lists:
        print(f"lists:    {out / LISTS}/ ({outcome.lists} lists)")
    elif design.lists is not None:
        print("lists:    not written: videos are missing (run again to finish them)")
    return EXIT_FAILED if outcome.failures else EXIT_OK


if __name__ == "__main__":  # python -m ruth_engine.cli, as python -m ruth_engine
    sys.exit(main())
