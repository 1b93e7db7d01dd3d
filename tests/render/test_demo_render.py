"""The compiler's GLSL for the GrateShader demo, rendered with moderngl, vs the NumPy reference.

Rule (the issue's): for every variant, parameter set and GLSL target the render agrees with
``cg2glsl.render.reference`` on at least 99.5 % of the compared pixels within 2/255 (any
channel).  Compared pixels are all pixels except those the exclusion rule
(``reference.exclusion_mask``) drops:

  (a) pixels whose 3 x 3 neighbourhood straddles the quad's coverage boundary -- the
      silhouette, decided by GL's tie rule and sub-pixel vertex rounding, and
  (b) pixels whose geometry decision (hit / miss, which face, frac() wrap, bar ends) is
      within ``tau = 1e-3`` bar units of its threshold, where float32 on the GPU and float64
      in the reference may legitimately decide differently.

The rule is tested below: it drops a small, bounded share of the image (measured 1.0-1.4 %
at 256 x 256, bound 2.5 %), and it does not hide a deliberately broken shader.

On failure the render, the reference and a heat map are saved under pytest's tmp_path.
"""

from __future__ import annotations

import numpy as np
import pytest

from cg2glsl.demo import run, scene as S
from cg2glsl.render import harness as H, imgdiff as D, reference as R

pytestmark = pytest.mark.render

SIZE = S.DEFAULT_SIZE
CASES = run.cases()
CASE_IDS = [c.key for c in CASES]


@pytest.fixture(scope="module")
def translations():
    """Every demo program translated (and validated when glslangValidator is there)."""
    return run.translate_all()


@pytest.fixture(params=run.TARGETS)
def target(request, ctx):
    if request.param not in H.supported_targets(ctx):
        pytest.skip(f"this OpenGL context cannot compile GLSL {request.param}")
    return request.param


def programs(translations, case, target):
    v = S.get_variant(case.variant)
    vt = translations[(v.vertex_path.name, target)]
    ft = translations[(v.fragment_path.name, target)]
    for tr in (vt, ft):
        assert tr.ok, f"{tr.path.name} -> {target} failed:\n" + "\n".join(tr.messages)
    return vt.result, ft.result


def save_failure(tmp_path, name, actual, cmp) -> str:
    D.save_png(tmp_path / f"{name}_actual.png", actual)
    D.save_png(tmp_path / f"{name}_expected.png", cmp.reference)
    D.save_png(tmp_path / f"{name}_diff.png", run.masked_heatmap(actual, cmp.reference, cmp.excluded))
    return f"images: {tmp_path}/{name}_{{actual,expected,diff}}.png"


# ------------------------------------------------------------------ the rule

def test_all_programs_translate_and_validate(translations):
    assert len(translations) == len(run.cg_programs()) * len(run.TARGETS)
    for (name, target), tr in translations.items():
        assert tr.ok, f"{name} -> {target}:\n" + "\n".join(tr.messages)


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_render_matches_reference(ctx, translations, case, target, tmp_path):
    vr, fr = programs(translations, case, target)
    res = run.render_case(ctx, case, target, SIZE, vertex=vr, fragment=fr)
    cmp = run.compare_to_reference(res.rgba_float, case, SIZE)
    # The picture is not trivial: the slats cover a good part of the image.
    clear = np.asarray(S.get_variant(case.variant).clear_color, np.float32)
    assert (np.abs(res.rgba_float - clear).max(axis=-1) > 0.05).mean() > 0.4
    if not cmp.passed:
        where = save_failure(tmp_path, f"{case.key}_{target}", res.rgba_float, cmp)
        pytest.fail(f"{case.key} GLSL {target}: {cmp.diff.report()}; excluded "
                    f"{100 * cmp.excluded.mean():.2f}%; {where}")
    assert cmp.diff.fraction_over <= run.MAX_FRACTION


