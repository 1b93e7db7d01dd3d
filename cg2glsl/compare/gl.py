"""A small OpenGL driver for comparisons: both compilers' GLSL runs through the same code.

moderngl compiles, binds uniforms and attributes and reads back; textures are made with
raw GL calls (ctypes) because moderngl has no 1D or rectangle textures and cgc's output
uses them. Nothing here knows which compiler produced a program.
"""
from __future__ import annotations

import ctypes
import re
from dataclasses import dataclass

import numpy as np

from ..render.gldriver import (gl_library, members_of, output_widths, resolve_member, stage_uniform, stage_value,  # noqa: F401
                               varying_layout, write_staged)
from . import inputs
from .iface import Interface

# GL enums
_T1D, _T2D, _T3D, _TCUBE, _TRECT, _T2DA, _T1DA = 0x0DE0, 0x0DE1, 0x806F, 0x8513, 0x84F5, 0x8C1A, 0x8C18
_CUBE_POS_X = 0x8515
_RGBA8, _RGBA, _UBYTE, _RGBA32F, _FLOAT = 0x8058, 0x1908, 0x1401, 0x8814, 0x1406
_DEPTH32F, _DEPTH = 0x8CAC, 0x1902
_MIN, _MAG, _WS, _WT, _WR = 0x2801, 0x2800, 0x2802, 0x2803, 0x8072
_LINEAR, _NEAREST, _REPEAT, _CLAMP = 0x2601, 0x2600, 0x2901, 0x812F
_CMP_MODE, _CMP_REF, _CMP_FUNC, _LEQUAL = 0x884C, 0x884E, 0x884D, 0x0203
_TEXTURE0, _UNPACK_ALIGNMENT = 0x84C0, 0x0CF5

def _lib():
    return gl_library()


class CannotRun(Exception):
    """The programs cannot be driven (unsupported sampler, shader build failure ...)."""


_GLTYPE_KIND = {"sampler1D": "1D", "sampler2D": "2D", "sampler3D": "3D", "samplerCube": "CUBE",
                "sampler2DRect": "RECT", "sampler2DArray": "2DARRAY", "sampler1DArray": "1DARRAY",
                "sampler2DShadow": "2DSHADOW", "sampler1DShadow": "1DSHADOW",
                "sampler2DRectShadow": "RECTSHADOW", "sampler2DArrayShadow": "2DARRAYSHADOW"}


def sampler_kind(gltype: str) -> str:
    k = _GLTYPE_KIND.get(gltype)
    if k is None:
        raise CannotRun(f"GLSL sampler type {gltype or '(unknown)'} is not supported by the comparison driver")
    return k


def make_texture(data: np.ndarray, kind: str, *, filter: str = "linear", wrap: str = "repeat") -> int:
    """Raw GL texture of `kind` from `data` (uint8 normalized or float32); returns its name."""
    gl = _lib()
    tex = ctypes.c_uint(0)
    gl.glGenTextures(1, ctypes.byref(tex))
    shadow = kind.endswith("SHADOW")
    base = kind[:-6] if shadow else kind
    target = {"1D": _T1D, "2D": _T2D, "3D": _T3D, "CUBE": _TCUBE, "RECT": _TRECT, "2DARRAY": _T2DA,
              "1DARRAY": _T1DA}[base]
    gl.glActiveTexture(_TEXTURE0 + 31)
    gl.glBindTexture(target, tex)
    gl.glPixelStorei(_UNPACK_ALIGNMENT, 1)
    data = np.ascontiguousarray(data)
    if shadow:
        data = np.ascontiguousarray(data, dtype=np.float32)
        ifmt, fmt, typ = _DEPTH32F, _DEPTH, _FLOAT
    elif data.dtype == np.uint8:
        ifmt, fmt, typ = _RGBA8, _RGBA, _UBYTE
    else:
        data = np.ascontiguousarray(data, dtype=np.float32)
        ifmt, fmt, typ = _RGBA32F, _RGBA, _FLOAT
    ptr = data.ctypes.data_as(ctypes.c_void_p)
    if base == "1D":
        gl.glTexImage1D(target, 0, ifmt, data.shape[0], 0, fmt, typ, ptr)
    elif base in ("2D", "RECT", "1DARRAY"):
        gl.glTexImage2D(target, 0, ifmt, data.shape[1], data.shape[0], 0, fmt, typ, ptr)
    elif base in ("3D", "2DARRAY"):
        gl.glTexImage3D(target, 0, ifmt, data.shape[2], data.shape[1], data.shape[0], 0, fmt, typ, ptr)
    elif base == "CUBE":
        for f in range(6):
            face = np.ascontiguousarray(data[f])
            gl.glTexImage2D(_CUBE_POS_X + f, 0, ifmt, face.shape[1], face.shape[0], 0, fmt, typ,
                            face.ctypes.data_as(ctypes.c_void_p))
    f = _NEAREST if (filter == "nearest" or shadow) else _LINEAR
    gl.glTexParameteri(target, _MIN, f)
    gl.glTexParameteri(target, _MAG, f)
    if filter == "mipmap" and base != "RECT":
        gl.glGenerateMipmap(target)
        gl.glTexParameteri(target, _MIN, 0x2703)      # LINEAR_MIPMAP_LINEAR
    w = _REPEAT if (wrap == "repeat" and base not in ("RECT", "CUBE")) else _CLAMP
    for p in (_WS, _WT, _WR):
        gl.glTexParameteri(target, p, w)
    if shadow:
        gl.glTexParameteri(target, _CMP_MODE, _CMP_REF)
        gl.glTexParameteri(target, _CMP_FUNC, _LEQUAL)
    gl.glBindTexture(target, 0)
    return tex.value, target


