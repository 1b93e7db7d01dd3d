"""``python -m cg2glsl.multipass.report`` (``make preset-report``): every preset of a corpus
compared (cgc's passes vs cg2glsl's .glslp) into ``build/presets/index.html``.

One row per preset: the input (before), cgc's and cg2glsl's output (after), the heat map
of their difference, the verdict and its reason; a summary that counts each verdict and
lists the reasons. Images are small PNGs next to the page.
"""
from __future__ import annotations

import argparse
import collections
import glob
import html
import os
import re
import sys
import time

from .compare import AGREE, CANNOT, DISAGREE, FRAMES, OURS_FAIL, compare_preset, default_input

CORPUS = os.environ.get("CG2GLSL_LIBRETRO", os.path.join(
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "..", "shared",
    "corpora", "libretro-dev"))
ORDER = (AGREE, DISAGREE, OURS_FAIL, CANNOT)
CSS = {AGREE: "agree", DISAGREE: "disagree", OURS_FAIL: "ours", CANNOT: "cannot"}


def presets(root: str) -> list[str]:
    return sorted(glob.glob(os.path.join(root, "**", "*.cgp"), recursive=True))


def _slug(path: str, root: str | None) -> str:
    rel = os.path.relpath(path, root) if root else os.path.basename(path)
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", rel).rsplit(".", 1)[0]


def summary(rows, elapsed: float | None = None) -> str:
    n = len(rows)
    counts = collections.Counter(c.status for c in rows)
    head = f"{n} presets: " + ", ".join(f"{counts.get(s, 0)} {s}" for s in ORDER)
    if elapsed is not None:
        head += f" ({elapsed:.1f} s)"
    reasons = collections.Counter()
    for c in rows:
        if c.status != AGREE:
            reasons[(c.status, _reason_kind(c.reason))] += 1
    lines = [head]
    for (st, r), k in reasons.most_common():
        lines.append(f"  {k:4d}  {st}: {r}")
    return "\n".join(lines)


def _reason_kind(reason: str) -> str:
    """A reason without the file names and numbers that make each one unique."""
    r = re.sub(r"\S+\.(cgp|cg|glslp|glsl|png)\b", "FILE", reason)
    r = re.sub(r"(?<![A-Za-z_])\d+(\.\d+)?", "N", r)
    return r.split("\n")[0][:160]


def write_report(rows, out_dir: str, **kw) -> str:
    """Write the page and its images under out_dir, all together or none (outputs.py): the page's path."""
    from ..outputs import Outputs
    page, files = report_files(rows, out_dir, **kw)
    with Outputs(create_under=out_dir) as out:
        for path, data in files.items():
            out.add(path, data)
    return page


def report_files(rows, out_dir: str, *, title: str = "cg2glsl vs cgc: RetroArch presets",
                 root: str | None = None, input_path: str | None = None,
                 elapsed: float | None = None) -> tuple[str, dict]:
    """(the page's path, {path: bytes or text} of the page and its images), nothing written."""
    from ..render.imgdiff import png_bytes
    img_dir = os.path.join(out_dir, "img")
    input_path = input_path or default_input()
    files: dict = {}
    with open(input_path, "rb") as fh:
        files[os.path.join(img_dir, "input.png")] = fh.read()
    e = html.escape
    parts = ["<!doctype html><html lang=en><head><meta charset=utf-8>",
             f"<title>{e(title)}</title><link rel=icon href='data:,'>",
             "<style>body{font:14px sans-serif;margin:1.5em} table{border-collapse:collapse}"
             " td,th{border:1px solid #ccc;padding:4px;vertical-align:top} img{image-rendering:pixelated}"
             " .agree{background:#dfd} .disagree{background:#fdd} .ours{background:#fed} .cannot{background:#eee}"
             " small{color:#555}</style></head><body>",
             f"<h1>{e(title)}</h1>",
             "<p>Each preset rendered twice by cg2glsl's headless RetroArch pipeline on the same frames: "
             "its passes compiled by NVIDIA's cgc, and the <code>.glslp</code> cg2glsl converts it into. "
             "Heat map: black equal, blue within 2/255, red to white over.</p>",
             f"<pre>{e(summary(rows, elapsed))}</pre>",
             "<table><tr><th>preset</th><th>before</th><th>cgc</th><th>cg2glsl</th><th>difference</th>"
             "<th>verdict</th></tr>"]
    for c in rows:
        slug = _slug(c.path, root)
        cells = []
        for tag, img in (("cgc", c.cgc_image), ("ours", c.ours_image)):
            if img is not None:
                files[os.path.join(img_dir, f"{slug}.{tag}.png")] = png_bytes(img)
                cells.append(f"<td><img src='img/{e(slug)}.{tag}.png' width={min(256, img.shape[1])} "
                             f"alt='{tag} output'></td>")
            else:
                cells.append("<td></td>")
        h = c.heatmap()
        if h is not None:
            w = h.shape[1] // 3
            files[os.path.join(img_dir, f"{slug}.diff.png")] = png_bytes(h[:, -w:])
            diff = f"<td><img src='img/{e(slug)}.diff.png' width={min(256, w)} alt='difference'></td>"
        else:
            diff = "<td></td>"
        name = os.path.relpath(c.path, root) if root else os.path.basename(c.path)
        per_pass = ""
        if c.pass_metrics:
            per_pass = "<br><small>each pass, last frame: " + " | ".join(
                f"{100 * m['within']:.1f}%" for m in c.pass_metrics) + " within 2/255</small>"
        parts.append(f"<tr class={CSS[c.status]}><td>{e(name)}<br><small>{c.passes} passes, "
                     f"{c.seconds:.1f} s</small></td><td><img src='img/input.png' width=96 alt='input'></td>"
                     + "".join(cells) + diff + f"<td><b>{e(c.status)}</b><br>{e(c.reason)}{per_pass}</td></tr>")
    parts.append("</table></body></html>")
    page = os.path.join(out_dir, "index.html")
    files[page] = "\n".join(parts)
    return page, files


