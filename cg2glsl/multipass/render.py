"""RetroArch's multi-pass pipeline, headless (moderngl on an EGL context).

``render_chain(ctx, chain, frames, ...)`` runs every pass of a preset over a sequence of
input frames the way RetroArch's GL driver does (gfx/drivers/gl2 and its shader backends):

* pass sizes: ``source`` scales the pass's input, ``viewport`` the final viewport,
  ``absolute`` is pixels, per axis; the factor times the size is truncated (at least 1 px);
  an unscaled pass renders at 1x its input, an unscaled last pass straight into the viewport,
  and a scaled last pass into its own framebuffer that the stock pass then draws to the
  viewport;
* framebuffers: RGBA8, RGBA32F with ``float_framebuffer``, sRGB (``GL_SRGB8_ALPHA8`` with
  ``GL_FRAMEBUFFER_SRGB`` on while drawing into it) with ``srgb_framebuffer``; textures are
  power-of-two sized by default (``texture_size="pot"``, RetroArch's GL renderer: then
  ``TextureSize`` exceeds ``InputSize`` and texture coordinates end at input/texture), or
  ``"exact"``;
* a pass's ``filter_linear``, ``wrap_mode`` and ``mipmap_input`` set how *its input* is
  sampled (the original frame for pass 0); unset filtering takes ``smooth`` (default linear);
  borders are transparent black;
* ``FrameCount`` counts frames from 0, modulo the pass's ``frame_count_mod``;
  ``FrameDirection`` is 1; ``PREV`` .. ``PREV6`` are the last seven original frames (black
  before there were any); ``Feedback`` is the previous frame's output of ``feedback_pass``;
  ``PassN`` / ``PassPrevN`` / aliases address earlier passes' outputs as RetroArch does;
  look-up textures are loaded top row first, like the input frames;
* FBO passes draw with VertexCoord (0,0)-(1,1), the last pass with the rows flipped, and the
  viewport is read back top row first; ``MVPMatrix`` is the orthographic (0,1,0,1,-1,1).

Nothing here knows which compiler produced a pass: ``programs`` gives each its names.
"""
from __future__ import annotations

import ctypes
import os
from dataclasses import dataclass, field

import numpy as np

from .chain import Chain, ChainError, LutSpec, MAX_PREV, PassSpec, parameter_values
from .programs import CannotRender, GlslPass, PassProgram, build_cgc_pass, build_glsl_pass

_TEX2D = 0x0DE1
_WRAP_S, _WRAP_T = 0x2802, 0x2803
_WRAP = {"clamp_to_border": 0x812D, "clamp_to_edge": 0x812F, "repeat": 0x2901, "mirrored_repeat": 0x8370}
_FRAMEBUFFER_SRGB = 0x8DB9
_SRGB8_ALPHA8 = 0x8C43

# ortho(0, 1, 0, 1, -1, 1), rows (Cg's floatRxC order); RetroArch uploads it column-major
MVP = np.array([[2, 0, 0, -1], [0, 2, 0, -1], [0, 0, -1, 0], [0, 0, 0, 1]], dtype=np.float32)
_QUAD = np.array([0, 0, 1, 0, 0, 1, 1, 1], dtype=np.float32)
_QUAD_FLIPPED = np.array([0, 1, 1, 1, 0, 0, 1, 0], dtype=np.float32)


def _gl():
    from ..render.gldriver import gl_library
    return gl_library()


def next_pow2(n: int) -> int:
    return 1 << max(0, int(n) - 1).bit_length()


@dataclass
class Surface:
    """A texture holding an image of ``size`` in its top-left corner (row 0 = the top)."""
    tex: object
    size: tuple
    tex_size: tuple

    @property
    def coords(self) -> np.ndarray:
        u, v = self.size[0] / self.tex_size[0], self.size[1] / self.tex_size[1]
        return np.array([0, 0, u, 0, 0, v, u, v], dtype=np.float32)


