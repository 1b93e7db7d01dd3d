"""Binding a program's inputs by its reflection: uniforms, textures, vertex arrays; read-back.

Cg names and semantics on one side, moderngl objects on the other; used by the
harness (harness.py) and by compare's GL driver.
"""
from __future__ import annotations

import re
import weakref
from collections import OrderedDict
from typing import Any, Mapping, Sequence

import numpy as np

from ..tables import cg_type_names
from ..tables.semantics import host_semantic
from .context import BindingError, ShaderError
from .model import Mesh, Program, Texture

# ----------------------------------------------------------------------------- raw GL

# What moderngl does not wrap (1D / rectangle / shadow textures for compare and multipass, transform
# feedback of a patch pipeline): the GL library and entry points, loaded here once for all of them.
_GL_LIBRARY = None
_GL_FUNCTIONS: dict = {}


def gl_library():
    """libOpenGL (or libGL) through ctypes, for plain GL 1.x-style calls on the current context."""
    import ctypes
    import ctypes.util
    global _GL_LIBRARY
    if _GL_LIBRARY is None:
        for name in ("libOpenGL.so.0", "libGL.so.1", ctypes.util.find_library("OpenGL"), ctypes.util.find_library("GL")):
            if not name:
                continue
            try:
                _GL_LIBRARY = ctypes.CDLL(name)
                break
            except OSError:
                continue
        if _GL_LIBRARY is None:
            raise RuntimeError("no OpenGL library for raw texture calls")
    return _GL_LIBRARY


def gl_function(name, *argtypes):
    """A GL entry point of the current (EGL) context, through eglGetProcAddress."""
    import ctypes
    fn = _GL_FUNCTIONS.get(name)
    if fn is None:
        egl = ctypes.CDLL("libEGL.so.1")
        egl.eglGetProcAddress.restype = ctypes.c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        addr = egl.eglGetProcAddress(name.encode())
        if not addr:
            raise BindingError(f"no GL entry point {name}")
        fn = _GL_FUNCTIONS[name] = ctypes.CFUNCTYPE(None, *argtypes)(addr)
    return fn


# ----------------------------------------------------------------------------- helpers

def _cg_component_count(cgtype: str) -> int | None:
    """Number of scalars in a Cg type ('float3x4[2]' -> 24); None if not a numeric type."""
    n = cg_type_names.parse(cgtype)
    return None if n is None else n.components


def _is_sampler_type(cgtype: str) -> bool:
    return (cgtype or "").strip().lower().startswith(("sampler", "texture"))


def is_builtin(glsl_name: str | None) -> bool:
    return bool(glsl_name) and glsl_name.startswith("gl_")


def canon_semantic(sem: str) -> str:
    return host_semantic(sem)


def varying_layout(target: str, name: str) -> str:
    """`layout(location = n) ` where the target locates varyings (the translator's numbers, so the
    pass-through shader links with a translated fragment program)."""
    from ..glsl.targets import TARGETS
    from ..tables.semantics import VARYING_LOCATIONS, VARYINGS
    tg = TARGETS.get(target)
    if tg is None or not tg.varying_locations:
        return ""
    sem = next((s for s, (n, _) in VARYINGS.items() if n == name), None)
    loc = VARYING_LOCATIONS.get(sem) if sem else None
    return "" if loc is None else f"layout(location = {loc}) "


def lookup_semantic(arrays: Mapping[str, Any], sem: str):
    want = canon_semantic(sem)
    for key, arr in arrays.items():
        if canon_semantic(key) == want:
            return arr
    return None


def color_location(out: dict) -> int | None:
    """Colour-attachment index of a fragment output, or None if it is not a colour."""
    sem = (out.get("semantic") or "").upper()
    glsl = out.get("glsl") or ""
    if out.get("location") is not None and not sem.startswith("DEPTH"):
        return int(out["location"])
    m = re.fullmatch(r"gl_FragData\[(\d+)\]", glsl)
    if m:
        return int(m.group(1))
    if glsl == "gl_FragColor":
        return 0
    m = re.fullmatch(r"COLOR(\d*)", sem)
    if m:
        return int(m.group(1) or 0)
    return None


