"""The acoustic model's Gaussians evaluated once per recording and reused by every later
pocketsphinx pass over it, with the same senone scores, to the bit.

The fit check decodes the same audio five to seven times (the free phone loop, the loop's
two passes, the transcript's two passes, the edit grammar), and most of each pass is the
evaluation of pocketsphinx's PTM model (docs/alignment.md, "Speed of the check"). Per 10 ms
frame, pocketsphinx 5.1.1's ``ptm_mgau.c`` does two things:

1. for each *active* codebook (42, one per base phone) and feature stream (3): the 4 best of
   its 128 Gaussians and their log densities (int32), **a function of the frame alone**
   (where no two of them tie: see :func:`top_densities`);
2. those normalised by the best over the active codebooks, clipped, mixed into the scores of
   the active senones and normalised by the best of them: this depends on the pass's search.

The first pass over a recording (:func:`decode`) runs as before, and its top 4 are kept
(their codewords, read from pocketsphinx's own buffers; their scores recomputed here with
the C code's float32 operations in its order, :func:`exact_scores`). Every later pass, of
any hooked decoder, gets step 1 from the cache and runs step 2 in pocketsphinx's own code
(its "past frame" path). The free phone loop evaluates nearly every codebook in every frame
(all 42 in 99% of frames), so it is the pass to run first (``align_checked`` does).

A pass's features must be those of the first pass: sphinx.run resets the front end before
every pass (its noise estimate otherwise carries over from the audio decoded before), and
every replayed frame's features are compared with the cached ones.

The hook is ctypes on the wheel's shared library (the Python binding exposes none of this):
the decoder's ``ps_mgau_t`` gets a vtable whose ``frame_eval`` is :meth:`_Hook.frame`. The
struct offsets are pocketsphinx 5.1.1's (:data:`PINNED`, x86-64, float features); with any
other version, or where a pointer, symbol or model size is not as expected, nothing is
hooked and every pass evaluates the model itself, as before. Codebooks the cache is not
sure of are evaluated by pocketsphinx itself in that frame.
"""

from __future__ import annotations

import ctypes
import glob
import hashlib
import os
import threading
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

PINNED = "5.1.1"  # the pocketsphinx whose struct layouts the offsets below are
N_CODEBOOKS, N_STREAMS, N_DENSITIES, STREAM_LEN, TOP_N = 42, 3, 128, 13, 4
SENSCR_SHIFT = 10  # hmm.h
MAX_NEG_ASCR = 96  # tied_mgau_common.h: the clip of a normalised density
# Units of the log base (1.0001): far more than the rounding of the C code's float32 (up to
# 15 measured on the calibration recordings) and of the float32 ranking, so that the
# ranking misses no near fifth density.
_MARGIN = 256
_MIN_INT32 = -2147483648

# Offsets (bytes, x86-64) in pocketsphinx 5.1.1's structs.
_PS_ACMOD, _PS_LMATH = 16, 40  # ps_decoder_t.acmod, .lmath
_ACMOD_MGAU = 56  # acmod_t.mgau
_MGAU_FRAME_IDX = 8  # ps_mgau_t.frame_idx
_PTM_G, _PTM_N_SEN, _PTM_SEN2CB = 24, 32, 40  # ptm_mgau_t.g, .n_sen, .sen2cb
_PTM_MAX_TOPN, _PTM_DS_RATIO, _PTM_HIST, _PTM_N_HIST = 72, 74, 80, 96
_G_MEAN, _G_VAR, _G_DET, _G_N_MGAU, _G_N_FEAT, _G_N_DENSITY, _G_FEATLEN = 0, 8, 16, 32, 36, 40, 48
_DECODER_PS = 16  # the Cython Decoder object: PyObject_HEAD, then its ps_decoder_t *

_FrameEval = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p,
                              ctypes.c_int32, ctypes.c_void_p, ctypes.c_int32, ctypes.c_int32)


@dataclass(frozen=True)
class Gaussians:
    """The model's codebooks as pocketsphinx holds them (float32, precomputed)."""
    mean: npt.NDArray[np.float32]  # (42, 3, 128, 13)
    var: npt.NDArray[np.float32]  # (42, 3, 128, 13): 1 / (2 variance), in log-base units
    det: npt.NDArray[np.float32]  # (42, 3, 128)

    def digest(self) -> str:
        h = hashlib.sha1()
        for a in (self.mean, self.var, self.det):
            h.update(a.tobytes())
        return h.hexdigest()