@dataclass
class ChainResult:
    image: np.ndarray                       # (H, W, 4) float32 in [0, 1], row 0 = top: last frame
    frames: list = field(default_factory=list)   # every frame's image
    passes: list = field(default_factory=list)   # (w, h) of each pass's output
    notes: list = field(default_factory=list)
    pass_images: list = field(default_factory=list)   # each pass's output in the last frame


def read_surface(s: "Surface") -> np.ndarray:
    """The image part of a pass's output texture as float (H, W, 4), row 0 = top (values as stored)."""
    tw, th = s.tex_size
    w, h = s.size
    if s.tex.dtype == "f4":
        a = np.frombuffer(s.tex.read(), dtype=np.float32).reshape(th, tw, 4)
    else:
        a = np.frombuffer(s.tex.read(), dtype=np.uint8).reshape(th, tw, 4).astype(np.float32) / 255.0
    return a[:h, :w].copy()


_lut_cache: dict = {}


def _lut_pixels(path: str) -> np.ndarray:
    """A look-up texture's RGBA pixels, row 0 = top (decoded once per file and version)."""
    from PIL import Image
    st = os.stat(path)
    key = (os.path.abspath(path), st.st_mtime_ns, st.st_size)
    if key not in _lut_cache:
        with Image.open(path) as im:
            _lut_cache[key] = np.ascontiguousarray(np.asarray(im.convert("RGBA")))
    return _lut_cache[key]


def pass_sizes(chain: Chain, source: tuple, viewport: tuple) -> list[tuple]:
    """Output size of each pass (RetroArch's scale rules; truncated, at least 1 px)."""
    out = []
    w, h = source
    last = len(chain.passes) - 1
    for i, p in enumerate(chain.passes):
        if not p.scaled:
            w, h = (viewport if i == last else (w, h))
        else:
            w = _axis(p.scale_type_x or "source", p.scale_x, w, viewport[0])
            h = _axis(p.scale_type_y or "source", p.scale_y, h, viewport[1])
        out.append((int(w), int(h)))
    return out


def _axis(kind: str, scale: float, src: int, vp: int) -> int:
    if kind == "absolute":
        return max(1, int(scale))
    base = vp if kind == "viewport" else src
    return max(1, int(scale * base))