def _numbered(src: str) -> str:
    return "\n".join(f"{i:4d}| {line}" for i, line in enumerate(src.splitlines(), 1))


def _compile(ctx, vs: str, fs: str | None, varyings: Sequence[str] = ()):
    try:
        return ctx.program(vertex_shader=vs, fragment_shader=fs, varyings=tuple(varyings))
    except Exception as exc:
        msg = str(exc)
        parts = [f"GLSL program failed to build: {msg.strip()}"]
        low = msg.lower()
        if "vertex_shader" in low or fs is None or "fragment_shader" not in low:
            parts.append("--- vertex shader ---\n" + _numbered(vs))
        if fs is not None and ("fragment_shader" in low or "vertex_shader" not in low):
            parts.append("--- fragment shader ---\n" + _numbered(fs))
        raise ShaderError("\n".join(parts)) from exc


# Programs are cached per context (compiling is the slow part on llvmpipe).
_prog_cache: "weakref.WeakKeyDictionary[Any, OrderedDict]" = weakref.WeakKeyDictionary()
_PROG_CACHE_SIZE = 64


def cached_program(ctx, vs: str, fs: str | None, varyings: Sequence[str] = ()):
    cache = _prog_cache.setdefault(ctx, OrderedDict())
    key = (vs, fs, tuple(varyings))
    prog = cache.get(key)
    if prog is not None:
        cache.move_to_end(key)
        return prog
    prog = _compile(ctx, vs, fs, varyings)
    cache[key] = prog
    while len(cache) > _PROG_CACHE_SIZE:
        _, old = cache.popitem(last=False)
        old.release()
    return prog


def members_of(prog) -> dict:
    return {name: prog[name] for name in prog}


def resolve_member(members: dict, ref: str):
    """GLSL reference ('_M1[0]', 'IN.size', 'x') -> (moderngl member, element offset) or (None, 0)."""
    for cand in (ref, ref + "[0]", ref[:-3] if ref.endswith("[0]") else None):
        if cand and cand in members:
            return members[cand], 0
    m = re.match(r"^(.*)\[(\d+)\]$", ref)
    if m:
        mem, off = resolve_member(members, m.group(1))
        if mem is not None:
            return mem, off + int(m.group(2))
    return None, 0


def stage_value(bufs: dict, mem, off: int, val) -> None:
    """Put `val` at element `off` of uniform `mem` in its staged buffer (arrays are written whole once)."""
    kind = (mem.fmt or "f")[-1]
    dt = {"f": np.float32, "d": np.float64, "i": np.int32, "I": np.uint32}.get(kind, np.float32)
    if id(mem) not in bufs:
        bufs[id(mem)] = (mem, np.zeros(int(mem.array_length) * int(mem.dimension), dtype=dt))
    buf = bufs[id(mem)][1]
    flat = np.asarray(val, dtype=np.float64).reshape(-1)
    start = off * int(mem.dimension)
    n = max(0, min(flat.size, buf.size - start))
    buf[start:start + n] = flat[:n]


def write_staged(bufs: dict) -> None:
    for mem, buf in bufs.values():
        mem.write(buf.tobytes())


def stage_uniform(bufs: dict, members: dict, ref: str, val, rows=()) -> bool:
    """Stage one reflected uniform leaf; one --reflect lists "rows" for (a non-square matrix kept as
    cg_floatRxC in a struct uniform on 1.10 / ES 1.00) gets its Cg rows one by one. False: not active."""
    if rows:
        flat = np.asarray(val, dtype=np.float64).reshape(len(rows), -1)
        hit = False
        for r, v in zip(rows, flat):
            mem, off = resolve_member(members, r)
            if mem is not None and hasattr(mem, "array_length"):
                stage_value(bufs, mem, off, v)
                hit = True
        return hit
    mem, off = resolve_member(members, ref)
    if mem is None or not hasattr(mem, "array_length"):
        return False
    stage_value(bufs, mem, off, val)
    return True