@pytest.mark.parametrize("case", CASES, ids=CASE_IDS)
def test_exclusion_rule_is_small_and_bounded(case):
    _, info = run.reference(case, SIZE)
    excl = R.exclusion_mask(info)
    silhouette = R.neighbourhood_straddles(info.covered)
    margin = info.margin < R.DEFAULT_TAU
    # The rule is exactly (a) | (b) ...
    assert np.array_equal(excl, silhouette | margin)
    # ... and bounded: measured silhouette 0.97 %, margins 0.3-0.4 % (0 for antialiased,
    # which makes no decisions), total 0.97-1.38 %.
    assert silhouette.mean() < 0.012
    assert margin.mean() < 0.01
    assert 0.005 < excl.mean() <= run.MAX_EXCLUDED
    # Margin exclusions sit on covered pixels only (no decisions outside the quad).
    assert not (margin & ~info.covered).any()


# ------------------------------------------------- the rule does not hide bugs

BROKEN_UNIFORMS = [
    # (case key, uniform overrides): measured fraction of pixels over 2/255.
    ("kill-bars", {"h": 2.0}),                         # 1.8 %
    ("kill-blinds", {"lightColor": S.LIGHT["lightColor"] * 1.03}),  # 63.6 %
    ("alpha-bars-translucent", {"slatOpacity": 0.62}),  # 25.7 %
    ("textured-bars", {"textureScale": [1.0, 0.13]}),  # 50.9 %
    ("antialiased-bars", {"s": 0.6}),                  # 16.4 %
    ("clipped_ends-bars", {"barExtent": [6.0, 40.0]}),  # 3.6 %
]


@pytest.mark.parametrize("key,overrides", BROKEN_UNIFORMS, ids=[k for k, _ in BROKEN_UNIFORMS])
def test_wrong_uniform_value_fails(ctx, translations, key, overrides):
    case = next(c for c in CASES if c.key == key)
    vr, fr = programs(translations, case, "330")
    res = run.render_case(ctx, case, "330", SIZE, vertex=vr, fragment=fr, uniforms=overrides)
    cmp = run.compare_to_reference(res.rgba_float, case, SIZE)
    assert not cmp.passed, cmp.diff.report()
    assert cmp.diff.fraction_over > 2 * run.MAX_FRACTION


def test_broken_glsl_fails(ctx, translations, target):
    """A one-token change in the generated GLSL (the left face's normal) is caught."""
    case = next(c for c in CASES if c.key == "kill-bars")
    vr, fr = programs(translations, case, target)
    good = "N = -vec3(1.0, 0.0, 0.0);"
    assert good in fr.glsl
    broken = H.Program(fr.glsl.replace(good, "N = vec3(1.0, 0.0, 0.0);"), fr.reflection)
    res = run.render_case(ctx, case, target, SIZE, vertex=vr, fragment=broken)
    cmp = run.compare_to_reference(res.rgba_float, case, SIZE)
    assert not cmp.passed
    assert cmp.diff.fraction_over > 0.1                # measured 31.5 %


def test_wrong_blend_state_fails(ctx, translations):
    """The alpha variant needs separate alpha factors: plain glBlendFunc(SRC_ALPHA, ...)
    leaves alpha = a^2 + (1 - a) != 1 where translucent slats are drawn."""
    case = next(c for c in CASES if c.key == "alpha-bars-translucent")
    vr, fr = programs(translations, case, "330")
    res = run.render_case(ctx, case, "330", SIZE, vertex=vr, fragment=fr, blend="alpha")
    cmp = run.compare_to_reference(res.rgba_float, case, SIZE)
    assert not cmp.passed
    ok = run.render_case(ctx, case, "330", SIZE, vertex=vr, fragment=fr, blend="alpha-separate")
    assert run.compare_to_reference(ok.rgba_float, case, SIZE).passed


def test_antialiased_derivative_emulation_is_reported(ctx, translations):
    case = next(c for c in CASES if c.variant == "antialiased")
    vr, fr = programs(translations, case, "330")
    res = run.render_case(ctx, case, "330", SIZE, vertex=vr, fragment=fr)
    cmp = run.compare_to_reference(res.rgba_float, case, SIZE)
    assert cmp.derivatives in ("fine", "coarse")
