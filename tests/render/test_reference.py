"""NumPy reference renderer (paper's equations) vs ray-traced ground truth.

Measured on 256 x 256 with the scene of cg2glsl.demo.scene (see the
comments at each assert for the numbers at the time of writing; the bounds
leave margin but would catch a wrong sign, a swapped face, a wrong texture
coordinate or a broken filter).
"""

import numpy as np
import pytest

from cg2glsl.demo import scene as S
from cg2glsl.render import groundtruth as G
from cg2glsl.render import reference as R

TOL = 2 / 255 + 1e-6
SIZE = S.DEFAULT_SIZE


def bad_pixels(a, b):
    return np.abs(np.asarray(a, np.float64) - np.asarray(b, np.float64)).max(axis=-1) > TOL


@pytest.fixture(scope="module", params=["bars", "blinds"])
def params(request):
    return request.param


# ------------------------------------------------------- infinite bars: exact

@pytest.mark.parametrize("variant", ["kill", "alpha", "textured"])
def test_infinite_bars_reference_matches_groundtruth(variant, params):
    ref, info = R.render_reference_with_info(variant, params, SIZE)
    gt, codes = G.render_groundtruth_with_info(variant, params, SIZE, samples=1)
    excl = R.exclusion_mask(info)
    # The rule must not hide the picture: measured 1.3-1.4% excluded
    # (0.97% silhouette, 0.3-0.4% decision margin < 1e-3).
    assert excl.mean() < 0.025
    bad = bad_pixels(ref, gt)
    # Measured: 0 pixels differ (even inside the excluded set).
    assert bad[~excl].mean() <= 0.005
    assert bad[~excl].sum() <= 10
    # Same face decisions from the paper's test and from the slab test.
    assert (codes[0] == info.hit)[~excl].mean() >= 0.999


def test_scene_shows_every_hit_kind(params):
    _, info = R.render_reference_with_info("kill", params, SIZE)
    frac = np.bincount(info.hit[info.covered], minlength=4) / info.covered.sum()
    # Measured bars: none 12.7%, top 35.0%, right 9.5%, left 42.7%;
    # blinds: none 11.0%, top 70.0%, right 2.6%, left 16.4%.
    assert (frac[[R.NONE, R.TOP, R.RIGHT, R.LEFT]] > 0.02).all()
    assert 0.5 < info.covered.mean() < 0.95     # measured 0.735


def test_alpha_variant_equals_kill_when_opaque():
    a = R.render_reference("alpha", None, SIZE)
    k = R.render_reference("kill", None, SIZE)
    assert np.abs(a - k).max() < 1e-6
    half = R.render_reference("alpha", {"slatOpacity": 0.5}, SIZE)
    assert np.abs(half - k).max() > 0.1


def test_textured_differs_from_untextured_and_gt_would_catch_wrong_coordinates():
    ref, info = R.render_reference_with_info("textured", None, SIZE)
    # Wrong side coordinates (no hit-depth shift of v) must be detected by
    # the ground truth: use the textureScale that makes v matter more.
    U = S.all_uniforms(SIZE, {"textureScale": [1.0, 2.0]})
    gt, _ = G.render_groundtruth_with_info("textured", None, SIZE, uniforms=U)
    good, info2 = R.render_reference_with_info("textured", None, SIZE, uniforms=U)
    excl = R.exclusion_mask(info2)
    assert bad_pixels(good, gt)[~excl].mean() <= 0.005
    # A deliberately broken variant of the ground truth's texture rule
    # (sides textured like the top) disagrees on side pixels.
    eye, dirs = R.pixel_rays(U, SIZE)
    code, p, k, _ = G.trace(eye, dirs[0], U, False)
    side = (code == R.RIGHT) | (code == R.LEFT)
    wrong = G.shade(np.where(side, R.TOP, code), p, k, U, True)
    right = G.shade(code, p, k, U, True)
    assert np.abs(wrong - right).max(axis=-1)[side].mean() > 0.02
    kill = R.render_reference("kill", None, SIZE)
    assert np.abs(ref - kill).max(axis=-1)[info.hit != R.NONE].mean() > 0.05


# ----------------------------------------------------------- finite bars