def _pack_value(value, cgtype: str, member, cg_name: str) -> bytes:
    """Uniform value -> bytes for ``member.write`` (handles arrays trimmed by the linker)."""
    kind = (member.fmt or "f")[-1]
    dtype = {"f": np.float32, "d": np.float64, "i": np.int32, "I": np.uint32}.get(kind, np.float32)
    arr = np.asarray(value)
    if arr.dtype == np.bool_ or kind in "iI":
        if arr.dtype.kind == "f" and kind in "iI" and not np.all(arr == np.round(arr)):
            raise BindingError(f"uniform {cg_name!r} ({cgtype}) takes integers, got {value!r}")
    flat = arr.astype(dtype).reshape(-1)
    expected = _cg_component_count(cgtype)
    if expected is not None and flat.size != expected:
        raise BindingError(f"uniform {cg_name!r} is {cgtype} ({expected} components) "
                           f"but the value has {flat.size}: {value!r}")
    need = int(member.array_length) * int(member.dimension)
    if flat.size < need:
        raise BindingError(f"uniform {cg_name!r}: GLSL uniform {member.name!r} needs "
                           f"{need} components, value has {flat.size}")
    return flat[:need].tobytes()


def _find_member(members: dict, glsl_name: str):
    m = members.get(glsl_name)
    if m is None and glsl_name.endswith("[0]"):
        m = members.get(glsl_name[:-3])
    if m is None:
        m = members.get(glsl_name + "[0]")
    return m


# GL sampler types (glGetActiveUniform)
_GL_SAMPLER_1D, _GL_SAMPLER_2D, _GL_SAMPLER_3D, _GL_SAMPLER_CUBE = 0x8B5D, 0x8B5E, 0x8B5F, 0x8B60
_GL_SAMPLER_1D_SHADOW, _GL_SAMPLER_2D_SHADOW = 0x8B61, 0x8B62
_GL_SAMPLER_2D_RECT, _GL_SAMPLER_2D_RECT_SHADOW, _GL_SAMPLER_CUBE_SHADOW = 0x8B63, 0x8B64, 0x8DC5
_GL_NEAREST, _GL_LINEAR = 0x2600, 0x2601
_GL_NEAREST_MIPMAP_NEAREST, _GL_LINEAR_MIPMAP_LINEAR = 0x2700, 0x2703


def _tex_dtype(data: np.ndarray, name: str):
    if data.dtype == np.uint8:
        return data, "f1"
    if data.dtype == np.float16:
        return data, "f2"
    if data.dtype.kind == "f":
        return data.astype(np.float32), "f4"
    raise BindingError(f"texture for {name!r}: data must be uint8 or float, got {data.dtype}")