@dataclass(frozen=True)
class _Stream:
    """One feature stream's Gaussians, arranged for :func:`top_densities`."""
    ranking: npt.NDArray[np.float32]  # (27, 42 * 128): [x^2, x, 1] @ this = the log densities
    mean: npt.NDArray[np.float32]  # (13, 42 * 128)
    var: npt.NDArray[np.float32]  # (13, 42 * 128)
    det: npt.NDArray[np.float32]  # (42 * 128,)


def _streams(g: Gaussians) -> list[_Stream]:
    out = []
    for f in range(N_STREAMS):
        m = g.mean[:, f].reshape(-1, STREAM_LEN).astype(np.float64)  # (42 * 128, 13)
        v = g.var[:, f].reshape(-1, STREAM_LEN).astype(np.float64)
        det = g.det[:, f].reshape(-1)
        last = (v * m * m).sum(-1) - det.astype(np.float64)
        out.append(_Stream(-np.vstack([v.T, -2.0 * (v * m).T, last[None]]).astype(np.float32),
                           np.ascontiguousarray(g.mean[:, f].reshape(-1, STREAM_LEN).T),
                           np.ascontiguousarray(g.var[:, f].reshape(-1, STREAM_LEN).T), det))
    return out


@dataclass(frozen=True)
class TopDensities:
    """The 4 best densities of every codebook and stream in every frame of a recording."""
    codeword: npt.NDArray[np.int32]  # (n_frames, 42, 3, 4), best first
    score: npt.NDArray[np.int32]  # (n_frames, 42, 3, 4): the C code's int32 log density
    unsure: npt.NDArray[np.bool_]  # (n_frames, 42): not known for certain (see top_densities)

    @property
    def shifted(self) -> npt.NDArray[np.int32]:
        out: npt.NDArray[np.int32] = np.right_shift(self.score, SENSCR_SHIFT)
        return out


def exact_scores(features: npt.NDArray[np.float32], codeword: npt.NDArray[np.int32],
                 streams: list[_Stream]) -> npt.NDArray[np.int32]:
    """The log densities of ``codeword`` (n_frames, 42, 3, k) for ``features`` (n_frames, 3,
    13) as ``eval_topn`` in ptm_mgau.c computes them: float32, one dimension after
    another, truncated to int32 (the same operations in the same order, so the same bits)."""
    n, _, _, k = codeword.shape
    out = np.empty(codeword.shape, np.int32)
    book = (np.arange(N_CODEBOOKS) * N_DENSITIES)[None, :, None]
    for f, st in enumerate(streams):
        flat = codeword[:, :, f] + book  # (n, 42, k)
        d = st.det[flat]
        x = features[:, f, :]
        for j in range(STREAM_LEN):
            diff = x[:, j, None, None] - st.mean[j][flat]
            d = d - (diff * diff) * st.var[j][flat]
        out[:, :, f] = np.maximum(d, np.float32(_MIN_INT32)).astype(np.int64)
    return out


def top_densities(features: npt.NDArray[np.float32], codeword: npt.NDArray[np.int32],
                  known: npt.NDArray[np.bool_], streams: list[_Stream]) -> TopDensities:
    """The top 4 that pocketsphinx found (``codeword`` (n_frames, 42, 3, 4), best first,
    where ``known`` (n_frames, 42): the codebook was active in that pass), with their
    scores. Unsure, and left to pocketsphinx in every pass, are the codebooks not known and
    those where another pass could find a different top 4 or order: two of the 4 with equal
    scores, or a fifth density within 1 of the fourth (the C code then keeps whichever the
    previous frame's search had); and, as a check of this module, any top 4 whose scores
    are not in the C code's order. The fifth is found by ranking every density in float32
    algebra (one matrix product) and evaluating those within :data:`_MARGIN` of the fourth
    as the C code does."""
    n = len(features)
    score = exact_scores(features, codeword, streams)
    unsure = ~known | (np.diff(score, axis=-1) >= 0).any(-1).any(-1)
    for f, st in enumerate(streams):
        x = features[:, f, :]
        aug = np.hstack([x * x, x, np.ones((n, 1), np.float32)])  # (n, 27)
        approx = (aug @ st.ranking).reshape(n, N_CODEBOOKS, N_DENSITIES)  # nearly
        fourth = score[:, :, f, TOP_N - 1]  # (n, 42)
        close = approx >= (fourth - _MARGIN)[..., None]  # the top 4 and any near fifth
        rows = np.nonzero(np.count_nonzero(close, axis=-1) > TOP_N)
        if not len(rows[0]):
            continue
        close = close[rows]  # (m, 128)
        np.put_along_axis(close, codeword[rows][:, f], False, -1)
        i, k = np.nonzero(close)
        t, c = rows[0][i], rows[1][i]
        flat = c * N_DENSITIES + k
        d = st.det[flat]
        for j in range(STREAM_LEN):
            diff = x[t, j] - st.mean[j][flat]
            d = d - (diff * diff) * st.var[j][flat]
        near = np.maximum(d, np.float32(_MIN_INT32)).astype(np.int64) >= fourth[t, c] - 1
        unsure[t[near], c[near]] = True
    return TopDensities(codeword, score, unsure)