def test_finite_bars_clipped_ends_exact_kill_not(params):
    gt, _ = G.render_groundtruth_with_info("kill", params, SIZE, finite_bars=True)
    kill, kinfo = R.render_reference_with_info("kill", params, SIZE)
    clip, cinfo = R.render_reference_with_info("clipped_ends", params, SIZE)
    kbad = bad_pixels(kill, gt) & ~R.exclusion_mask(kinfo)
    cbad = bad_pixels(clip, gt) & ~R.exclusion_mask(cinfo)
    # Measured: kill (infinite bars) 20.2% (bars) / 22.1% (blinds) of all
    # pixels wrong (phantom bars beyond barExtent = [6, 60]), clipped_ends 0.
    assert kbad.mean() > 0.15
    assert cbad.mean() <= 0.0005
    # Inside the bars' extent the only difference is the end artifact:
    # beams leaving through v = 60 before reaching a side.  Measured
    # bars 0.37% (116 of 31458 px), blinds 0.05% of in-extent pixels.
    v = kinfo.uv[..., 1]
    ext = S.BAR_EXTENT
    inside = kinfo.covered & (v >= ext[0]) & (v <= ext[1])
    assert kbad[inside].mean() < 0.01
    assert cbad[inside].sum() <= 5
    if params == "bars":
        assert kbad[inside].mean() > 0.002
    # End faces are visible at the near end (v = 6) and drawn.
    assert (cinfo.hit == R.START).mean() > 0.01          # measured 2.9%


def test_clipped_ends_with_full_extent_equals_kill():
    full = {"barExtent": [0.0, S.QUAD_SIZE[1]]}
    a = R.render_reference("clipped_ends", full, SIZE)
    b, info = R.render_reference_with_info("kill", full, SIZE)
    excl = R.exclusion_mask(info)
    assert bad_pixels(a, b)[~excl].mean() <= 0.0005


# ------------------------------------------------------------ antialiased

@pytest.fixture(scope="module")
def aa_images():
    gt8 = G.render_groundtruth("kill", "bars", SIZE, samples=8)
    aa, info = R.render_reference_with_info("antialiased", "bars", SIZE)
    kill = R.render_reference("kill", "bars", SIZE)
    return gt8, aa, kill, info


def test_antialiased_closer_to_supersampled_truth_at_distance(aa_images):
    gt8, aa, kill, info = aa_images
    excl = R.exclusion_mask(info)
    far = info.covered & ~excl & (info.footprint > 0.5)   # > half a bar per pixel
    assert far.sum() > 1000                               # measured 2649 px
    err_aa = np.abs(aa - gt8)[..., :3][far].mean()
    err_kill = np.abs(kill - gt8)[..., :3][far].mean()
    # Measured: aa 0.0063, kill 0.0796, ratio 0.079.
    assert err_kill > 0.04
    assert err_aa < 0.015
    assert err_aa / err_kill < 0.2


def test_antialiased_not_worse_near(aa_images):
    gt8, aa, kill, info = aa_images
    near = info.covered & ~R.exclusion_mask(info) & (info.footprint < 0.25)
    err_aa = np.abs(aa - gt8)[..., :3][near].mean()
    err_kill = np.abs(kill - gt8)[..., :3][near].mean()
    # Measured: aa 0.0013, kill 0.0133 (jagged slat edges).
    assert err_aa < 0.5 * err_kill


def test_derivative_modes_close():
    a = R.render_reference("antialiased", None, SIZE, derivatives="fine")
    b = R.render_reference("antialiased", None, SIZE, derivatives="coarse")
    d = np.abs(a - b).max(axis=-1)
    # Measured: max 0.022, 0.6% of pixels over 1/255.
    assert (d > TOL).mean() < 0.005
    with pytest.raises(ValueError):
        R.render_reference("antialiased", None, SIZE, derivatives="sideways")


# ------------------------------------------------------------ exclusion rule

def test_neighbourhood_straddles_rule():
    m = np.zeros((6, 6), dtype=bool)
    m[2:, 2:] = True
    s = R.neighbourhood_straddles(m)
    assert s[1, 1] and s[2, 2] and s[1, 4] and s[4, 1]
    assert not s[0, 0] and not s[4, 4] and not s[5, 5] and not s[0, 5]


def test_exclusion_rule_includes_small_margins():
    _, info = R.render_reference_with_info("kill", None, SIZE)
    small = info.margin < 1e-3
    assert R.exclusion_mask(info, tau=1e-3)[small].all()
    assert R.exclusion_mask(info, tau=0.0).sum() < R.exclusion_mask(info).sum()


def test_reference_shape_and_orientation():
    img, info = R.render_reference_with_info("kill", None, (64, 32))
    assert img.shape == (32, 64, 4) and img.dtype == np.float32
    # Row 0 is the top: the far end of the quad and the sky are at the top.
    assert not info.covered[0].any() and info.covered[-1].any()