def _make_texture(ctx, tex: Texture, gl_type: int, name: str, cgtype: str, resources: list):
    if not isinstance(tex, Texture):
        tex = Texture(tex)
    data = np.ascontiguousarray(np.asarray(tex.data))
    data, dtype = _tex_dtype(data, name)
    if tex.filter not in ("nearest", "linear"):
        raise BindingError(f"texture for {name!r}: filter must be 'nearest' or 'linear'")
    if tex.wrap not in ("repeat", "clamp"):
        raise BindingError(f"texture for {name!r}: wrap must be 'repeat' or 'clamp'")

    if gl_type in (_GL_SAMPLER_2D_SHADOW,):
        if data.ndim == 3 and data.shape[-1] == 1:
            data = data[..., 0]
        if data.ndim != 2:
            raise BindingError(f"shadow texture for {name!r} must be (H, W) depth values")
        h, w = data.shape
        gltex = ctx.depth_texture((w, h), data=np.ascontiguousarray(data, np.float32).tobytes())
        compare = "<="
    elif gl_type in (_GL_SAMPLER_2D, _GL_SAMPLER_1D):
        if gl_type == _GL_SAMPLER_1D:
            raise BindingError(f"sampler {name!r}: GLSL sampler1D is not supported by the harness "
                               f"(moderngl has no 1D textures); translate to sampler2D")
        if data.ndim == 2:
            data = data[..., None]
        if data.ndim != 3 or not 1 <= data.shape[2] <= 4:
            raise BindingError(f"texture for {name!r} ({cgtype}) must be (H, W, C), C <= 4, "
                               f"got {data.shape}")
        h, w, c = data.shape
        gltex = ctx.texture((w, h), c, data=np.ascontiguousarray(data).tobytes(), dtype=dtype)
        compare = None
    elif gl_type == _GL_SAMPLER_CUBE:
        if data.ndim == 3:
            data = data[..., None]
        if data.ndim != 4 or data.shape[0] != 6 or data.shape[1] != data.shape[2] \
                or not 1 <= data.shape[3] <= 4:
            raise BindingError(f"cube texture for {name!r} must be (6, S, S, C), got {data.shape}")
        _, s, _, c = data.shape
        gltex = ctx.texture_cube((s, s), c, data=np.ascontiguousarray(data).tobytes(), dtype=dtype)
        compare = None
    elif gl_type == _GL_SAMPLER_3D:
        if data.ndim == 3:
            data = data[..., None]
        if data.ndim != 4 or not 1 <= data.shape[3] <= 4:
            raise BindingError(f"3D texture for {name!r} must be (D, H, W, C), got {data.shape}")
        d, h, w, c = data.shape
        gltex = ctx.texture3d((w, h, d), c, data=np.ascontiguousarray(data).tobytes(), dtype=dtype)
        compare = None
    else:
        raise BindingError(f"sampler {name!r}: GL sampler type 0x{gl_type:04X} is not supported "
                           f"by the harness (2D, 3D, cube and 2D shadow are)")
    resources.append(gltex)

    mag = _GL_NEAREST if tex.filter == "nearest" else _GL_LINEAR
    if tex.mipmaps:
        gltex.build_mipmaps()
        minf = _GL_NEAREST_MIPMAP_NEAREST if tex.filter == "nearest" else _GL_LINEAR_MIPMAP_LINEAR
    else:
        minf = mag
    rep = tex.wrap == "repeat"
    sampler = ctx.sampler(repeat_x=rep, repeat_y=rep, repeat_z=rep, filter=(minf, mag),
                          texture=gltex, compare_func=compare or "?")
    resources.append(sampler)
    return sampler


def bind_uniforms(ctx, prog, programs: Sequence[Program], uniforms: Mapping[str, Any] | None,
                   textures: Mapping[str, Any] | None, allow_missing: bool, resources: list):
    """Set every reflected uniform of ``programs`` in the linked ``prog``."""
    uniforms = dict(uniforms or {})
    textures = dict(textures or {})
    members = members_of(prog)
    entries: dict[str, dict] = {}
    for p in programs:
        for u in p.reflection.get("uniforms", []):
            entries.setdefault(u["name"], u)

    # samplers given through `uniforms` by mistake are accepted if they are Textures
    for name in list(uniforms):
        if name in entries and _is_sampler_type(entries[name].get("type", "")) \
                and isinstance(uniforms[name], Texture):
            textures.setdefault(name, uniforms.pop(name))

    unknown = sorted(set(uniforms) - set(entries)) + sorted(set(textures) - set(entries))
    if unknown:
        raise BindingError(f"values given for names that no program declares: {unknown}; "
                           f"declared uniforms: {sorted(entries)}")

    used_units = {int(u["binding"]) for u in entries.values() if u.get("binding") is not None}
    next_unit = max(used_units, default=-1) + 1
    missing = []
    set_glsl = set()
    for name, u in entries.items():
        glsl = u.get("glsl") or name
        cgtype = u.get("type", "")
        member = _find_member(members, glsl)
        if _is_sampler_type(cgtype):
            if member is None or glsl in set_glsl:
                if name not in textures:
                    missing.append(f"{name} ({cgtype}, texture)")
                continue               # optimized away by the GLSL compiler / already bound
            unit = u.get("binding")
            if unit is None:
                unit, next_unit = next_unit, next_unit + 1
            if name not in textures:
                missing.append(f"{name} ({cgtype}, texture)")
                # nothing bound on that unit: sampling an incomplete texture gives (0, 0, 0, 1)
                member.value = int(unit)
                continue
            sampler = _make_texture(ctx, textures[name], member.gl_type, name, cgtype, resources)
            sampler.use(int(unit))
            member.value = int(unit)
            set_glsl.add(glsl)
            continue
        if name not in uniforms:
            missing.append(f"{name} ({cgtype})")
            # programs are cached: reset what an earlier render may have set
            for m in ([member] if member is not None and glsl not in set_glsl else []) + \
                    [_find_member(members, r) for r in u.get("rows") or ()]:
                if m is not None and allow_missing:
                    m.write(bytes(int(m.array_length) * int(m.element_size)))
            continue
        if u.get("rows"):
            _write_rows(members, u["rows"], uniforms[name], cgtype, name)
            continue
        if member is None or glsl in set_glsl:
            continue                   # optimized away: fine
        member.write(_pack_value(uniforms[name], cgtype, member, name))
        set_glsl.add(glsl)
    if missing and not allow_missing:
        raise BindingError("no value for uniform(s): " + ", ".join(missing)
                           + " (pass allow_missing=True to leave them at 0)")