def run(root: str = CORPUS, out_dir: str = "build/presets", *, input_path: str | None = None,
        max_passes: int | None = None, limit: int | None = None, viewport=None, echo=print):
    from ..render.harness import get_context
    from .chain import ChainError
    from .presetfile import load_chain
    from .compare import PresetComparison
    ctx = get_context(330)
    cache: dict = {}
    converted: dict = {}
    input_path = input_path or default_input()
    rows = []
    t0 = time.perf_counter()
    for path in presets(root)[:limit]:
        if max_passes is not None:
            try:
                n = len(load_chain(path).passes)
            except ChainError as e:
                rows.append(PresetComparison(path, CANNOT, str(e)))
                continue
            if n > max_passes:
                rows.append(PresetComparison(path, CANNOT, f"more than {max_passes} passes", n))
                continue
        rows.append(compare_preset(path, input_path, viewport=viewport, ctx=ctx, program_cache=cache,
                                   convert_cache=converted))
    elapsed = time.perf_counter() - t0
    page = write_report(rows, out_dir, root=root, input_path=input_path, elapsed=elapsed)
    echo(summary(rows, elapsed))
    echo(f"report: {page}")
    return rows


def compare_preset_command(path, input_path=None, *, frames=FRAMES, viewport=None, heatmap_path=None,
                           report_dir=None) -> tuple[int, str]:
    """``cg2glsl compare PRESET.cgp``: (exit status, text). 0 agree, 1 disagree or cannot compare, 2 usage
    (a missing preset or image), 3 environment (cgc missing, no OpenGL). The heat map and the report are
    staged together (outputs.py): on an error neither is written (an OutputError propagates to the CLI)."""
    from ..compare.cgc import cgc_path
    from ..exits import ENVIRONMENT, FAILED, OK, USAGE
    from ..outputs import Outputs
    from ..render.harness import RenderUnavailable
    from ..render.imgdiff import png_bytes
    if not os.path.isfile(path):
        return USAGE, f"{path}: error: cannot read: no such file"
    input_path = input_path or default_input()
    if not os.path.isfile(input_path):
        return USAGE, f"{input_path}: error: cannot read: no such file"
    if cgc_path() is None:
        return ENVIRONMENT, ("error: cgc (NVIDIA Cg Toolkit) is not installed, so there is nothing to compare "
                             "with; install nvidia-cg-toolkit (Debian non-free)")
    try:
        c = compare_preset(path, input_path, frames=frames, viewport=viewport)
    except RenderUnavailable as e:
        return ENVIRONMENT, f"{path}: cannot compare: no OpenGL context: {e}"
    label = {AGREE: "agrees with cgc", DISAGREE: "DISAGREES with cgc", OURS_FAIL: "cg2glsl cannot render it",
             CANNOT: "cannot compare"}[c.status]
    lines = [f"{path}: {c.passes} passes: {label}: {c.reason}"]
    with Outputs(create_under=report_dir) as out:
        if heatmap_path:
            h = c.heatmap(2)
            if h is not None:
                out.add(heatmap_path, png_bytes(h))
                lines.append(f"heat map (cgc | cg2glsl | difference): {heatmap_path}")
            else:
                lines.append("no heat map: the preset did not render both ways")
        if report_dir:
            page, files = report_files([c], report_dir, title=f"cg2glsl vs cgc: {os.path.basename(path)}",
                                       input_path=input_path)
            for p, data in files.items():
                out.add(p, data)
            lines.append(f"report: {page}")
    return (OK if c.agrees else FAILED), "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m cg2glsl.multipass.report", description=__doc__.split("\n\n")[0])
    ap.add_argument("--corpus", default=CORPUS, help="folder of .cgp presets (default: %(default)s)")
    ap.add_argument("--out-dir", default="build/presets")
    ap.add_argument("--input", default=None, help="input image (default: tests/data/pixelart.png)")
    ap.add_argument("--max-passes", type=int, default=None, help="skip presets with more passes")
    ap.add_argument("--limit", type=int, default=None, help="only the first N presets")
    a = ap.parse_args(argv)
    from ..compare.cgc import cgc_path
    if cgc_path() is None:
        print("error: cgc (NVIDIA Cg Toolkit) is not installed; apt-get install nvidia-cg-toolkit", file=sys.stderr)
        return 2
    if not os.path.isdir(a.corpus):
        print(f"error: no preset corpus at {a.corpus}", file=sys.stderr)
        return 2
    run(a.corpus, a.out_dir, input_path=a.input, max_passes=a.max_passes, limit=a.limit)
    return 0


if __name__ == "__main__":
    sys.exit(main())