def delete_textures(texs):
    gl = _lib()
    for name, _t in texs:
        t = ctypes.c_uint(name)
        gl.glDeleteTextures(1, ctypes.byref(t))


def bind_textures(units):
    gl = _lib()
    for unit, (name, target) in units.items():
        gl.glActiveTexture(_TEXTURE0 + unit)
        gl.glBindTexture(target, name)
        gl.glBindSampler(unit, 0)
    gl.glActiveTexture(_TEXTURE0)


def bind_uniforms(prog, it: Interface, values=None, textures=None):
    """Write every uniform leaf; returns {unit: texture} to bind. `values`/`textures`: overrides by Cg name."""
    values = values or {}
    textures = textures or {}
    members = members_of(prog)
    bufs = {}
    for u in it.uniforms:
        val = values.get(u.cgname)
        if val is None:
            val = inputs.uniform_value(u.cgname, u.cgtype)
        stage_uniform(bufs, members, u.glsl, val, u.rows)
    write_staged(bufs)
    units = {}
    made = []
    unit = 0
    for s in it.samplers:
        mem = members.get(s.glsl)
        if mem is None:
            continue
        kind = sampler_kind(s.gltype)
        if s.cgname in textures:
            data, filt = textures[s.cgname]
        else:
            data_kind = "SHADOW" if kind.endswith("SHADOW") else kind
            data = inputs.texture_data(s.cgname, data_kind)
            filt = "linear"
        tex = make_texture(data, kind, filter=filt)
        made.append(tex)
        units[unit] = tex
        mem.value = unit
        unit += 1
    return units, made


_CONV = {1: ".x", 2: ".xy", 3: ".xyz", 4: ""}


def _vs_header(it: Interface) -> tuple[list, bool, object]:
    """The vertex shader's head lines, whether it has in/out, and the target: the fragment
    program's own target from its reflection (ES pairs only with ES, 1.x with 1.x); cgc's
    GLSL runs beside a 3.30 one."""
    from ..glsl.targets import TARGETS
    tg = TARGETS.get(it.target) if it.compiler != "cgc" else None
    if tg is None:
        return ["#version 330"], True, None
    head = [tg.version_line()]
    if tg.varying_locations not in ("", "core"):
        head.append(f"#extension {tg.varying_locations} : require")
    return head, tg.in_out, tg


def _vs_for(it: Interface) -> str:
    header, in_out, tg = _vs_header(it)
    attr, out = ("in", "out") if in_out else ("attribute", "varying")
    lines = header + [f"{attr} vec4 h_pos;"]
    body = ["    gl_Position = h_pos;"]
    for i, v in enumerate(it.varyings):
        lines.append(f"{attr} vec4 h_v{i};")
        w = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4, "int": 1, "ivec2": 2, "ivec3": 3, "ivec4": 4}.get(v.gltype, 4)
        q = v.qualifiers
        if v.gltype.startswith(("int", "ivec")) and "flat" not in q:
            q = (q + " flat").strip()
        loc = varying_layout(tg.name, v.glsl) if tg is not None else ""
        lines.append(f"{loc}{q + ' ' if q else ''}{out} {v.gltype} {v.glsl};")
        body.append(f"    {v.glsl} = {v.gltype}(h_v{i}{_CONV[w]});")
    return "\n".join(lines + ["void main()", "{"] + body + ["}"]) + "\n"


@dataclass
class FragmentResult:
    colors: dict          # location -> (H, W, 4) float32 raw, row 0 = top
    depth: np.ndarray | None


def grid_mesh(cells: int):
    t = np.linspace(0.0, 1.0, cells + 1)
    v, u = np.meshgrid(t, t, indexing="ij")
    u, v = u.reshape(-1), v.reshape(-1)
    idx = []
    for j in range(cells):
        for i in range(cells):
            a = j * (cells + 1) + i
            idx += [a, a + 1, a + cells + 2, a, a + cells + 2, a + cells + 1]
    return u, v, np.asarray(idx, dtype=np.uint32)


