"""The HTML reports, opened in a real browser (headless Chromium through the DevTools protocol).

Each report is generated small (a few rows: the same writer as the full report) under
build/test-artifacts/, loaded in Chromium, and must show every image and log no error
(console errors, exceptions, failed loads). A screenshot of the first screen is kept next
to it (build/test-artifacts/<report>.png) for people to look at.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest

from cg2glsl.tools.browser import BrowserMissing, browser_path, check_page

ROOT = Path(__file__).resolve().parents[2]
ART = ROOT / "build" / "test-artifacts"
CORPUS = Path(os.environ.get("CG2GLSL_LIBRETRO", ROOT.parent / "shared" / "corpora" / "libretro-dev"))
EXAMPLES = Path(os.environ.get("CG2GLSL_CG_EXAMPLES", "/usr/share/doc/nvidia-cg-doc/examples/OpenGL"))

pytestmark = [
    pytest.mark.render,
    pytest.mark.skipif(browser_path() is None,
                       reason="no Chromium (make setup installs Debian's chromium; or set CG2GLSL_CHROMIUM)"),
]


def _open(page: Path, name: str):
    shot = ART / f"{name}.png"
    try:
        c = check_page(str(page), str(shot))
    except BrowserMissing as e:
        pytest.skip(str(e))
    assert c.images, f"{page}: no images on the page"
    assert not c.broken_images, f"{page}: images that do not load: {c.broken_images}"
    assert not c.errors, f"{page}: the browser reports errors: {c.errors}"
    assert shot.stat().st_size > 1000
    return c


def test_browser_check_sees_broken_images_and_errors(tmp_path):
    (tmp_path / "ok.png").write_bytes((ROOT / "tests" / "data" / "pixelart.png").read_bytes())
    page = tmp_path / "index.html"
    page.write_text("<!doctype html><meta charset=utf-8><title>t</title><link rel=icon href='data:,'>"
                    "<img src='ok.png'><img src='gone.png'><script>console.error('bad')</script>")
    c = check_page(str(page))
    assert [i["src"] for i in c.broken_images] == ["gone.png"]
    assert any("bad" in e for e in c.errors) and any("gone.png" in e for e in c.errors)


@pytest.mark.skipif(not CORPUS.is_dir(), reason=f"libretro corpus not found at {CORPUS}")
@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
def test_preset_report_in_a_browser(ctx):
    from cg2glsl.multipass import report
    from cg2glsl.multipass.compare import compare_preset
    from cg2glsl.multipass.presetfile import load_chain
    from cg2glsl.multipass.chain import ChainError
    picked = []
    for p in report.presets(str(CORPUS)):            # the first few short presets, whatever they are
        try:
            if len(load_chain(p).passes) <= 2:
                picked.append(p)
        except ChainError:
            continue
        if len(picked) == 4:
            break
    rows = [compare_preset(p, report.default_input(), viewport=(128, 96), ctx=ctx) for p in picked]
    assert any(r.cgc_image is not None for r in rows)
    page = report.write_report(rows, str(ART / "presets"), root=str(CORPUS))
    _open(Path(page), "presets")


def test_demo_report_in_a_browser(ctx):
    from cg2glsl.demo import run
    out = ART / "demo"
    run.run(size=(64, 64), out=out, targets=("330",), echo=lambda *a: None)
    _open(out / "index.html", "demo")


@pytest.mark.skipif(not EXAMPLES.is_dir(), reason=f"NVIDIA examples not installed at {EXAMPLES}")
@pytest.mark.skipif(shutil.which("cgc") is None, reason="cgc (nvidia-cg-toolkit) is not installed")
def test_compare_report_in_a_browser(ctx, tmp_path):
    from cg2glsl.compare import report
    frags = [p for p in report.corpus() if p["stage"] == "fragment"][:3]
    manifest = tmp_path / "m.toml"
    lines = []
    for p in frags:
        lines += ["[[program]]"] + [f"{k} = {_toml(v)}" for k, v in p.items()]
    manifest.write_text("\n".join(lines) + "\n")
    out = ART / "compare"
    report.run(str(EXAMPLES), str(out), str(manifest), quiet=True)
    _open(out / "index.html", "compare")


def _toml(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml(x) for x in v) + "]"
    return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"') + '"'