def _write_rows(members: dict, rows: Sequence[str], value, cgtype: str, cg_name: str):
    """A non-square matrix (array) kept as cg_floatRxC rows in a struct uniform (1.10, ES 1.00):
    --reflect's "rows" in Cg order, each set from its Cg row of the value."""
    flat = np.asarray(value, dtype=np.float64).reshape(-1)
    expected = _cg_component_count(cgtype)
    if expected is not None and flat.size != expected:
        raise BindingError(f"uniform {cg_name!r} is {cgtype} ({expected} components) "
                           f"but the value has {flat.size}: {value!r}")
    for ref, row in zip(rows, flat.reshape(len(rows), -1)):
        member = _find_member(members, ref)
        if member is not None:            # a row the program never reads is optimized away
            member.write(_pack_value(row, "", member, f"{cg_name} ({ref})"))


def pad_components(arr: np.ndarray, width: int) -> np.ndarray:
    """(N, k) -> (N, width) with GL's default (0, 0, 0, 1) for missing components."""
    n, k = arr.shape
    if k == width:
        return arr
    if k > width:
        return arr[:, :width]
    out = np.zeros((n, width), dtype=arr.dtype)
    if width == 4 and k < 4:
        out[:, 3] = 1
    out[:, :k] = arr
    return out


def _states_locations(target: str) -> bool:
    from ..glsl.targets import TARGETS
    tg = TARGETS.get(target)
    return tg is None or tg.layout_locations


def build_vao(ctx, prog, program: Program, mesh: Mesh, allow_missing: bool, resources: list,
               with_indices: bool = True):
    members = members_of(prog)
    n = mesh.vertex_count
    content = []
    missing = []
    for inp in program.reflection.get("inputs", []):
        glsl = inp.get("glsl") or inp.get("name")
        if is_builtin(glsl):
            continue
        sem = inp.get("semantic") or ""
        attr = members.get(glsl)
        arr = lookup_semantic(mesh.attributes, sem)
        if arr is None:
            missing.append(f"{sem} (input {inp.get('name')!r}, {inp.get('type')})")
            continue
        if attr is None:
            continue                   # inactive attribute
        # where the target has no layout(location) on attributes (GLSL 1.x, 1.50, ES 1.00) a number
        # is advisory (for glBindAttribLocation; moderngl binds by name): only stated ones are checked
        loc = inp.get("location") if _states_locations(program.target) else None
        if loc is not None and int(attr.location) != int(loc):
            raise BindingError(f"vertex input {inp.get('name')!r} ({sem}): reflection says "
                               f"location {loc}, the linked program has {glsl!r} at "
                               f"location {attr.location}")
        arr = np.asarray(arr)
        if arr.ndim == 1:
            arr = arr[:, None]
        arr = arr.reshape(len(arr), -1)
        width = int(attr.array_length) * int(attr.dimension)
        if attr.shape in ("i", "I"):
            data = pad_components(arr.astype(np.int32 if attr.shape == "i" else np.uint32), width)
            fmt = f"{width}{attr.shape.lower() if attr.shape == 'i' else 'u'}"
        else:
            data = pad_components(arr.astype(np.float32), width)
            fmt = f"{width}f"
        buf = ctx.buffer(np.ascontiguousarray(data).tobytes())
        resources.append(buf)
        content.append((buf, fmt, glsl))
    if missing and not allow_missing:
        raise BindingError("mesh has no array for vertex input semantic(s): " + ", ".join(missing)
                           + f"; mesh has {sorted(mesh.attributes)}")
    ibuf = None
    if with_indices and mesh.indices is not None:
        ibuf = ctx.buffer(np.ascontiguousarray(np.asarray(mesh.indices, dtype=np.uint32)).tobytes())
        resources.append(ibuf)
    vao = ctx.vertex_array(prog, content, index_buffer=ibuf, index_element_size=4)
    resources.append(vao)
    return vao, n