class _Recording:
    """One recording: what its first pass found (features and top 4 per frame), then the
    top densities every later pass reuses."""

    def __init__(self) -> None:
        self.features: list[bytes] = []  # per frame: (3, 13) float32
        self.codeword: list[npt.NDArray[np.int32]] = []  # per frame: (42, 3, 4)
        self.known: list[npt.NDArray[np.bool_]] = []  # per frame: (42,)
        self.top: TopDensities | None = None
        self.shifted: npt.NDArray[np.int32] | None = None  # (n_frames, 42, 3, 4)
        self.model = ""  # the Gaussians' digest the top densities were computed with
        self.failed = False


def _library() -> Any | None:
    try:
        import pocketsphinx
        from importlib.metadata import version

        if version("pocketsphinx") != PINNED:
            return None
        found = glob.glob(os.path.join(pocketsphinx.__path__[0], "_pocketsphinx*.so"))
        lib = ctypes.CDLL(found[0]) if found else None
        if lib is None or not all(hasattr(lib, s) for s in
                                  ("ptm_mgau_frame_eval", "ps_get_n_frames", "ps_get_logmath")):
            return None
        lib.ps_get_n_frames.restype = ctypes.c_int
        lib.ps_get_n_frames.argtypes = [ctypes.c_void_p]
        lib.ps_get_logmath.restype = ctypes.c_void_p
        lib.ps_get_logmath.argtypes = [ctypes.c_void_p]
        return lib
    except (ImportError, OSError, ValueError):
        return None


def _ptr(address: int) -> int:
    return ctypes.c_void_p.from_address(address).value or 0


def _i32(address: int) -> int:
    return ctypes.c_int32.from_address(address).value


def _i16(address: int) -> int:
    return ctypes.c_int16.from_address(address).value


def _floats(address: int, count: int) -> npt.NDArray[np.float32]:
    return np.frombuffer(ctypes.string_at(address, 4 * count), np.float32).copy()


