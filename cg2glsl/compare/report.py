"""``python -m cg2glsl.compare.report``: compare every vertex and fragment program of NVIDIA's
examples (tests/corpus/nvidia_examples.toml, kind = "cg") with cgc.

Writes build/compare/index.html (a row per program, heat maps for fragments, the GLSL of
both compilers for disagreements) and prints a summary table listing every disagreement
and every program that cannot be compared, with its reason.
"""
from __future__ import annotations

import argparse
import html
import os
import sys
import time

try:
    import tomllib
except ImportError:  # pragma: no cover
    import tomli as tomllib

from .cgc import cgc_path
from .diff import AGREE, CANNOT, DISAGREE, compare_source

EXAMPLES = "/usr/share/doc/nvidia-cg-doc/examples/OpenGL"
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MANIFEST = os.path.join(ROOT, "tests", "corpus", "nvidia_examples.toml")


def corpus(manifest=MANIFEST):
    with open(manifest, "rb") as f:
        data = tomllib.load(f)
    return [p for p in data["program"] if p.get("kind") == "cg" and p.get("stage") in ("vertex", "fragment")]


def _defines(p):
    from ..preprocess import parse_defines
    return parse_defines(p.get("defines") or [])     # NAME alone is NAME=1, as for -D


def run(examples=EXAMPLES, out_dir="build/compare", manifest=MANIFEST, quiet=False):
    from PIL import Image
    os.makedirs(out_dir, exist_ok=True)
    rows = []
    t0 = time.time()
    for p in corpus(manifest):
        path = os.path.join(examples, p["file"])
        t = time.time()
        if not os.path.exists(path):
            rows.append((p, None, 0.0))
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        c = compare_source(text, path, p["entry"], p["stage"], "330", _defines(p), ())
        rows.append((p, c, time.time() - t))
        if c.heatmap is not None:
            Image.fromarray(c.heatmap).save(os.path.join(out_dir, _slug(p) + ".png"))
    elapsed = time.time() - t0
    _write_html(rows, out_dir, elapsed)
    text = summary(rows, elapsed)
    if not quiet:
        print(text)
    return rows, text


def _slug(p):
    return (p["file"].replace("/", "_").rsplit(".", 1)[0] + "_" + p["entry"])


def summary(rows, elapsed):
    n = len(rows)
    agree = sum(1 for _p, c, _t in rows if c is not None and c.status == AGREE)
    dis = [(p, c) for p, c, _t in rows if c is not None and c.status == DISAGREE]
    cannot = [(p, c) for p, c, _t in rows if c is None or c.status == CANNOT]
    lines = [f"cg2glsl vs cgc on NVIDIA's examples: {agree}/{n} agree ({100.0 * agree / max(n, 1):.1f}%), "
             f"{len(dis)} disagree, {len(cannot)} cannot be compared ({elapsed:.1f} s)", ""]
    by_stage = {}
    for p, c, _t in rows:
        s = by_stage.setdefault(p["stage"], [0, 0, 0])
        st = c.status if c is not None else CANNOT
        s[{AGREE: 0, DISAGREE: 1, CANNOT: 2}[st]] += 1
    lines.append("| stage | programs | agree | disagree | cannot compare |")
    lines.append("|---|---|---|---|---|")
    for s, (a, d, k) in sorted(by_stage.items()):
        lines.append(f"| {s} | {a + d + k} | {a} | {d} | {k} |")
    lines.append(f"| all | {n} | {agree} | {len(dis)} | {len(cannot)} |")
    if dis or cannot:
        lines += ["", "| program | entry | stage | result | reason |", "|---|---|---|---|---|"]
        for p, c in dis + cannot:
            reason = c.reason if c is not None else "source not installed"
            st = c.status if c is not None else CANNOT
            lines.append(f"| {p['file']} | {p['entry']} | {p['stage']} | {st} | {reason.replace('|', '/')} |")
    return "\n".join(lines)


def _write_html(rows, out_dir, elapsed):
    e = html.escape
    parts = ["<!doctype html><meta charset=utf-8><title>cg2glsl vs cgc</title>",
             "<style>body{font:14px sans-serif;margin:2em} td,th{border:1px solid #ccc;padding:4px;vertical-align:top}"
             " table{border-collapse:collapse} .agree{background:#dfd} .disagree{background:#fdd}"
             " .cannot{background:#ffd} pre{max-height:30em;overflow:auto;font-size:11px}</style>",
             f"<h1>cg2glsl vs cgc: NVIDIA's Cg examples</h1><pre>{e(summary(rows, elapsed))}</pre>",
             "<p>Fragment heat maps: cgc | cg2glsl | difference (black equal, red &ge; 10&times; the 2/255 tolerance).</p>",
             "<table><tr><th>program</th><th>entry</th><th>stage</th><th>result</th><th>details</th><th>image</th></tr>"]
    for p, c, t in rows:
        st = c.status if c is not None else CANNOT
        cls = {AGREE: "agree", DISAGREE: "disagree", CANNOT: "cannot"}[st]
        reason = c.reason if c is not None else "source not installed"
        img = f"<img src='{_slug(p)}.png' width=390>" if c is not None and c.heatmap is not None else ""
        extra = ""
        if c is not None and st == DISAGREE:
            extra = (f"<details><summary>GLSL</summary><h4>cgc</h4><pre>{e(c.cgc_glsl)}</pre>"
                     f"<h4>cg2glsl</h4><pre>{e(c.ours_glsl)}</pre></details>")
        parts.append(f"<tr class={cls}><td>{e(p['file'])}</td><td>{e(p['entry'])}</td><td>{p['stage']}</td>"
                     f"<td>{st}</td><td>{e(reason)} <small>({t:.2f} s)</small>{extra}</td><td>{img}</td></tr>")
    parts.append("</table>")
    with open(os.path.join(out_dir, "index.html"), "w", encoding="utf-8") as f:
        f.write("\n".join(parts))


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m cg2glsl.compare.report", description=__doc__.split("\n\n")[0])
    ap.add_argument("--examples", default=EXAMPLES)
    ap.add_argument("--out-dir", default="build/compare")
    args = ap.parse_args(argv)
    if cgc_path() is None:
        print("error: cgc (NVIDIA Cg Toolkit) is not installed; apt-get install nvidia-cg-toolkit", file=sys.stderr)
        return 2
    if not os.path.isdir(args.examples):
        print(f"error: NVIDIA's examples are not installed ({args.examples}); apt-get install nvidia-cg-doc",
              file=sys.stderr)
        return 2
    rows, _ = run(args.examples, args.out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main())
