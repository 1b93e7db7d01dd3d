"""The GL harness itself, driven by hand-written GLSL + reflection (no compiler involved)."""

import numpy as np
import pytest

from cg2glsl.render.harness import (
    BindingError, Mesh, Program, RenderState, RenderUnavailable, ShaderError, Texture,
    capture_vertex, create_context, render, render_fullscreen, supported_targets,
)

pytestmark = pytest.mark.render

TARGETS = ["110", "330", "300es"]


@pytest.fixture(scope="module")
def ctx():
    try:
        c = create_context()
    except RenderUnavailable as exc:
        pytest.skip(f"no OpenGL context: {exc}")
    yield c
    c.release()


@pytest.fixture(params=TARGETS)
def target(request, ctx):
    if request.param not in supported_targets(ctx):
        pytest.skip(f"context cannot compile GLSL {request.param}")
    return request.param


# ----------------------------------------------------------------------------- helpers

_HDR = {"110": "#version 110\n", "330": "#version 330\n",
        "300es": "#version 300 es\nprecision highp float;\nprecision highp int;\n"}


def vertex_program(t, attrs, outs, decls="", body=""):
    """attrs: [(glsl, gltype, semantic, cgtype)]; outs: [(glsl, semantic)] varyings (vec4)."""
    src = [_HDR[t]]
    inputs = []
    for i, (name, gltype, sem, cgtype) in enumerate(attrs):
        if t == "110":
            src.append(f"attribute {gltype} {name};")
        else:
            src.append(f"layout(location = {i}) in {gltype} {name};")
        inputs.append({"name": name, "semantic": sem, "type": cgtype, "glsl": name,
                       "location": None if t == "110" else i})
    outputs = [{"name": "oPosition", "semantic": "POSITION", "type": "float4",
                "glsl": "gl_Position", "location": None}]
    for name, sem in outs:
        src.append(f"{'varying' if t == '110' else 'out'} vec4 {name};")
        outputs.append({"name": name, "semantic": sem, "type": "float4", "glsl": name,
                        "location": None})
    src += [decls, "void main()\n{", body, "}"]
    return src, {"stage": "vertex", "entry": "main", "target": t, "inputs": inputs,
                 "outputs": outputs, "uniforms": []}


def fragment_program(t, ins, decls="", body="", outs=(("COLOR0", 0),)):
    """ins: [(glsl, semantic)] vec4 varyings.  Body writes OUT0, OUT1 ..."""
    src = [_HDR[t]]
    inputs = []
    for name, sem in ins:
        src.append(f"{'varying' if t == '110' else 'in'} vec4 {name};")
        inputs.append({"name": name, "semantic": sem, "type": "float4", "glsl": name,
                       "location": None})
    outputs = []
    for sem, loc in outs:
        if t == "110":
            glsl = "gl_FragColor" if len(outs) == 1 else f"gl_FragData[{loc}]"
            outputs.append({"name": f"c{loc}", "semantic": sem, "type": "float4", "glsl": glsl,
                            "location": None})
        else:
            glsl = f"cg_FragColor{loc}"
            src.append(f"layout(location = {loc}) out vec4 {glsl};")
            outputs.append({"name": f"c{loc}", "semantic": sem, "type": "float4", "glsl": glsl,
                            "location": loc})
        body = body.replace(f"OUT{loc}", glsl)
    src += [decls, "void main()\n{", body, "}"]
    return src, {"stage": "fragment", "entry": "main", "target": t, "inputs": inputs,
                 "outputs": outputs, "uniforms": []}


def make(src_refl, uniforms=()):
    src, refl = src_refl
    refl["uniforms"] = [dict(u) for u in uniforms]
    return Program("\n".join(src) + "\n", refl)


def U(name, cgtype, glsl=None, binding=None):
    return {"name": name, "type": cgtype, "glsl": glsl or name, "binding": binding}


def tex_fn(t):
    return "texture2D" if t == "110" else "texture"