class _Hook:
    """The frame_eval of one decoder's PTM model, serving passes from the shared cache."""

    def __init__(self, acmod: int, decoder: Any) -> None:
        self.decoder = decoder  # alive as long as its vtable is ours
        self.acmod = acmod
        self.mgau = mgau = _ptr(acmod + _ACMOD_MGAU)
        self.vt = _ptr(mgau)
        self.original = _FrameEval(_ptr(self.vt + 8))  # its own frame_eval (checked in share)
        # Through a lambda, so that the method looked up is the class's at each call.
        self.callback = _FrameEval(lambda *args: self.frame(*args))
        # The vtable: name, frame_eval, transform, free (only frame_eval is ours).
        self.table = (ctypes.c_void_p * 4)(_ptr(self.vt), ctypes.cast(self.callback,
                                                                       ctypes.c_void_p).value,
                                           _ptr(self.vt + 16), _ptr(self.vt + 24))
        self.frame_idx = ctypes.c_int.from_address(mgau + _MGAU_FRAME_IDX)
        self.gaussians = _gaussians(_ptr(mgau + _PTM_G))
        self.model = self.gaussians.digest()
        self.streams = _streams(self.gaussians)
        self.sen2cb = np.frombuffer(ctypes.string_at(_ptr(mgau + _PTM_SEN2CB),
                                                     _i32(mgau + _PTM_N_SEN)), np.uint8).copy()
        hist, n_hist = _ptr(mgau + _PTM_HIST), _i32(mgau + _PTM_N_HIST)
        self.slots = [self._slot(hist + 16 * i) for i in range(n_hist)]
        self.recording: _Recording | None = None
        self.replayed = self.evaluated = 0

    @staticmethod
    def _slot(entry: int) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.uint32]]:
        """One history slot's top-N block (42, 3, 4, [codeword, score]) and active bits."""
        block = _ptr(_ptr(_ptr(entry)))
        topn = np.ctypeslib.as_array(
            (ctypes.c_int32 * (N_CODEBOOKS * N_STREAMS * TOP_N * 2)).from_address(block))
        words = (N_CODEBOOKS + 31) // 32
        active = np.ctypeslib.as_array((ctypes.c_uint32 * words).from_address(_ptr(entry + 8)))
        return topn.reshape(N_CODEBOOKS, N_STREAMS, TOP_N, 2), active

    def install(self) -> None:
        ctypes.c_void_p.from_address(self.mgau).value = ctypes.addressof(self.table)

    def uninstall(self) -> None:
        ctypes.c_void_p.from_address(self.mgau).value = self.vt

    def frame(self, mgau: int, scores: int, active: int, n_active: int, feat: int, frame: int,
              compall: int) -> int:
        rec = self.recording
        if rec is None or rec.failed or compall or mgau != self.mgau:
            return int(self.original(mgau, scores, active, n_active, feat, frame, compall))
        got = b"".join(ctypes.string_at(_ptr(feat + 8 * j), 4 * STREAM_LEN)
                       for j in range(N_STREAMS))
        if rec.top is None:
            return self._record(rec, got, mgau, scores, active, n_active, feat, frame)
        if (rec.shifted is None or frame >= len(rec.shifted) or rec.model != self.model
                or got != rec.features[frame]):
            rec.failed = True  # not the audio the cache was made from: evaluate as before
            return int(self.original(mgau, scores, active, n_active, feat, frame, compall))
        senones = np.cumsum(np.frombuffer(ctypes.string_at(active, n_active), np.uint8),
                            dtype=np.int64)
        books = np.zeros(N_CODEBOOKS, bool)
        books[self.sen2cb[senones]] = True
        if rec.top.unsure[frame][books].any():
            self.evaluated += 1
            return int(self.original(mgau, scores, active, n_active, feat, frame, compall))
        shifted = rec.shifted[frame]  # (42, 3, 4)
        norm = shifted[books, :, 0].max(axis=0)  # (3,): ptm_mgau_codebook_norm
        topn, bits = self.slots[frame % len(self.slots)]
        topn[..., 0] = rec.top.codeword[frame]
        topn[..., 1] = np.minimum(MAX_NEG_ASCR, norm[None, :, None] - shifted)
        bits[:] = 0xFFFFFFFF  # the senone evaluation knocks out codebooks marked inactive
        saved = self.frame_idx.value
        self.frame_idx.value = frame + 1  # a "past frame": only the senones are evaluated
        try:
            out = int(self.original(mgau, scores, active, n_active, feat, frame, compall))
        finally:
            self.frame_idx.value = saved
        self.replayed += 1
        return out

    def _record(self, rec: _Recording, got: bytes, mgau: int, scores: int, active: int,
                n_active: int, feat: int, frame: int) -> int:
        """Evaluate as pocketsphinx does, and keep the top 4 it found and the features."""
        out = int(self.original(mgau, scores, active, n_active, feat, frame, 0))
        if frame != len(rec.features):
            rec.failed = True
            return out
        topn, bits = self.slots[frame % len(self.slots)]
        rec.features.append(got)
        rec.codeword.append(topn[..., 0].copy())
        rec.known.append(np.unpackbits(bits.view(np.uint8), bitorder="little")[:N_CODEBOOKS]
                         .astype(bool))
        return out


def _gaussians(g: int) -> Gaussians:
    n_mgau, n_feat, n_density = _i32(g + _G_N_MGAU), _i32(g + _G_N_FEAT), _i32(g + _G_N_DENSITY)
    lens = [_i32(_ptr(g + _G_FEATLEN) + 4 * j) for j in range(max(n_feat, 0))]
    if (n_mgau, n_feat, n_density, lens) != (N_CODEBOOKS, N_STREAMS, N_DENSITIES,
                                             [STREAM_LEN] * N_STREAMS):
        raise _Unsupported(f"model {n_mgau} x {n_feat} x {n_density}, streams {lens}")

    def vectors(base: int) -> npt.NDArray[np.float32]:
        out = np.empty((N_CODEBOOKS, N_STREAMS, N_DENSITIES, STREAM_LEN), np.float32)
        for c in range(N_CODEBOOKS):
            for f in range(N_STREAMS):
                first = _ptr(_ptr(_ptr(_ptr(base) + 8 * c) + 8 * f))  # [c][f][0]
                out[c, f] = _floats(first, N_DENSITIES * STREAM_LEN).reshape(N_DENSITIES, -1)
        return out

    det = np.empty((N_CODEBOOKS, N_STREAMS, N_DENSITIES), np.float32)
    for c in range(N_CODEBOOKS):
        for f in range(N_STREAMS):
            det[c, f] = _floats(_ptr(_ptr(_ptr(g + _G_DET) + 8 * c) + 8 * f), N_DENSITIES)
    return Gaussians(vectors(g + _G_MEAN), vectors(g + _G_VAR), det)


