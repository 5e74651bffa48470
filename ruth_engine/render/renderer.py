"""Draw the (deformed) RUTH head into whatever moderngl framebuffer it is handed.

The only module family of the engine that imports moderngl. One ``HeadRenderer`` per
context: it uploads the static attributes once and streams positions and normals per frame.
"""

from __future__ import annotations

import moderngl
import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.deform import deform
from ruth_engine.face.model import FIELD_NAMES, HeadModel, Part, load_head
from ruth_engine.face.params import FaceParams
from ruth_engine.render import lighting, shaders
from ruth_engine.render.camera import projection, view_matrix


class HeadRenderer:
    def __init__(self, ctx: moderngl.Context, model: HeadModel | None = None) -> None:
        self.ctx = ctx
        self.model = model if model is not None else load_head()
        m = self.model
        # One program per part (shaders.fragment), each drawing its own run of the index
        # buffer: the skin first, the biggest occluder, then what lies on it or under it.
        self._progs = [ctx.program(vertex_shader=shaders.VERTEX, fragment_shader=shaders.fragment(k))
                       for k in range(shaders.PROGRAMS)]
        self._camera: tuple[str, int, int] | None = None  # the view and size last drawn
        self._pos = ctx.buffer(reserve=m.n_vertices * 12, dynamic=True)
        self._nrm = ctx.buffer(reserve=m.n_vertices * 12, dynamic=True)
        self._static = ctx.buffer(np.ascontiguousarray(m.fields, np.float32).tobytes())
        triangles, self._runs = _by_part(m)
        self._ibo = ctx.buffer(np.ascontiguousarray(triangles, np.uint32).tobytes())
        self._vaos = [ctx.vertex_array(prog, [
            (self._pos, "3f", "in_pos"),
            (self._nrm, "3f", "in_normal"),
            *_fields(self._static, prog),
        ], index_buffer=self._ibo, index_element_size=4) for prog in self._progs]
        bprog = ctx.program(vertex_shader=shaders.BACKDROP_VERTEX,
                            fragment_shader=shaders.BACKDROP_FRAGMENT)
        self._backdrop = ctx.vertex_array(bprog, [(ctx.buffer(_grid_xy().tobytes()), "2f", "in_xy")],
                                          index_buffer=ctx.buffer(_grid_triangles().tobytes()),
                                          index_element_size=4)

    @staticmethod
    def _uniform(prog: moderngl.Program, name: str) -> moderngl.Uniform:
        u = prog[name]
        assert isinstance(u, moderngl.Uniform)
        return u

    def draw_geometry(self, fbo: moderngl.Framebuffer, positions: NDArray[np.float32],
                      normals: NDArray[np.float32], view: str = "front") -> None:
        """Draw given vertex positions and normals, each (n_vertices, 3)."""
        self._pos.write(np.ascontiguousarray(positions, np.float32))
        self._nrm.write(np.ascontiguousarray(normals, np.float32))
        w, h = fbo.size
        camera = (view, w, h)
        if camera != self._camera:  # the programs keep their uniforms from frame to frame
            vm = view_matrix(view)
            view_bytes = vm.T.tobytes()
            proj_bytes = projection(w / h, view).T.tobytes()
            lights = {"u_key": lighting.key_light(vm).tobytes(), "u_crown": lighting.crown(vm).tobytes()}
            for prog in self._progs:
                self._uniform(prog, "u_view").write(view_bytes)
                self._uniform(prog, "u_proj").write(proj_bytes)
                for name, value in lights.items():
                    if name in prog:  # a part's program may compile a light out
                        self._uniform(prog, name).write(value)
            self._camera = camera
        fbo.use()
        self.ctx.viewport = (0, 0, w, h)
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        # The head first, back faces culled (every part is wound outward), then the backdrop
        # at the far plane: the depth test drops its hidden pixels before they are shaded.
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        for program, first, count in self._runs:
            self._vaos[program].render(moderngl.TRIANGLES, vertices=count, first=first)
        self.ctx.disable(moderngl.CULL_FACE)
        self._backdrop.render(moderngl.TRIANGLES)

    def draw(self, fbo: moderngl.Framebuffer, params: FaceParams | None = None,
             view: str = "front") -> None:
        """Deform the head by ``params`` (neutral when None) and draw it into ``fbo``."""
        pos, nrm = deform(self.model, params if params is not None else FaceParams())
        self.draw_geometry(fbo, pos, nrm, view)