class ChainRenderer:
    """Build the passes of ``chain`` once; ``run(frames)`` renders a frame sequence."""

    def __init__(self, ctx, chain: Chain, *, via: str = "glsl", params=None, smooth: bool = True,
                 texture_size: str = "pot", glsl_version: str = "330", program_cache=None,
                 build=None):
        if not chain.passes:
            raise ChainError(f"{chain.path}: the preset has no passes")
        self.ctx, self.chain, self.smooth = ctx, chain, smooth
        self.pot = texture_size == "pot"
        self.params = parameter_values(chain, params)
        self.notes: list[str] = []
        aliases = [p.alias for p in chain.passes if p.alias]
        self.programs: list[PassProgram] = []
        for i, p in enumerate(chain.passes):
            if build is not None:
                prog = build(i, p)
            elif via == "cgc":
                prog = build_cgc_pass(ctx, p.path, aliases, cache=program_cache)
            else:
                prog = build_glsl_pass(ctx, p.path, aliases, glsl_version, cache=program_cache)
            self.programs.append(prog)
        self._stock = None

    # ------------------------------------------------------------------ textures
    def _texture(self, size, fmt="rgba8"):
        ts = (next_pow2(size[0]), next_pow2(size[1])) if self.pot else tuple(size)
        if fmt == "float":
            tex = self.ctx.texture(ts, 4, dtype="f4")
        elif fmt == "srgb":
            tex = self.ctx.texture(ts, 4, dtype="f1", internal_format=_SRGB8_ALPHA8)
        else:
            tex = self.ctx.texture(ts, 4, dtype="f1")
        tex.write(np.zeros((ts[1], ts[0], 4), dtype="f4" if fmt == "float" else "u1").tobytes())
        return Surface(tex, tuple(size), ts)

    def _upload(self, image: np.ndarray) -> Surface:
        h, w = image.shape[:2]
        s = self._texture((w, h))
        s.tex.write(np.ascontiguousarray(image, dtype=np.uint8).tobytes(), viewport=(0, 0, w, h))
        return s

    def _sampling(self, s: Surface, linear: bool | None, wrap: str, mipmap: bool):
        import moderngl
        linear = self.smooth if linear is None else linear
        if mipmap:
            s.tex.build_mipmaps()
            mn = moderngl.LINEAR_MIPMAP_LINEAR if linear else moderngl.NEAREST_MIPMAP_NEAREST
        else:
            mn = moderngl.LINEAR if linear else moderngl.NEAREST
        s.tex.filter = (mn, moderngl.LINEAR if linear else moderngl.NEAREST)
        gl = _gl()
        gl.glActiveTexture(0x84C0 + 31)
        gl.glBindTexture(_TEX2D, s.tex.glo)
        gl.glTexParameteri(_TEX2D, _WRAP_S, _WRAP[wrap])
        gl.glTexParameteri(_TEX2D, _WRAP_T, _WRAP[wrap])
        gl.glBindTexture(_TEX2D, 0)
        gl.glActiveTexture(0x84C0)

    def _load_lut(self, lut: LutSpec) -> Surface:
        try:
            img = _lut_pixels(lut.path)
        except (OSError, ValueError) as e:
            raise ChainError(f"{self.chain.path}: look-up texture {lut.name} ({lut.path}): {e}") from None
        h, w = img.shape[:2]
        tex = self.ctx.texture((w, h), 4, np.ascontiguousarray(img).tobytes())
        s = Surface(tex, (w, h), (w, h))
        self._sampling(s, lut.linear, lut.wrap_mode, lut.mipmap)
        return s

    # ------------------------------------------------------------------ one draw
    def _draw(self, prog: PassProgram, target_fbo, out_size, src: Surface, flipped: bool, *,
              index: int, frame: int, orig: Surface, prevs, passes, feedback, luts, srgb=False):
        ctx = self.ctx
        p1 = index + 1                               # RetroArch's 1-based pass number
        unit = [1]
        binds = {0: src.tex}
        spec = self.chain.passes[index] if index < len(self.chain.passes) else None
        extra_attrs = []

        prog.set_sampler(prog.top_names("Texture"), 0)
        prog.apply_defaults()
        prog.set(prog.top_names("MVP"), MVP.T.reshape(-1) if isinstance(prog, GlslPass) else MVP.reshape(-1))
        prog.set(prog.top_names("InputSize"), src.size)
        prog.set(prog.top_names("TextureSize"), src.tex_size)
        prog.set(prog.top_names("OutputSize"), out_size)
        fc = frame
        if spec is not None and spec.frame_count_mod:
            fc %= spec.frame_count_mod
        prog.set(prog.top_names("FrameCount"), fc)
        prog.set(prog.top_names("FrameDirection"), 1)

        def bind_slot(names_per_slot, surf: Surface):
            for fld in ("Texture", "InputSize", "TextureSize", "TexCoord"):
                for slot in names_per_slot:
                    if fld == "TexCoord":
                        attrs = prog.attribute(("frame", slot))
                        if attrs:
                            extra_attrs.append((attrs[0], surf.coords))
                            break
                        continue
                    names = prog.frame_names(slot, fld)
                    if fld == "Texture":
                        if prog.first(names):
                            prog.set_sampler(names, unit[0])
                            binds[unit[0]] = surf.tex
                            unit[0] += 1
                            break
                    elif prog.set(names, surf.size if fld == "InputSize" else surf.tex_size):
                        break

        for lut, surf in luts:
            if prog.first([lut.name]):
                prog.set_sampler([lut.name], unit[0])
                binds[unit[0]] = surf.tex
                unit[0] += 1
        if spec is not None:
            bind_slot(["Orig"] + ([f"PassPrev{p1}"] if p1 > 1 else []), orig)
            if feedback is not None:
                bind_slot(["Feedback"], feedback)
            for j, surf in enumerate(passes):
                slots = [f"Pass{j + 1}", f"PassPrev{p1 - (j + 1)}"]
                if self.chain.passes[j].alias:
                    slots.append(("alias", self.chain.passes[j].alias))
                bind_slot(slots, surf)
            for k, surf in enumerate(prevs):
                bind_slot(["Prev" if k == 0 else f"Prev{k}"], surf)
            for name, value in self.params.items():
                prog.set([name], value)

        quad = _QUAD_FLIPPED if flipped else _QUAD
        content = []
        bufs = []
        lut_coords = _QUAD.copy()
        white = np.ones(16, dtype=np.float32)
        for role, data, fmt in (("vertex", quad, "2f"), ("tex", src.coords, "2f"),
                                ("color", white, "4f"), ("lut", lut_coords, "2f")):
            for name in prog.attribute(role):
                b = ctx.buffer(np.ascontiguousarray(data, dtype="f4").tobytes())
                bufs.append(b)
                content.append((b, fmt, name))
        for name, data in extra_attrs:
            b = ctx.buffer(np.ascontiguousarray(data, dtype="f4").tobytes())
            bufs.append(b)
            content.append((b, "2f", name))
        try:
            vao = ctx.vertex_array(prog.prog, content, skip_errors=True) if content else \
                ctx.vertex_array(prog.prog, [])
        except Exception as e:
            raise CannotRender(f"pass {index}: cannot bind the vertex inputs: {e}") from None
        try:
            target_fbo.use()
            ctx.viewport = (0, 0, out_size[0], out_size[1])
            ctx.disable(ctx.BLEND | ctx.DEPTH_TEST | ctx.CULL_FACE)
            gl = _gl()
            (gl.glEnable if srgb else gl.glDisable)(_FRAMEBUFFER_SRGB)
            for u, tex in binds.items():
                tex.use(u)
                gl.glBindSampler(u, 0)
            vao.render(ctx.TRIANGLE_STRIP, vertices=4)
            gl.glDisable(_FRAMEBUFFER_SRGB)
        finally:
            vao.release()
            for b in bufs:
                b.release()

    def _stock_pass(self):
        if self._stock is None:
            src = ("#if defined(VERTEX)\nin vec4 VertexCoord;\nin vec2 TexCoord;\nout vec2 tex;\n"
                   "uniform mat4 MVPMatrix;\nvoid main() { gl_Position = MVPMatrix * VertexCoord; tex = TexCoord; }\n"
                   "#elif defined(FRAGMENT)\nin vec2 tex;\nuniform sampler2D Texture;\nout vec4 color;\n"
                   "void main() { color = texture(Texture, tex); }\n#endif\n")
            from .programs import glsl_stage_source
            prog = self.ctx.program(vertex_shader=glsl_stage_source(src, "vertex"),
                                    fragment_shader=glsl_stage_source(src, "fragment"))
            self._stock = GlslPass(prog)
        return self._stock

    # ------------------------------------------------------------------ frames
    def run(self, frames, viewport: tuple) -> ChainResult:
        """Render ``frames`` ((H, W, 4) uint8, row 0 = top); returns the viewport images."""
        ctx = self.ctx
        chain = self.chain
        n = len(chain.passes)
        res = []                                # moderngl objects to release
        history: list = []                      # the last originals, newest first (own release)
        orig = None
        try:
            first = frames[0]
            src_size = (first.shape[1], first.shape[0])
            sizes = pass_sizes(chain, src_size, viewport)
            last_scaled = chain.passes[-1].scaled
            final = ctx.texture(tuple(viewport), 4, dtype="f1")
            res.append(final)
            final_fbo = ctx.framebuffer(color_attachments=[final])
            res.append(final_fbo)
            luts = [(lut, self._load_lut(lut)) for lut in chain.luts]
            res.extend(s.tex for _l, s in luts)
            outs: list = []
            fbos: list = []
            fb_pass = chain.feedback_pass
            for i, p in enumerate(chain.passes):
                if i == n - 1 and not last_scaled:
                    outs.append(None)
                    fbos.append(final_fbo)
                    continue
                fmt = "float" if p.float_framebuffer else ("srgb" if p.srgb_framebuffer else "rgba8")
                s = self._texture(sizes[i], fmt)
                res.append(s.tex)
                f = ctx.framebuffer(color_attachments=[s.tex])
                res.append(f)
                outs.append(s)
                fbos.append(f)
            feedback = None
            if fb_pass is not None and 0 <= fb_pass < n and outs[fb_pass] is not None:
                p = chain.passes[fb_pass]
                fmt = "float" if p.float_framebuffer else ("srgb" if p.srgb_framebuffer else "rgba8")
                feedback = self._texture(sizes[fb_pass], fmt)
                res.append(feedback.tex)
            black = self._upload(np.zeros_like(first))
            res.append(black.tex)
            history = [black] * (MAX_PREV - 1 + 1)
            p0 = chain.passes[0]
            images = []
            for k, img in enumerate(frames):
                orig = self._upload(img)
                for s in [orig] + history:
                    self._sampling(s, p0.filter_linear, p0.wrap_mode, p0.mipmap_input)
                for i, p in enumerate(chain.passes):
                    src = orig if i == 0 else outs[i - 1]
                    if i > 0:
                        self._sampling(src, p.filter_linear, p.wrap_mode, p.mipmap_input)
                    fbo = fbos[i]
                    fbo.use()
                    fbo.clear(0.0, 0.0, 0.0, 0.0)
                    out_size = sizes[i] if outs[i] is not None else tuple(viewport)
                    self._draw(self.programs[i], fbo, out_size, src, outs[i] is None, index=i, frame=k,
                               orig=orig, prevs=history[:MAX_PREV], passes=outs[:i], feedback=feedback,
                               luts=luts, srgb=bool(outs[i] is not None and p.srgb_framebuffer))
                if last_scaled:
                    src = outs[-1]
                    self._sampling(src, None, "clamp_to_border", False)
                    final_fbo.use()
                    final_fbo.clear(0.0, 0.0, 0.0, 0.0)
                    self._draw(self._stock_pass(), final_fbo, tuple(viewport), src, True, index=n, frame=k,
                               orig=orig, prevs=[], passes=[], feedback=None, luts=[])
                data = final_fbo.read(components=4, dtype="f1")
                image = np.frombuffer(data, dtype=np.uint8).reshape(viewport[1], viewport[0], 4)[::-1]
                images.append(image.astype(np.float32) / 255.0)
                if k == len(frames) - 1:
                    pass_images = [read_surface(s) if s is not None else images[-1] for s in outs]
                if feedback is not None:
                    # the feedback pass's output becomes next frame's Feedback: swap the two
                    cur = outs[fb_pass]
                    outs[fb_pass], feedback = feedback, cur
                    fbos[fb_pass].release()
                    fbos[fb_pass] = ctx.framebuffer(color_attachments=[outs[fb_pass].tex])
                    res.append(fbos[fb_pass])
                dropped = history[-1]
                history = [orig] + history[:-1]
                if dropped is not black and dropped not in history:
                    dropped.tex.release()
                orig = None
            return ChainResult(images[-1], images, sizes, list(self.notes), pass_images)
        finally:
            from ..render.harness import release_all
            own = {id(x): x for x in history + ([orig] if orig is not None else []) if x.tex not in res}
            for x in own.values():
                x.tex.release()
            release_all(res)


def load_frames(path: str, frames: int = 1, scroll=(0, 0)) -> list:
    """The input image (RGBA uint8, row 0 = top) for each frame, scrolled by ``scroll`` px a frame."""
    from ..render.imgdiff import ImageError, load_image
    try:
        img = load_image(path)
    except ImageError as e:
        raise ChainError(str(e)) from None
    if img.shape[2] == 1:
        img = np.repeat(img, 3, 2)
    if img.shape[2] == 3:
        img = np.concatenate([img, np.ones_like(img[..., :1])], 2)
    img8 = np.clip(np.rint(img * 255), 0, 255).astype(np.uint8)
    return [np.roll(img8, (k * scroll[1], k * scroll[0]), (0, 1)) for k in range(max(1, frames))]


def render_chain(ctx, chain: Chain, frames, viewport, **kw) -> ChainResult:
    return ChainRenderer(ctx, chain, **kw).run(frames, viewport)