def check_varyings(vertex: Program, fragment: Program):
    written = {o.get("glsl") for o in vertex.reflection.get("outputs", [])}
    missing = [f"{i.get('semantic')} ({i.get('glsl')})"
               for i in fragment.reflection.get("inputs", [])
               if i.get("glsl") and not is_builtin(i["glsl"]) and i["glsl"] not in written]
    if missing:
        raise BindingError("fragment program reads varying(s) the vertex program does not write: "
                           + ", ".join(missing) + "; vertex outputs: "
                           + ", ".join(sorted(str(w) for w in written if w)))


def primitive_mode(ctx, name: str):
    try:
        return getattr(ctx, name.upper())
    except AttributeError:
        raise BindingError(f"unknown primitive mode {name!r}") from None


def read_back(fbo, n_color: int, depth, w: int, h: int):
    """({attachment: (H, W, 4) float32}, (H, W) depth or None), row 0 = the image's top."""
    colors = {}
    for i in range(n_color):
        data = fbo.read(components=4, attachment=i, dtype="f4")
        colors[i] = np.frombuffer(data, dtype=np.float32).reshape(h, w, 4)[::-1].copy()
    depth_img = None
    if depth is not None:
        depth_img = np.frombuffer(depth.read(alignment=4), dtype=np.float32).reshape(h, w)[::-1].copy()
    return colors, depth_img


def release_all(resources: list):
    """Release moderngl objects, newest first; a failure to release one does not stop the rest."""
    for r in reversed(resources):
        try:
            r.release()
        except Exception:
            pass
    resources.clear()



# ----------------------------------------------------------------------------- captured output widths

GLSL_WIDTH = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4, "int": 1, "ivec2": 2, "ivec3": 3, "ivec4": 4,
              "uint": 1, "uvec2": 2, "uvec3": 3, "uvec4": 4, "bool": 1}
_FIXED_WIDTH = {"gl_Position": 4, "gl_PointSize": 1}


def output_widths(glsl_src: str, names: Sequence[str], reflection: Mapping | None = None) -> list[int]:
    """Components of each captured output: cg2glsl's --reflect "glsl_type" where the program has one;
    the declaration only for GLSL that comes without it (cgc's, hand-written, older cg2glsl)."""
    declared = {o.get("glsl"): o.get("glsl_type") for o in (reflection or {}).get("outputs", [])}
    return [_FIXED_WIDTH.get(g) or (1 if g.startswith("gl_ClipDistance") else 0)
            or GLSL_WIDTH.get(declared.get(g) or "", 0) or _declared_width(glsl_src, g) for g in names]


def _declared_width(glsl_src: str, name: str) -> int:
    m = re.search(rf"\b(?:out|varying)\s+(?:\w+\s+)*?(float|[iu]?vec[234]|int|uint)\s+{re.escape(name)}\s*;",
                  glsl_src)
    return GLSL_WIDTH[m.group(1)] if m else 4