def _fields(static: moderngl.Buffer,
            prog: moderngl.Program) -> list[tuple[moderngl.Buffer, str, *tuple[str, ...]]]:
    """The static fields' buffer content for ``prog``: the field attributes it reads, the
    others skipped (a part's shader compiles out the fields it does not use)."""
    names = [a for a in ("in_f0", "in_f1") if a in prog]
    if not names:
        return []
    fmt = " ".join("4f" if a in prog else "16x" for a in ("in_f0", "in_f1"))
    return [(static, fmt, *names)]


def _grid_xy() -> NDArray[np.float32]:
    """Clip-space vertices of the backdrop grid, row-major, (rows * cols, 2)."""
    cols, rows = shaders.BACKDROP_GRID
    x, y = np.meshgrid(np.linspace(-1, 1, cols), np.linspace(-1, 1, rows))
    return np.ascontiguousarray(np.stack([x.ravel(), y.ravel()], 1), np.float32)


def _grid_triangles() -> NDArray[np.uint32]:
    cols, rows = shaders.BACKDROP_GRID
    r, c = np.meshgrid(np.arange(rows - 1), np.arange(cols - 1), indexing="ij")
    a = (r * cols + c).ravel()
    quads = np.stack([a, a + 1, a + cols, a + 1, a + cols + 1, a + cols], 1)
    return np.ascontiguousarray(quads.reshape(-1), np.uint32)


# The order the parts are drawn in: skin (its hair last), then what lies on it (brows) or
# shows through it; each entry a program of shaders.fragment.
DRAW_ORDER = (int(Part.SKIN), shaders.HAIR_PROGRAM, int(Part.BROW), int(Part.LID), int(Part.EYE),
              int(Part.TEETH), int(Part.TONGUE))
HAIR_REACH = -0.01  # a skin triangle with a vertex's hair field above this is drawn as hair


def _programs(m: HeadModel, triangles: NDArray[np.uint32]) -> NDArray[np.int64]:
    """The program each triangle is drawn with: its part's, or the hair's for the skin's
    triangles that the hair's colour reaches (none of which the lips', the mouth's or the
    clothes' colour reaches: the hair's program has no terms for those)."""
    program = m.part[triangles[:, 0]].astype(np.int64)
    hair_field = m.fields[:, FIELD_NAMES.index("hair")]
    hair = (program == int(Part.SKIN)) & (hair_field[triangles].max(axis=1) > HAIR_REACH)
    program[hair] = shaders.HAIR_PROGRAM
    return program


def _by_part(m: HeadModel) -> tuple[NDArray[np.uint32], list[tuple[int, int, int]]]:
    """The triangles grouped by program in DRAW_ORDER, front to back within each, and each
    group's (program, first index, index count)."""
    ordered = _front_to_back(m)
    program = _programs(m, ordered)
    groups, runs, first = [], [], 0
    for p in DRAW_ORDER:
        tris = ordered[program == p]
        if len(tris):
            groups.append(tris)
            runs.append((p, first, 3 * len(tris)))
            first += 3 * len(tris)
    return np.concatenate(groups), runs


def _front_to_back(m: HeadModel) -> NDArray[np.uint32]:
    """Triangles nearest the face first (by rest-pose depth along +z), so that in the usual
    views the depth test rejects hidden fragments (mouth lining, lids under the skin, the far
    side of the head) before they are shaded."""
    z = m.positions[m.triangles].mean(axis=1)[:, 2]
    out: NDArray[np.uint32] = m.triangles[np.argsort(-z, kind="stable")]
    return out