def pass_through_vs(t, outs=(("cg_TexCoord0", "TEXCOORD0"),)):
    attrs = [("position", "vec4", "POSITION", "float4"),
             ("texcoord", "vec2", "TEXCOORD0", "float2")]
    body = "    gl_Position = position;\n" + "".join(
        f"    {o} = vec4(texcoord, 0.0, 1.0);\n" for o, _ in outs)
    return make(vertex_program(t, attrs, list(outs), body=body))


def pixel_uv(w, h):
    """(u, v) at pixel centres of the returned (top-first) image."""
    u = (np.arange(w) + 0.5) / w
    v = 1.0 - (np.arange(h) + 0.5) / h
    return np.meshgrid(u, v, indexing="xy")


# ----------------------------------------------------------------------------- tests

def test_supported_targets(ctx):
    assert {"330"} <= supported_targets(ctx)


def test_constant_color(ctx, target):
    fs = make(fragment_program(target, [], body="    OUT0 = vec4(0.25, 0.5, 0.75, 1.0);"))
    vs = pass_through_vs(target, outs=())
    res = render(ctx, vs, fs, size=(7, 5), mesh=Mesh.quad())
    assert res.rgba_float.shape == (5, 7, 4) and res.rgba8.shape == (5, 7, 4)
    assert np.allclose(res.rgba_float, [0.25, 0.5, 0.75, 1.0], atol=1e-6)
    assert (res.rgba8 == np.array([64, 128, 191, 255], np.uint8)).all()
    res2 = render_fullscreen(ctx, fs, size=(7, 5))
    assert np.array_equal(res.rgba8, res2.rgba8)


def test_varying_gradient(ctx, target):
    w, h = 19, 11
    fs = make(fragment_program(target, [("cg_TexCoord0", "TEXCOORD0")],
                               body="    OUT0 = vec4(cg_TexCoord0.xy, 0.5, 1.0);"))
    u, v = pixel_uv(w, h)
    want = np.stack([u, v, np.full_like(u, 0.5), np.ones_like(u)], -1)
    # through a real vertex program on a quad ...
    res = render(ctx, pass_through_vs(target), fs, size=(w, h), mesh=Mesh.quad())
    assert np.abs(res.rgba_float - want).max() <= 1 / 255
    assert np.abs(res.rgba_float - want).max() <= 1e-5       # in fact exact to float rounding
    # ... and through render_fullscreen's generated vertex shader
    res = render_fullscreen(ctx, fs, size=(w, h),
                            varyings={"TEXCOORD0": lambda u, v: (u, v, 0.0, 1.0)})
    assert np.abs(res.rgba_float - want).max() <= 1e-5
    assert res.rgba8[0, 0, 1] == round(want[0, 0, 1] * 255)  # row 0 is the top (v near 1)


def test_fullscreen_grid_nonlinear(ctx):
    # a varying that is non-linear in (u, v) is sampled at the vertices of a dense grid
    fs = make(fragment_program("330", [("cg_TexCoord1", "TEXCOORD1")],
                               body="    OUT0 = cg_TexCoord1;"))
    f = lambda u, v: (u * u, v, 0.0, 1.0)
    res = render_fullscreen(ctx, fs, size=(32, 32), grid=32, varyings={"TEXCOORD1": f})
    u, v = pixel_uv(32, 32)
    assert np.abs(res.rgba_float[..., 0] - u * u).max() < 1e-3
    res = render_fullscreen(ctx, fs, size=(8, 8), varyings={"TEXCOORD1": (0.1, 0.2, 0.3)})
    assert np.allclose(res.rgba_float, [0.1, 0.2, 0.3, 1.0], atol=1e-6)


def _cg_matrix():
    m = np.array([[1.0, 0.5, 0.0, 0.25],
                  [-0.3, 0.9, 0.2, -0.5],
                  [0.1, 0.0, 0.7, 0.125],
                  [0.05, -0.02, 0.01, 1.5]], dtype=np.float32)
    return m