def render_fragment(ctx, it: Interface, *, size=64, cells: int = 16, values=None,
                    textures=None, varying_fn=None) -> FragmentResult:
    varying_fn = varying_fn or inputs.varying_value
    vs = _vs_for(it)
    locs = {}
    for o in it.outputs:
        m = re.fullmatch(r"COLOR(\d)", o.semantic)
        if m:
            locs[o.glsl] = int(m.group(1))
    writes_depth = any(o.semantic == "DEPTH" for o in it.outputs)
    try:
        prog = ctx.program(vertex_shader=vs, fragment_shader=it.glsl,
                           fragment_outputs=locs if it.compiler == "cgc" else None)
    except Exception as exc:
        raise CannotRun(f"{it.compiler}'s fragment program does not build: {str(exc).strip()[:2000]}") from exc
    res = []
    made = []
    try:
        u, v, idx = grid_mesh(cells)
        pos = np.stack([2 * u - 1, 2 * v - 1, np.zeros_like(u), np.ones_like(u)], -1)
        members = members_of(prog)
        content = []
        if "h_pos" in members:
            b = ctx.buffer(pos.astype("f4").tobytes()); res.append(b)
            content.append((b, "4f", "h_pos"))
        for i, var in enumerate(it.varyings):
            if f"h_v{i}" not in members:
                continue
            b = ctx.buffer(np.ascontiguousarray(varying_fn(var.semantic, u, v), dtype="f4").tobytes())
            res.append(b)
            content.append((b, "4f", f"h_v{i}"))
        ib = ctx.buffer(idx.tobytes()); res.append(ib)
        vao = ctx.vertex_array(prog, content, index_buffer=ib, index_element_size=4); res.append(vao)
        units, made = bind_uniforms(prog, it, values, textures)
        n_color = max(locs.values(), default=0) + 1
        w, h = (size, size) if isinstance(size, int) else size
        colors = [ctx.texture((w, h), 4, dtype="f4") for _ in range(n_color)]
        res.extend(colors)
        depth = ctx.depth_texture((w, h)) if writes_depth else None
        if depth is not None:
            res.append(depth)
        fbo = ctx.framebuffer(color_attachments=colors, depth_attachment=depth); res.append(fbo)
        fbo.use()
        fbo.viewport = (0, 0, w, h)
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        ctx.disable(ctx.BLEND | ctx.CULL_FACE | ctx.DEPTH_TEST)
        if writes_depth:
            ctx.enable(ctx.DEPTH_TEST)
            ctx.depth_func = "1"
        bind_textures(units)
        vao.render(ctx.TRIANGLES, vertices=len(idx))
        from ..render.harness import read_back
        out, dimg = read_back(fbo, n_color, depth, w, h)
        ctx.disable(ctx.DEPTH_TEST)
        return FragmentResult(out, dimg)
    finally:
        _cleanup(res, made, prog)


def _cleanup(res: list, made: list, prog) -> None:
    from ..render.harness import release_all
    release_all(res)
    delete_textures(made)
    prog.release()


def capture_vertex(ctx, it: Interface, *, n: int = 96, values=None, textures=None, attribute_fn=None) -> dict:
    """{output glsl name: (n, k) float32} via transform feedback."""
    attribute_fn = attribute_fn or inputs.attribute_value
    names = [o.glsl for o in it.outputs if o.glsl and (not o.glsl.startswith("gl_") or o.glsl in ("gl_Position", "gl_PointSize"))]
    names = list(dict.fromkeys(names))
    if not names:
        raise CannotRun(f"{it.compiler}'s vertex program has no outputs to capture")
    try:
        prog = ctx.program(vertex_shader=it.glsl, varyings=names)
    except Exception as exc:
        raise CannotRun(f"{it.compiler}'s vertex program does not build: {str(exc).strip()[:2000]}") from exc
    res = []
    made = []
    try:
        members = members_of(prog)
        content = []
        for a in it.attributes:
            mem = members.get(a.glsl)
            if mem is None:
                continue
            w = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4, "int": 1, "ivec2": 2, "ivec3": 3, "ivec4": 4}.get(a.gltype, 4)
            data = attribute_fn(a.semantic, n)[:, :w]
            if a.gltype.startswith(("int", "ivec")):
                b = ctx.buffer(np.ascontiguousarray(data, dtype="i4").tobytes()); fmt = f"{w}i"
            else:
                b = ctx.buffer(np.ascontiguousarray(data, dtype="f4").tobytes()); fmt = f"{w}f"
            res.append(b)
            content.append((b, fmt, a.glsl))
        units, made = bind_uniforms(prog, it, values, textures)
        vao = ctx.vertex_array(prog, content) if content else ctx.vertex_array(prog, [])
        res.append(vao)
        widths = output_widths(it.glsl, names)    # cgc's GLSL has no reflection
        stride = sum(widths)
        out = ctx.buffer(reserve=n * stride * 4); res.append(out)
        t = ctx.texture((1, 1), 4); res.append(t)
        fbo = ctx.framebuffer(color_attachments=[t]); res.append(fbo)
        fbo.use()
        bind_textures(units)
        vao.transform(out, mode=ctx.POINTS, vertices=n)
        data = np.frombuffer(out.read(), dtype=np.float32).reshape(n, stride)
    finally:
        _cleanup(res, made, prog)
    result = {}
    off = 0
    for g, k in zip(names, widths):
        result[g] = data[:, off:off + k].copy()
        off += k
    return result
