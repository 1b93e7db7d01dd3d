"""docs/img/preset-before-after.png: a RetroArch preset converted by cg2glsl, before and after.

Renders a CRT preset of the libretro corpus (crt-geom by default) from the .glslp cg2glsl
converts it into (``cg2glsl render-preset``), on tests/data/pixelart.png, over 3 frames,
and puts the input (scaled up without filtering) next to the result, in 128 colours. Run it again when the renderer or the converter
changes: ``python scripts/make_preset_image.py [PRESET.cgp]``.
"""
import io
import os
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
PRESET = os.path.join(ROOT, "..", "shared", "corpora", "libretro-dev", "crt", "crt-geom.cgp")
OUT = os.path.join(ROOT, "docs", "img", "preset-before-after.png")
SCALE = 4


def main(argv):
    from cg2glsl.multipass.command import render_preset
    preset = argv[0] if argv else PRESET
    via = argv[1] if len(argv) > 1 else "glsl"
    src = os.path.join(ROOT, "tests", "data", "pixelart.png")
    res = render_preset(preset, src, frames=3, viewport=None, via=via)
    after = np.clip(res.image[..., :3], 0, 1)
    from cg2glsl.multipass.render import load_frames
    before = load_frames(src)[0][..., :3].astype(np.float32) / 255.0
    before = np.repeat(np.repeat(before, SCALE, 0), SCALE, 1)
    gap = np.ones((after.shape[0], 8, 3), np.float32)
    both = np.clip(np.rint(np.concatenate([before, gap, after], 1) * 255), 0, 255).astype(np.uint8)
    # 128 colours, no dithering: a fifth of the bytes, and no visible change at this size
    from PIL import Image
    q = Image.fromarray(both).quantize(128, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE)
    buf = io.BytesIO()
    q.save(buf, format="PNG", optimize=True)
    from cg2glsl.outputs import write_all
    write_all({OUT: buf.getvalue()})
    print(f"{OUT}: {os.path.getsize(OUT)} bytes ({os.path.basename(preset)}, via {via})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