class _Unsupported(Exception):
    pass


CACHED = 2  # recordings whose top densities are kept (about 1.5 kB per frame)
_cache: OrderedDict[str, _Recording] = OrderedDict()
_hooks: dict[int, _Hook] = {}
_lock = threading.Lock()
_enabled = [os.environ.get("RUTH_SHARED_SENONES", "1") != "0"]


def enable(on: bool) -> None:
    """Share the Gaussians between passes (the default) or not (to measure the gain)."""
    _enabled[0] = on
    with _lock:
        _cache.clear()


def share(decoder: Any) -> bool:
    """Hook ``decoder`` (a pocketsphinx Decoder) so that :func:`decode` serves its passes
    from the cache; False where this pocketsphinx is not the pinned one (nothing changed).
    The hook keeps the decoder alive until :func:`forget`."""
    lib = _library()
    if lib is None:
        return False
    ps = _ptr(id(decoder) + _DECODER_PS)
    # The pointer found in the Cython object must be the decoder's: checked by two calls.
    if not ps or lib.ps_get_n_frames(ps) != decoder.n_frames():
        return False
    if lib.ps_get_logmath(ps) != _ptr(ps + _PS_LMATH):
        return False
    mgau = _ptr(_ptr(ps + _PS_ACMOD) + _ACMOD_MGAU)
    if not mgau:
        return False
    vt = _ptr(mgau)
    if _ptr(vt + 8) != ctypes.cast(lib.ptm_mgau_frame_eval, ctypes.c_void_p).value:
        return False  # not a PTM model
    if (_i16(mgau + _PTM_MAX_TOPN), _i16(mgau + _PTM_DS_RATIO)) != (TOP_N, 1):
        return False
    try:
        hook = _Hook(_ptr(ps + _PS_ACMOD), decoder)
    except _Unsupported:
        return False
    with _lock:
        _hooks[id(decoder)] = hook
    hook.install()
    return True


def forget(decoder: Any) -> None:
    """Unhook ``decoder`` (its own vtable back), so that it can be freed."""
    with _lock:
        hook = _hooks.pop(id(decoder), None)
    if hook is not None:
        hook.uninstall()


def decode(decoder: Any, pcm: bytes) -> None:
    """One pass of ``decoder`` over the whole of ``pcm`` (16 kHz, 16-bit): ``start_utt``,
    ``process_raw(pcm, full_utt=True)``, ``end_utt``. Where the decoder is hooked
    (:func:`share`), the first pass over this audio keeps the top 4 densities pocketsphinx
    found for each codebook it evaluated, and later passes reuse them. The free phone loop
    evaluates nearly every codebook in every frame, so it is the pass to run first."""
    hook = _hooks.get(id(decoder))
    rec = _recording(hashlib.sha1(pcm).hexdigest()) if hook and _enabled[0] else None
    if hook is not None:
        hook.recording = rec
    try:
        decoder.start_utt()
        decoder.process_raw(pcm, full_utt=True)
        decoder.end_utt()
    finally:
        if hook is not None:
            hook.recording = None
    if hook is not None and rec is not None and rec.top is None and not rec.failed:
        _prepare(rec, hook)


def _recording(key: str) -> _Recording:
    with _lock:
        rec = _cache.get(key)
        if rec is None:
            rec = _cache[key] = _Recording()
            while len(_cache) > CACHED:
                _cache.popitem(last=False)
        _cache.move_to_end(key)
        return rec


def _prepare(rec: _Recording, hook: _Hook) -> None:
    n = len(rec.features)
    if n == 0:
        rec.failed = True
        return
    features = np.frombuffer(b"".join(rec.features), np.float32).reshape(n, N_STREAMS,
                                                                        STREAM_LEN)
    top = top_densities(features, np.stack(rec.codeword), np.stack(rec.known), hook.streams)

    rec.shifted, rec.model, rec.top = top.shifted, hook.model, top
    rec.codeword, rec.known = [], []
