"""Every Cg standard-library function, cgc against cg2glsl (compare/stdlib.py)."""
import shutil
import time

import pytest

pytestmark = pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")


# The constructs each target lacks (cg2glsl refuses them with a diagnostic that says so; docs/stdlib.md):
# a refusal anywhere else, or of anything else, is a disagreement.
LACKS = {
    "110": {"tex (1D)", "tex (2D)", "tex (3D)", "tex (CUBE)"},          # texNDsize: textureSize is 1.30
    "120": {"tex (1D)", "tex (2D)", "tex (3D)", "tex (CUBE)"},
    "330": set(),
    "450": set(),
    "300es": {"tex (1D)", "tex (RECT)"},                               # ES has no 1D or RECT samplers
    "100es": {"tex (1D)", "tex (2D)", "tex (3D)", "tex (CUBE)", "tex (RECT)", "tex (2DSHADOW)"},
    # the targets of geometry/tessellation stages, rendered too (Mesa's core context runs ES 3.2)
    "150": set(),
    "400": set(),
    "320es": {"tex (1D)", "tex (RECT)"},
}


@pytest.mark.parametrize("target", sorted(LACKS))
def test_whole_stdlib_agrees_with_cgc(target):
    # every probe on every target (about 2 s a target; 100es runs half/fixed overloads apart)
    from cg2glsl.compare import stdlib
    res = stdlib.run_all(target=target)
    line, bad = stdlib.summary(res, target)
    print(line)
    assert not bad, [(r.probe.name, r.probe.part, r.reason, r.bad[:3]) for r in bad]
    assert {r.probe.name for r in res if r.status == stdlib.LACKS} == LACKS[target], line
    assert len(res) >= 71


def test_summary_counts_refusals_apart_from_disagreements():
    from cg2glsl.compare import stdlib
    p = stdlib.probes()[0]
    res = [stdlib.ProbeResult(p, "agree"), stdlib.ProbeResult(p, stdlib.LACKS, "needs GLSL 1.30 or later"),
           stdlib.ProbeResult(p, "disagree", "3 values differ")]
    line, bad = stdlib.summary(res, "110")
    assert "1 agree, 1 refused as the target lacks them (abs), 1 disagree" in line, line
    assert bad == [res[2]]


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


def test_vertex_shader_matches_the_fragment_version():
    # the fragment program's target comes from its reflection ("target"), not from its #version line
    from cg2glsl.compare import gl
    from cg2glsl.compare.iface import Interface, Varying
    for target, want in [("110", ["#version 110", "attribute vec4 h_pos;", "attribute vec4 h_v0;",
                                  "varying vec2 cg_TexCoord0;"]),
                         ("100es", ["#version 100", "attribute vec4 h_pos;", "attribute vec4 h_v0;",
                                    "varying vec2 cg_TexCoord0;"]),
                         ("300es", ["#version 300 es", "in vec4 h_pos;", "in vec4 h_v0;", "out vec2 cg_TexCoord0;"]),
                         ("150", ["#version 150 core", "#extension GL_ARB_separate_shader_objects : require",
                                  "in vec4 h_pos;", "in vec4 h_v0;"]),
                         ("450", ["#version 450 core", "in vec4 h_pos;", "in vec4 h_v0;",
                                  "layout(location = 0) out vec2 cg_TexCoord0;"])]:
        it = Interface("cg2glsl", "fragment", "void main() {}\n", target=target,
                       varyings=[Varying("TEXCOORD0", "cg_TexCoord0", "vec2")])
        vs = gl._vs_for(it)
        assert vs.splitlines()[:4] == want, vs
    cgc = Interface("cgc", "fragment", "#version 110\nvoid main() {}\n")
    assert gl._vs_for(cgc).startswith("#version 330")        # as before: cgc's GLSL beside 3.30