def test_matrix_row_major_convention(ctx, target):
    M = _cg_matrix()
    # GLSL side: v * M  (the mat4's columns are the Cg rows)  ==  Cg mul(M, v)
    vs = make(vertex_program(target, [("position", "vec4", "POSITION", "float4")],
                             [("cg_Color0", "COLOR0")], decls="uniform mat4 modelViewProj;",
                             body="    gl_Position = position * modelViewProj;\n"
                                  "    cg_Color0 = position;"),
              [U("modelViewProj", "float4x4")])
    verts = np.array([[0.2, -0.4, 0.3, 1.0], [1.0, 2.0, 3.0, 1.0], [-0.5, 0.25, 0.0, 2.0]],
                     dtype=np.float32)
    out = capture_vertex(ctx, vs, Mesh({"POSITION": verts}), {"modelViewProj": M})
    want = (M.astype(np.float64) @ verts.T.astype(np.float64)).T
    assert out["gl_Position"].shape == (3, 4)
    assert np.abs(out["gl_Position"] - want).max() < 1e-6
    assert np.array_equal(out["cg_Color0"], verts)

    # the same transform drawn: a point lands where M @ v says
    M2 = np.eye(4, dtype=np.float32)
    M2[0, 3], M2[1, 3] = 0.625, -0.375                   # translate by (+0.625, -0.375)
    fs = make(fragment_program(target, [("cg_Color0", "COLOR0")],
                               body="    OUT0 = vec4(1.0);"))
    mesh = Mesh({"POSITION": np.array([[0.0, 0.0, 0.0, 1.0]], np.float32)}, mode="points")
    res = render(ctx, vs, fs, size=(8, 8), mesh=mesh, uniforms={"modelViewProj": M2})
    ys, xs = np.nonzero(res.rgba8[..., 0])
    # clip (0.625, -0.375) -> window (6.5, 2.5) from the bottom = centre of pixel
    # (x=6, y=2) -> row 5 of the top-first image
    assert list(zip(ys, xs)) == [(5, 6)]


def test_nonsquare_matrix(ctx):
    # Cg float3x4 (3 rows, 4 columns) -> GLSL mat3x4 (3 columns = Cg rows, 4 rows)
    M = _cg_matrix()[:3]
    vs = make(vertex_program("330", [("position", "vec4", "POSITION", "float4")],
                             [("cg_TexCoord0", "TEXCOORD0")], decls="uniform mat3x4 m34;",
                             body="    gl_Position = position;\n"
                                  "    cg_TexCoord0 = vec4(position * m34, 1.0);"),
              [U("m34", "float3x4")])
    v = np.array([[0.3, -1.0, 2.0, 1.0]], np.float32)
    out = capture_vertex(ctx, vs, Mesh({"POSITION": v}), {"m34": M})
    assert np.abs(out["cg_TexCoord0"][0, :3] - M @ v[0]).max() < 1e-6


def test_texture_nearest_repeat(ctx, target):
    tw, th = 4, 2
    data = np.arange(tw * th * 4, dtype=np.uint8).reshape(th, tw, 4) * 7 + 3
    fs = make(fragment_program(target, [("cg_TexCoord0", "TEXCOORD0")],
                               decls="uniform sampler2D decal;",
                               body=f"    OUT0 = {tex_fn(target)}(decal, cg_TexCoord0.xy);"),
              [U("decal", "sampler2D", binding=3)])
    w, h = 16, 8
    res = render_fullscreen(ctx, fs, size=(w, h),
                            varyings={"TEXCOORD0": lambda u, v: (2 * u, 2 * v)},
                            textures={"decal": Texture(data, filter="nearest", wrap="repeat")})
    u, v = pixel_uv(w, h)
    s, t = 2 * u, 2 * v
    ix = np.floor((s % 1.0) * tw).astype(int)
    iy = np.floor((t % 1.0) * th).astype(int)           # data row 0 is at t = 0
    want = data[iy, ix]
    assert np.array_equal(res.rgba8, want)


