"""Every Cg standard-library function, cgc against cg2glsl (compare/stdlib.py)."""
import shutil
import time

import pytest

pytestmark = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")


def test_whole_stdlib_agrees_with_cgc_quickly():
    from cg2glsl.compare import stdlib
    t = time.time()
    res = stdlib.run_all()
    elapsed = time.time() - t
    bad = [(r.probe.name, r.reason, r.bad[:3]) for r in res if r.status != "agree"]
    assert not bad, bad
    assert elapsed < 60, elapsed


def test_stdlib_suite_catches_fmod_as_mod():
    from cg2glsl.compare import stdlib
    p = [p for p in stdlib.probes() if p.name == "fmod"][0]
    r = stdlib.run_probe(p, mutate=lambda g: g.replace("return sign(x) * fract(abs(x / y)) * abs(y);",
                                                     "return mod(x, y);"))
    assert r.status == "disagree"


def test_stdlib_suite_catches_swapped_atan2():
    from cg2glsl.compare import stdlib
    p = [p for p in stdlib.probes() if p.name == "atan2"][0]
    import re
    r = stdlib.run_probe(p, mutate=lambda g: re.sub(r"atan\(([^,()]+), ([^,()]+)\)", r"atan(\2, \1)", g))
    assert r.status == "disagree"


def test_stdlib_suite_catches_glsl_clamp_for_unordered_bounds():
    # Cg's clamp is max(a, min(b, x)); GLSL's clamp is undefined (Mesa: b) when a > b
    from cg2glsl.compare import stdlib
    import re
    p = [p for p in stdlib.probes() if p.name == "clamp" and "order" in p.note][0]
    r = stdlib.run_probe(p, mutate=lambda g: re.sub(r"max\(([^,()]+), min\(([^,()]+), ([^()]+?)\)\)",
                                                     r"clamp(\3, \1, \2)", g))
    assert r.status == "disagree"


# Other targets: the same probes through a vertex shader of the fragment program's own version
# (compare/gl.py). A sample, to keep `make test` short: `python -m cg2glsl.compare.stdlib --target T`
# runs them all (450: all agree; 110/120: only the constructs they refuse, and 2D shadow lookups,
# differ; 300es: only what ES lacks; 100es: Mesa runs its fragment floats at mediump; docs/stdlib.md).
# 300es proves the highp sampler precision: through ES's default lowp sampler2D the reads lost bits.
SAMPLE = ("abs", "fmod", "int / %", "clamp", "smoothstep", "lerp", "pow", "atan2", "dot", "saturate")


@pytest.mark.parametrize("target", ["110", "120", "450", "300es"])
def test_stdlib_sample_agrees_on_other_targets(target):
    from cg2glsl.compare import stdlib
    res = [stdlib.run_probe(p, target=target) for p in stdlib.probes() if p.name in SAMPLE]
    assert len(res) >= len(SAMPLE)
    bad = [(r.probe.name, r.reason, r.bad[:3]) for r in res if r.status != "agree"]
    assert not bad, bad


def test_vertex_shader_matches_the_fragment_version():
    from cg2glsl.compare import gl
    from cg2glsl.compare.iface import Interface, Varying
    for header, want in [("#version 110", ["#version 110", "attribute vec4 h_pos;", "attribute vec4 h_v0;",
                                           "varying vec2 cg_TexCoord0;"]),
                         ("#version 100", ["#version 100", "attribute vec4 h_pos;", "attribute vec4 h_v0;",
                                           "varying vec2 cg_TexCoord0;"]),
                         ("#version 300 es", ["#version 300 es", "in vec4 h_pos;", "in vec4 h_v0;",
                                              "out vec2 cg_TexCoord0;"]),
                         ("#version 450", ["#version 450", "in vec4 h_pos;", "in vec4 h_v0;",
                                           "out vec2 cg_TexCoord0;"])]:
        it = Interface("cg2glsl", "fragment", header + "\nvoid main() {}\n",
                       varyings=[Varying("TEXCOORD0", "cg_TexCoord0", "vec2")])
        vs = gl._vs_for(it)
        assert vs.splitlines()[:4] == want, vs
    cgc = Interface("cgc", "fragment", "#version 110\nvoid main() {}\n")
    assert gl._vs_for(cgc).startswith("#version 330")        # as before: cgc's GLSL beside 3.30
