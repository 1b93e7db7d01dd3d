import math

import numpy as np
import pytest
from PIL import Image

from cg2glsl.render.imgdiff import (
    DiffResult, ImageError, diff_command_main, diff_images, heatmap, load_image, save_png)


def _img(h=8, w=10, value=100):
    a = np.full((h, w, 4), value, dtype=np.uint8)
    a[..., 3] = 255
    return a


def test_identical_images():
    r = diff_images(_img(), _img())
    assert isinstance(r, DiffResult)
    assert r.max_abs == 0 and r.rmse == 0 and math.isinf(r.psnr)
    assert r.fraction_over == 0 and r.passed


def test_metrics_known_values():
    a, b = _img(), _img()
    b[0, 0, 0] += 3            # one pixel 3/255 off in one channel
    b[1, 1, 1] += 2            # one pixel exactly at tolerance
    r = diff_images(a, b, tolerance=2, max_fraction=0.0)
    assert r.pixels == 80 and r.pixels_over == 1
    assert r.fraction_over == pytest.approx(1 / 80)
    assert r.max_abs == pytest.approx(3 / 255)
    assert r.rmse == pytest.approx(math.sqrt((9 + 4) / 255 ** 2 / 320))
    assert r.psnr == pytest.approx(10 * math.log10(1 / r.rmse ** 2))
    assert not r.passed
    assert diff_images(a, b, tolerance=2, max_fraction=0.02).passed
    assert diff_images(a, b, tolerance=3, max_fraction=0.0).passed


def test_float_and_uint8_inputs_agree():
    a = _img()
    r = diff_images(a, a.astype(np.float32) / 255)
    assert r.max_abs < 1e-6 and r.passed


def test_mask_excludes_pixels():
    a, b = _img(), _img()
    b[0, 0] = 0
    mask = np.zeros(a.shape[:2], dtype=bool)
    mask[0, 0] = True
    assert not diff_images(a, b, max_fraction=0).passed
    r = diff_images(a, b, max_fraction=0, mask=mask)
    assert r.passed and r.pixels == 79


def test_size_mismatch():
    with pytest.raises(ImageError, match="size mismatch"):
        diff_images(_img(8, 10), _img(10, 8))
    with pytest.raises(ImageError, match="size mismatch"):
        heatmap(_img(8, 10), _img(10, 8))


def test_rgb_vs_rgba_opaque():
    a = _img()
    assert diff_images(a[..., :3], a).passed


def test_heatmap_shape_and_colors():
    a, b = _img(), _img()
    b[0, 0, 0] += 1      # within tolerance -> blue
    b[1, 1, 0] = 255     # over -> red channel full
    hm = heatmap(a, b)
    assert hm.shape == (8, 10, 3) and hm.dtype == np.uint8
    assert tuple(hm[2, 2]) == (0, 0, 0)
    assert hm[0, 0, 2] > 0 and hm[0, 0, 0] == 0
    assert hm[1, 1, 0] == 255


def test_save_and_load_roundtrip(tmp_path):
    a = _img()
    a[2, 3] = (10, 20, 30, 40)
    p = tmp_path / "x.png"
    save_png(p, a)
    back = load_image(p)
    assert back.shape == (8, 10, 4)
    assert np.allclose(back * 255, a)
    save_png(p, a.astype(np.float32) / 255)      # overwrite, float input
    assert np.allclose(load_image(p) * 255, a)
    assert [f.name for f in tmp_path.iterdir()] == ["x.png"]   # no temp files left


def test_save_png_mode_follows_umask(tmp_path):
    """The atomic write (mkstemp is 0600) must not leave images unreadable to others."""
    import os
    old = os.umask(0o022)
    try:
        save_png(tmp_path / "m.png", _img())
    finally:
        os.umask(old)
    assert (tmp_path / "m.png").stat().st_mode & 0o777 == 0o644


def test_load_errors(tmp_path):
    with pytest.raises(ImageError, match="no such file"):
        load_image(tmp_path / "missing.png")
    txt = tmp_path / "notes.png"
    txt.write_text("this is not an image\n")
    with pytest.raises(ImageError, match="not an image"):
        load_image(txt)
    good = tmp_path / "good.png"
    Image.fromarray(_img(64, 64)).save(good)
    corrupt = tmp_path / "corrupt.png"
    corrupt.write_bytes(good.read_bytes()[:60])
    with pytest.raises(ImageError):
        load_image(corrupt)
    with pytest.raises(ImageError):
        load_image(tmp_path)


def test_grayscale_png_loads(tmp_path):
    p = tmp_path / "g.png"
    Image.fromarray(np.full((4, 5), 51, np.uint8)).save(p)
    img = load_image(p)
    assert img.shape == (4, 5, 3) and np.allclose(img, 0.2)


def test_diff_command_main(tmp_path):
    a, b = _img(), _img()
    b[:2] = 0                                  # 20 of 80 pixels differ
    pa, pb, hm = tmp_path / "a.png", tmp_path / "b.png", tmp_path / "h.png"
    save_png(pa, a)
    save_png(pb, b)
    code, text = diff_command_main(pa, pa, 2, 0.005, None)
    assert code == 0 and "PASS" in text
    code, text = diff_command_main(pa, pb, 2, 0.005, hm)
    assert code == 1 and "FAIL" in text and "20/80" in text
    assert load_image(hm).shape == (8, 10, 3)
    code, _ = diff_command_main(pa, pb, 2, 0.3, None)
    assert code == 0
    code, text = diff_command_main(pa, tmp_path / "nope.png", 2, 0.005, None)
    assert code == 2 and "no such file" in text
    save_png(tmp_path / "small.png", _img(4, 4))
    code, text = diff_command_main(pa, tmp_path / "small.png", 2, 0.005, None)
    assert code == 2 and "size mismatch" in text