def test_texture_linear_float_clamp(ctx):
    data = np.array([[[0.0], [1.0]]], np.float32)        # 1 x 2 single-channel float texture
    fs = make(fragment_program("330", [("cg_TexCoord0", "TEXCOORD0")],
                               decls="uniform sampler2D ramp;",
                               body="    OUT0 = texture(ramp, cg_TexCoord0.xy);"),
              [U("ramp", "sampler2D", binding=0)])
    w = 16
    res = render_fullscreen(ctx, fs, size=(w, 1), varyings={"TEXCOORD0": lambda u, v: (u, v)},
                            textures={"ramp": Texture(data, filter="linear", wrap="clamp")})
    u = (np.arange(w) + 0.5) / w
    want = np.clip(u * 2 - 0.5, 0, 1)                    # texel centres at 0.25 and 0.75
    assert np.abs(res.rgba_float[0, :, 0] - want).max() < 1 / 255


def test_cube_and_3d_textures(ctx):
    faces = np.zeros((6, 2, 2, 4), np.uint8)
    for i in range(6):
        faces[i] = (40 * i, 255 - 40 * i, 10, 255)
    vol = np.zeros((2, 1, 1, 4), np.float32)
    vol[0], vol[1] = (0.25, 0, 0, 1), (0.75, 0, 0, 1)
    fs = make(fragment_program("330", [("cg_TexCoord0", "TEXCOORD0")],
                               decls="uniform samplerCube env;\nuniform sampler3D vol;",
                               body="    OUT0 = vec4(texture(env, cg_TexCoord0.xyz).rg,"
                                    " texture(vol, vec3(0.5, 0.5, cg_TexCoord0.w)).r, 1.0);"),
              [U("env", "samplerCUBE", binding=0), U("vol", "sampler3D", binding=1)])
    tex = {"env": Texture(faces, filter="nearest"), "vol": Texture(vol, filter="nearest")}
    for face, d in enumerate([(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]):
        res = render_fullscreen(ctx, fs, size=(2, 2), textures=tex,
                                varyings={"TEXCOORD0": (*d, 0.75 if face % 2 else 0.25)})
        assert (res.rgba8[..., 0] == 40 * face).all() and (res.rgba8[..., 1] == 255 - 40 * face).all()
        assert np.allclose(res.rgba_float[..., 2], 0.75 if face % 2 else 0.25)


def test_alpha_blending(ctx, target):
    fs = make(fragment_program(target, [], decls="uniform vec4 tint;", body="    OUT0 = tint;"),
              [U("tint", "float4")])
    src = np.array([1.0, 0.0, 0.5, 0.25])
    dst = np.array([0.2, 0.4, 0.6, 1.0])
    res = render_fullscreen(ctx, fs, size=(4, 4), uniforms={"tint": src},
                            state=RenderState(clear_color=tuple(dst), blend="alpha"))
    want = src * src[3] + dst * (1 - src[3])
    assert np.abs(res.rgba_float - want).max() < 1e-6
    plain = render_fullscreen(ctx, fs, size=(4, 4), uniforms={"tint": src},
                              state=RenderState(clear_color=tuple(dst)))
    assert np.allclose(plain.rgba_float, src)


def test_blend_factor_modes(ctx, target):
    """Named modes and explicit (src_rgb, dst_rgb, src_alpha, dst_alpha) factor tuples."""
    from cg2glsl.demo import scene as S
    fs = make(fragment_program(target, [], decls="uniform vec4 tint;", body="    OUT0 = tint;"),
              [U("tint", "float4")])
    src = np.array([0.8, 0.1, 0.5, 0.25])
    dst = np.array([0.2, 0.4, 0.6, 0.5])
    a = src[3]
    want = {
        "alpha-separate": np.r_[src[:3] * a + dst[:3] * (1 - a), a + dst[3] * (1 - a)],
        S.BLEND_ALPHA: np.r_[src[:3] * a + dst[:3] * (1 - a), a + dst[3] * (1 - a)],
        "premultiplied": src + dst * (1 - a),
        S.BLEND_PREMULTIPLIED: src + dst * (1 - a),
        "additive": src + dst,
        ("one", "zero"): src,
        ("GL_ZERO", "GL_ONE", "ONE", "ZERO"): np.r_[dst[:3], a],
    }
    for mode, expected in want.items():
        res = render_fullscreen(ctx, fs, size=(2, 2), uniforms={"tint": src},
                                state=RenderState(clear_color=tuple(dst), blend=mode))
        assert np.abs(res.raw - expected).max() < 1e-6, mode
    for bad in ["nonsense", ("ONE",), ("ONE", "TWO"), ("ONE", "ZERO", "ONE"), 3]:
        with pytest.raises(BindingError):
            render_fullscreen(ctx, fs, size=(2, 2), uniforms={"tint": src},
                              state=RenderState(blend=bad))


def test_110_reflected_attribute_locations_are_advisory(ctx):
    """GLSL 110 cannot state locations: the reflection's numbers (NVIDIA's conventional
    ones, for glBindAttribLocation) are not checked against what the linker chose."""
    vs = pass_through_vs("110")
    vs.reflection["inputs"][1]["location"] = 8
    fs = make(fragment_program("110", [("cg_TexCoord0", "TEXCOORD0")], body="    OUT0 = cg_TexCoord0;"))
    res = render(ctx, vs, fs, size=(2, 2), mesh=Mesh.quad())
    assert res.rgba_float[..., 3].min() == 1.0


def test_depth_test(ctx):
    vs = make(vertex_program("330", [("position", "vec4", "POSITION", "float4"),
                                     ("color", "vec4", "COLOR0", "float4")],
                             [("cg_Color0", "COLOR0")],
                             body="    gl_Position = position;\n    cg_Color0 = color;"))
    fs = make(fragment_program("330", [("cg_Color0", "COLOR0")], body="    OUT0 = cg_Color0;"))
    near, far = Mesh.quad(z=-0.5), Mesh.quad(z=0.5)
    # far (blue) drawn after near (red): depth test keeps red
    pos = np.concatenate([near.attributes["POSITION"], far.attributes["POSITION"]])
    col = np.repeat(np.array([[1, 0, 0], [0, 0, 1]], np.float32), 4, axis=0)
    idx = np.concatenate([near.indices, far.indices + 4])
    mesh = Mesh({"POSITION": pos, "COLOR": col}, indices=idx)
    res = render(ctx, vs, fs, size=(4, 4), mesh=mesh, state=RenderState(depth_test=True))
    assert np.allclose(res.rgba_float, [1, 0, 0, 1])       # COLOR3 padded with alpha 1
    assert np.allclose(res.depth, 0.25)
    res = render(ctx, vs, fs, size=(4, 4), mesh=mesh)
    assert np.allclose(res.rgba_float, [0, 0, 1, 1])


def test_struct_array_int_bool_uniforms(ctx):
    decls = ("struct Light { vec3 color; float k; };\nuniform Light lights[2];\n"
             "uniform vec4 palette[4];\nuniform int index;\nuniform bool flag;")
    fs = make(fragment_program("330", [], decls=decls,
                               body="    OUT0 = vec4(lights[1].color * lights[0].k,"
                                    " flag ? palette[index].x : -1.0);"),
              [U("lights[0].color", "float3"), U("lights[0].k", "float"),
               U("lights[1].color", "float3"), U("lights[1].k", "float"),
               U("palette", "float4[4]"), U("index", "int"), U("flag", "bool")])
    pal = np.array([[0.1, 0, 0, 0], [0.2, 0, 0, 0], [0.3, 0, 0, 0], [0.4, 0, 0, 0]])
    res = render_fullscreen(ctx, fs, size=(2, 2), uniforms={
        "lights[0].color": (9, 9, 9), "lights[0].k": 0.5, "lights[1].color": (0.2, 0.4, 0.6),
        "lights[1].k": 7.0, "palette": pal, "index": 2, "flag": True})
    assert np.allclose(res.raw[0, 0], [0.1, 0.2, 0.3, 0.3], atol=1e-6)
    with pytest.raises(BindingError, match="palette"):
        render_fullscreen(ctx, fs, size=(2, 2), allow_missing=True, uniforms={"palette": pal[:3]})


def test_multiple_render_targets(ctx, target):
    fs = make(fragment_program(target, [], body="    OUT0 = vec4(1.0, 0.0, 0.0, 1.0);\n"
                                                "    OUT1 = vec4(0.0, 0.5, 0.0, 1.0);",
                               outs=(("COLOR0", 0), ("COLOR1", 1))))
    res = render_fullscreen(ctx, fs, size=(2, 2))
    assert np.allclose(res.targets[0], [1, 0, 0, 1]) and np.allclose(res.targets[1], [0, 0.5, 0, 1])


def test_missing_uniform(ctx, target):
    fs = make(fragment_program(target, [], decls="uniform vec4 tint;\nuniform float unused;",
                               body="    OUT0 = tint;"),
              [U("tint", "float4"), U("unused", "float")])
    with pytest.raises(BindingError, match=r"tint.*unused|unused.*tint"):
        render_fullscreen(ctx, fs, size=(2, 2))
    # a uniform the GLSL compiler optimized away only needs to be in the reflection
    res = render_fullscreen(ctx, fs, size=(2, 2), uniforms={"tint": (0, 1, 0, 1), "unused": 3.0})
    assert np.allclose(res.rgba_float, [0, 1, 0, 1])
    res = render_fullscreen(ctx, fs, size=(2, 2), allow_missing=True)
    assert np.allclose(res.raw, 0.0)
    with pytest.raises(BindingError, match="tnit"):
        render_fullscreen(ctx, fs, size=(2, 2), uniforms={"tnit": (0, 1, 0, 1), "unused": 1.0})
    with pytest.raises(BindingError, match="tint"):
        render_fullscreen(ctx, fs, size=(2, 2), uniforms={"tint": (0, 1, 0), "unused": 1.0})


def test_missing_semantic_and_varying(ctx, target):
    vs = pass_through_vs(target)
    fs = make(fragment_program(target, [("cg_TexCoord0", "TEXCOORD0")],
                               body="    OUT0 = cg_TexCoord0;"))
    mesh = Mesh({"POSITION": Mesh.quad().attributes["POSITION"]}, indices=Mesh.quad().indices)
    with pytest.raises(BindingError, match="TEXCOORD0"):
        render(ctx, vs, fs, size=(2, 2), mesh=mesh)
    with pytest.raises(BindingError, match="TEXCOORD0"):
        capture_vertex(ctx, vs, mesh)
    with pytest.raises(BindingError, match="TEXCOORD0"):
        render_fullscreen(ctx, fs, size=(2, 2))
    fs1 = make(fragment_program(target, [("cg_TexCoord1", "TEXCOORD1")],
                                body="    OUT0 = cg_TexCoord1;"))
    with pytest.raises(BindingError, match="TEXCOORD1.*cg_TexCoord1"):
        render(ctx, vs, fs1, size=(2, 2), mesh=Mesh.quad())


def test_shader_error(ctx):
    fs = make(fragment_program("330", [], body="    OUT0 = vec4(undefined_thing);"))
    with pytest.raises(ShaderError, match="undefined_thing"):
        render_fullscreen(ctx, fs, size=(2, 2))


def test_capture_vertex_all_targets(ctx, target):
    vs = pass_through_vs(target, outs=(("cg_TexCoord0", "TEXCOORD0"), ("cg_Color0", "COLOR0")))
    q = Mesh.quad()
    out = capture_vertex(ctx, vs, q)
    assert set(out) == {"gl_Position", "cg_TexCoord0", "cg_Color0"}
    assert np.array_equal(out["gl_Position"], q.attributes["POSITION"])
    uv = q.attributes["TEXCOORD0"]
    want = np.concatenate([uv, np.zeros_like(uv[:, :1]), np.ones_like(uv[:, :1])], 1)
    assert np.array_equal(out["cg_TexCoord0"], want)


def test_reflection_location_mismatch(ctx):
    vs = pass_through_vs("330")
    vs.reflection["inputs"][1]["location"] = 5
    fs = make(fragment_program("330", [("cg_TexCoord0", "TEXCOORD0")], body="    OUT0 = cg_TexCoord0;"))
    with pytest.raises(BindingError, match="location 5"):
        render(ctx, vs, fs, size=(2, 2), mesh=Mesh.quad())
