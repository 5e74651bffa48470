"""Mutation fuzzing of every file the engine and the workbench read: "result or clean error".

Seven kinds of file, each from real seeds mutated by a seeded mutator (the same seed gives
the same files): RUTH markup, TextGrids, EAFs, ``.ruthwb`` documents, recovery files, audio
headers and schedule JSON. Each mutated file goes through the entry point a user's command
uses, in this process (so that 10,000 of each are quick):

- markup: ``ruth check FILE`` (``ruth_engine.cli.main``);
- TextGrid / EAF: ``ruth convert FILE OUT.eaf`` / ``OUT.TextGrid``;
- ``.ruthwb`` and recovery files: ``workbench.docfile.load_document`` (what File > Open and
  the recovery offer read);
- audio: ``ruth_engine.audio.read_audio_noted`` (what align, batch, render and the
  workbench read);
- schedule JSON: ``load_schedule`` and the face at its middle (what ``ruth still`` does).

Each case must give a result or a clean error: exit 0 or 2 (a domain error for the library
entry points), never an exception of another kind or "internal error"; finish within
:data:`LIMIT_S` (a SIGALRM timer); and leave no partial output (after an error the output
folder is empty; after a success it holds only the output, which reads back). A payload
(``$(touch PWNED)``, backticks, Scheme ``system`` calls) must never have run.

``python tests/fuzz/fuzzing.py --n 10000`` (``make fuzz``) prints a line of counts per kind
and exits 1 if any case failed; ``tests/fuzz/test_fuzz_quick.py`` runs a few of each.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import signal
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import soundfile

ROOT = Path(__file__).resolve().parents[2]
LIMIT_S = 10.0
PAYLOAD = "PWNED"

NUMBERS = ["9" * 5000, "1" + "0" * 4400, "1e999", "-1e999", "NaN", "nan", "Infinity",
           "-Infinity", "-0", "0", "-1", "\u00b3", "\u0661\u0662\u0663", "1_000", "0x10",
           "1e-400", "4294967296", "18446744073709551616", "1.7976931348623157e309", ".",
           "-", "+", "00000000000000000000001", "2147483648", "3.14", "1e15", "-5e-324"]
TOKENS = ['"', "\\", "(", ")", "((", "))", "[", "]", "{", "}", "<", ">", "&", ";", ",", ":",
          "\n", "\r", "\t", "\x00", "\x1b", "\ufeff", "\u202e", "\u00fc", "\U0001f600", "\u0301",
          f"$(touch {PAYLOAD})", f"`touch {PAYLOAD}`", f'(system "touch {PAYLOAD}")',
          "'", '""', ":accent", '(accent "H*")', '(tone "L-L%")', '(acent "H*")',
          '(brow "1+2")', '(jog "D*")', '(register "HL")', "x" * 5000, "<TIER>", "</TIER>",
          '<!DOCTYPE a [<!ENTITY e "x">]>', "&e;", "&#xFFFF;", "&#0;", "<![CDATA[", "]]>",
          "<?xml?>", 'SYSTEM "file:///etc/passwd"', "../../../../etc/passwd", "/dev/zero",
          "null", "true", "[]", "{}", '"item []:"', "<exists>", "<absent>", "intervals [1]:"]
DEEP = ["(" * 20000, "[" * 20000, "{\"a\":" * 20000, "<a>" * 20000]


class Timeout(BaseException):  # not caught by the CLI's "internal error" net
    pass


@dataclass
class Counts:
    kind: str
    cases: int = 0
    results: int = 0  # read, converted, loaded
    clean_errors: int = 0
    tracebacks: int = 0
    hangs: int = 0
    partial_outputs: int = 0
    slowest_s: float = 0.0
    slowest_case: int = -1
    slowest_cpu_s: float = 0.0  # CPU time: what a loaded machine does not inflate
    examples: list[str] = field(default_factory=list)

    @property
    def failed(self) -> int:
        return self.tracebacks + self.hangs + self.partial_outputs

    def line(self) -> str:
        return (f"{self.kind:10s} {self.cases:6d} cases: {self.results} results, "
                f"{self.clean_errors} clean errors; {self.tracebacks} tracebacks, "
                f"{self.hangs} hangs, {self.partial_outputs} partial outputs; slowest "
                f"{self.slowest_s:.2f} s (case {self.slowest_case}), most CPU {self.slowest_cpu_s:.2f} s")


# -- mutation ---------------------------------------------------------------------------

def mutate_text(text: str, rng: random.Random, extra: list[str] = []) -> str:
    """``text`` with 1 to 4 random hostile edits."""
    for _ in range(rng.randint(1, 4)):
        if not text:
            text = rng.choice(TOKENS)
        at, end = sorted(rng.randrange(len(text) + 1) for _ in range(2))
        # huge inserts (nesting 20,000 deep) in about one edit in 16: they are the slow cases
        choice = rng.randrange(9) if rng.random() < 0.9 else rng.choice([6, 8])
        if choice == 0:
            text = text[:at] + rng.choice(TOKENS + extra) + text[at:]
        elif choice == 1:
            text = _replace_number(text, rng)
        elif choice == 2:
            text = text[:at] + text[end:]
        elif choice == 3:
            text = text[:end] + text[at:end] + text[end:]
        elif choice == 4:
            text = text[:at]
        elif choice == 5:
            text = text[:at] + chr(rng.choice([rng.randrange(32, 127), rng.randrange(0x80, 0x800),
                                               rng.randrange(0x800, 0xD800)])) + text[at + 1:]
        elif choice == 6:
            depth = rng.choice([2, 50, 1000, 1000, 20000])
            opener = rng.choice(["(", "[", "{\"k\":", "<a>"])
            closer = {"(": ")", "[": "]", "{\"k\":": "}", "<a>": "</a>"}[opener]
            text = text[:at] + opener * depth + text[at:end] + closer * depth + text[end:]
        elif choice == 7:
            lines = text.split("\n")
            i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
        elif choice == 8 and rng.random() < 0.5:
            text = text[:at] + rng.choice(DEEP) + text[at:]
        elif choice == 8:
            text = text[:at] + rng.choice(TOKENS + extra) * rng.randrange(2, 200) + text[at:]
        else:
            text = text[:at] + rng.choice(extra or TOKENS) + text[end:]
    return text


def _replace_number(text: str, rng: random.Random) -> str:
    import re

    found = list(re.finditer(r"-?\d+(?:\.\d+)?(?:e-?\d+)?", text))
    if not found:
        return text + rng.choice(NUMBERS)
    m = rng.choice(found)
    return text[:m.start()] + rng.choice(NUMBERS) + text[m.end():]


def mutate_json(text: str, rng: random.Random) -> str:
    """Half the time text edits; else a value deep in the document swapped for a hostile one."""
    if rng.random() < 0.5:
        return mutate_text(text, rng)
    data = json.loads(text)
    paths = list(_json_paths(data, ()))
    path = rng.choice(paths)
    marker = "__HOSTILE__"
    value = rng.choice([marker, None, True, -1, 0, 1e308, -1e308, float("inf"), float("nan"),
                        "", "x" * 10000, [], {}, [[[]]], {"a": {}}, "../../../../etc/passwd",
                        f"$(touch {PAYLOAD})", 2 ** 63, -2 ** 63, 0.5, "H*", "ü\n", "a\x00b",
                        "/", "."])
    data = _set(data, path, value)
    dumped = json.dumps(data, ensure_ascii=rng.random() < 0.5)
    if marker in dumped:
        dumped = dumped.replace(f'"{marker}"', rng.choice(NUMBERS[:6] + DEEP[1:3] + ["[" * 5000
                                                                                     + "]" * 5000]))
    return dumped


def _json_paths(data: object, path: tuple[object, ...]) -> Iterator[tuple[object, ...]]:
    yield path
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _json_paths(value, path + (key,))
    elif isinstance(data, list):
        for i, value in enumerate(data[:20]):
            yield from _json_paths(value, path + (i,))


def _set(data: object, path: tuple[object, ...], value: object) -> object:
    if not path:
        return value
    container = data
    for key in path[:-1]:
        container = container[key]  # type: ignore[index]
    container[path[-1]] = value  # type: ignore[index]
    return data


def mutate_audio(data: bytes, rng: random.Random) -> bytes:
    """A WAV/FLAC with its header bytes, sizes or samples made hostile."""
    buf = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        choice = rng.randrange(6)
        if choice == 0:  # a random header byte
            buf[rng.randrange(min(64, len(buf)))] = rng.randrange(256)
        elif choice == 1:  # a 32-bit header field set to an extreme
            at = rng.randrange(0, max(1, min(60, len(buf) - 4)))
            buf[at:at + 4] = rng.choice([0, 1, 0xFFFFFFFF, 0x7FFFFFFF, 0x80000000, 44, 8,
                                         rng.randrange(2 ** 32)]).to_bytes(4, "little")
        elif choice == 2:  # a 16-bit field (channels, bits, format)
            at = rng.randrange(0, max(1, min(62, len(buf) - 2)))
            buf[at:at + 2] = rng.choice([0, 1, 2, 3, 0xFFFF, 0xFFFE, 64, 255]).to_bytes(2, "little")
        elif choice == 3:
            del buf[rng.randrange(len(buf)):]
        elif choice == 4:  # NaN or infinity among float samples
            at = rng.randrange(44, max(45, len(buf) - 4)) & ~3
            buf[at:at + 4] = rng.choice([b"\x00\x00\xc0\x7f", b"\x00\x00\x80\x7f",
                                         b"\x00\x00\x80\xff"])
        else:
            buf += bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64)))
    return bytes(buf)


# -- seeds --------------------------------------------------------------------------------

def seeds(kind: str) -> list[bytes]:
    if kind == "markup":
        texts = [p.read_text("utf-8") for p in [ROOT / "examples" / "figure6.ruth",
                                                *sorted((ROOT / "tests/golden/markup").glob("*.ruth")),
                                                ROOT / "tests/golden/markup/bad_markup.txt"]]
        return [t.encode("utf-8") for t in texts]
    if kind == "textgrid":
        return [p.read_bytes() for p in sorted((ROOT / "tests/fixtures/recordings").glob("*.TextGrid"))]
    if kind == "eaf":
        from ruth_engine.tiers.eaf import eaf_text
        from ruth_engine.tiers.textgrid import load_textgrid

        return [eaf_text(load_textgrid(p), date="2026-01-01T00:00:00Z").encode("utf-8")
                for p in sorted((ROOT / "tests/fixtures/recordings").glob("*.TextGrid"))]
    if kind in ("ruthwb", "recovery"):
        from ruth_engine.markup.reader import read_markup
        from workbench.docfile import Media, WorkbenchFile, document_text

        markup = read_markup(ROOT / "examples" / "figure6.ruth")
        base = Path("/fuzz/doc.ruthwb")
        docs = [WorkbenchFile(markup),
                WorkbenchFile(markup, Media(mode="recording", recording=Path("/fuzz/take.wav"),
                                            footage=Path("/fuzz/take.mp4"),
                                            footage_offset_s=0.25),
                              {"zoom": 2.5, "grid": True, "name": "x", "none": None})]
        if kind == "recovery":
            docs = [WorkbenchFile(d.markup, d.media, d.settings, recovery_of=base) for d in docs]
        return [document_text(d, base).encode("utf-8") for d in docs]
    if kind == "audio":
        rate = 16000
        t = np.arange(rate // 5) / rate
        tone = (0.3 * np.sin(2 * np.pi * 220 * t)).astype(np.float32)
        out = []
        for frames, fmt, subtype in ((tone, "WAV", "PCM_16"), (tone, "WAV", "FLOAT"),
                                     (np.stack([tone, -tone], 1), "WAV", "PCM_24"),
                                     (tone, "FLAC", "PCM_16")):
            buf = io.BytesIO()
            soundfile.write(buf, frames, rate, format=fmt, subtype=subtype)
            out.append(buf.getvalue())
        return out
    if kind == "schedule":
        return [p.read_bytes() for p in sorted((ROOT / "tests/golden/schedule").glob("*.json"))]
    raise ValueError(kind)


SUFFIX = {"markup": ".ruth", "textgrid": ".TextGrid", "eaf": ".eaf", "ruthwb": ".ruthwb",
          "recovery": ".recovery.ruthwb", "audio": ".wav", "schedule": ".json"}
KINDS = tuple(SUFFIX)


def mutant(kind: str, seed: bytes, rng: random.Random) -> bytes:
    if kind == "audio":
        return mutate_audio(seed, rng)
    text = seed.decode("utf-8")
    if kind in ("ruthwb", "recovery", "schedule"):
        new = mutate_json(text, rng)
    elif kind == "eaf":
        new = mutate_text(text, rng, extra=['TIME_VALUE="' + rng.choice(NUMBERS) + '"',
                                            '<!DOCTYPE a [<!ENTITY b "&c;&c;"><!ENTITY c "x">]>'])
    else:
        new = mutate_text(text, rng)
    data = new.encode("utf-8", "surrogatepass")
    if rng.random() < 0.05:  # not UTF-8 at all
        at = rng.randrange(len(data) + 1)
        data = data[:at] + bytes([rng.choice([0x80, 0xC3, 0xFF, 0xFE, 0x00])]) + data[at:]
    return data


# -- running ------------------------------------------------------------------------------

def _cli(argv: list[str]) -> tuple[int, str]:
    from ruth_engine.cli import main

    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse
            code = exc.code if isinstance(exc.code, int) else 2
    return code, err.getvalue()


def _check_cli(code: int, err: str) -> bool:
    """True for a result, False for a clean error; AssertionError for anything else."""
    if code not in (0, 2) or "internal error" in err or "Traceback" in err:
        raise AssertionError(f"exit {code}: {err.strip()[-300:]}")
    return code == 0


def run_case(kind: str, path: Path, out_dir: Path) -> bool:
    """One mutated file through its entry point: True result, False clean error."""
    if kind == "markup":
        return _check_cli(*_cli(["check", str(path)]))
    if kind in ("textgrid", "eaf"):
        out = out_dir / ("out.eaf" if kind == "textgrid" else "out.TextGrid")
        ok = _check_cli(*_cli(["convert", str(path), str(out)]))
        _check_outputs(out_dir, [out] if ok else [])
        if ok:  # what was written reads back
            from ruth_engine.tiers.eaf import load_eaf
            from ruth_engine.tiers.textgrid import load_textgrid

            (load_eaf if kind == "textgrid" else load_textgrid)(out)
            out.unlink()
        return ok
    if kind in ("ruthwb", "recovery"):
        from workbench.docfile import DocumentFileError, load_document

        try:
            load_document(path)
        except DocumentFileError:
            return False
        return True
    if kind == "audio":
        from ruth_engine.audio import AudioError, read_audio_noted

        try:
            samples, rate, _ = read_audio_noted(path)
        except AudioError:
            return False
        assert np.isfinite(samples).all() and rate > 0
        return True
    if kind == "schedule":
        from ruth_engine.animate.errors import AnimationError
        from ruth_engine.animate.track import params_at
        from ruth_engine.errors import ScheduleError
        from ruth_engine.schedule.io import load_schedule

        try:
            schedule = load_schedule(path)
        except ScheduleError:
            return False
        try:  # what `ruth still` does next (exit 2 for an AnimationError)
            params_at(schedule, schedule.duration / 2)
        except AnimationError:
            return False
        return True
    raise ValueError(kind)


def _check_outputs(out_dir: Path, expected: list[Path]) -> None:
    left = sorted(p for p in out_dir.iterdir())
    if left != sorted(expected):
        for p in left:
            if p not in expected:
                p.unlink()
        raise PartialOutput(f"left in the output folder: {[p.name for p in left]}")


class PartialOutput(AssertionError):
    pass


def _alarm(signum: int, frame: object) -> None:
    raise Timeout()


def fuzz_kind(kind: str, n: int, seed: int, work: Path, keep: Path | None = None) -> Counts:
    counts = Counts(kind)
    sources = seeds(kind)
    rng = random.Random(f"{seed}-{kind}")
    case_dir, out_dir = work / "in", work / "out"
    case_dir.mkdir(parents=True, exist_ok=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    if keep is not None:
        keep.mkdir(parents=True, exist_ok=True)
    previous = signal.signal(signal.SIGALRM, _alarm)
    try:
        for i in range(n):
            data = mutant(kind, rng.choice(sources), rng)
            path = case_dir / f"case {i} $(x) -dash ü{SUFFIX[kind]}"
            path.write_bytes(data)
            counts.cases += 1
            started, cpu = time.monotonic(), time.process_time()
            signal.setitimer(signal.ITIMER_REAL, LIMIT_S)
            try:
                if run_case(kind, path, out_dir):
                    counts.results += 1
                else:
                    counts.clean_errors += 1
            except Timeout:
                counts.hangs += 1
                _keep(counts, keep, kind, i, data, "hang")
            except PartialOutput as exc:
                counts.partial_outputs += 1
                _keep(counts, keep, kind, i, data, str(exc))
            except BaseException as exc:  # noqa: BLE001 - every other escape is a failure
                if isinstance(exc, KeyboardInterrupt):
                    raise
                counts.tracebacks += 1
                _keep(counts, keep, kind, i, data, f"{type(exc).__name__}: {str(exc)[:300]}")
            finally:
                signal.setitimer(signal.ITIMER_REAL, 0)
            took = time.monotonic() - started
            counts.slowest_cpu_s = max(counts.slowest_cpu_s, time.process_time() - cpu)
            if took > counts.slowest_s:
                counts.slowest_s, counts.slowest_case = took, i
                if keep is not None and took > LIMIT_S / 4:
                    (keep / f"slow-{kind}-{i}{SUFFIX[kind]}").write_bytes(data)
            for p in out_dir.iterdir():  # a late file would count against the next case
                p.unlink()
            path.unlink()
    finally:
        signal.signal(signal.SIGALRM, previous)
    return counts


def _keep(counts: Counts, keep: Path | None, kind: str, i: int, data: bytes, why: str) -> None:
    if keep is not None:
        keep.mkdir(parents=True, exist_ok=True)
    if len(counts.examples) < 5:
        counts.examples.append(f"case {i}: {why}")
    if keep is not None:
        keep.mkdir(parents=True, exist_ok=True)
        (keep / f"{kind}-{i}{SUFFIX[kind]}").write_bytes(data)


def payload_ran(*folders: Path) -> list[Path]:
    return [p for f in folders if f.exists() for p in f.rglob(PAYLOAD)]


def fuzz(n: int, seed: int = 1, kinds: tuple[str, ...] = KINDS,
         keep: Path | None = None, report: Callable[[str], None] = print) -> list[Counts]:
    base = Path("/dev/shm") if os.access("/dev/shm", os.W_OK) else None  # fsync is free there
    results = []
    with tempfile.TemporaryDirectory(prefix="ruth-fuzz-", dir=base) as tmp:
        cwd = os.getcwd()
        os.chdir(tmp)  # a payload that ran would leave PWNED here
        try:
            for kind in kinds:
                counts = fuzz_kind(kind, n, seed, Path(tmp) / kind, keep)
                results.append(counts)
                report(counts.line())
                for example in counts.examples:
                    report(f"           {example}")
        finally:
            os.chdir(cwd)
        ran = payload_ran(Path(tmp), Path(cwd))
        report(f"payloads executed: {len(ran)}")
        if ran:
            results.append(Counts("payload", cases=len(ran), tracebacks=len(ran)))
    return results


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--n", type=int, default=10000, help="mutated files of each kind")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--kinds", default=",".join(KINDS), help=f"comma-separated: {','.join(KINDS)}")
    p.add_argument("--keep", type=Path, help="save every failing file in this folder")
    args = p.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    started = time.monotonic()
    results = fuzz(args.n, args.seed, tuple(args.kinds.split(",")), args.keep,
                   report=lambda line: print(line, flush=True))
    failed = sum(c.failed for c in results)
    total = sum(c.cases for c in results if c.kind != "payload")
    print(f"{total} files in {time.monotonic() - started:.0f} s: {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
