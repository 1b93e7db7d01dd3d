"""``cg2glsl compare PRESET.cgp --input IMAGE``: the preset through cgc vs through cg2glsl.

The same renderer runs the preset twice on the same frames: once with every pass compiled
by NVIDIA's cgc (``--via cgc``: the oracle), once from the ``.glslp`` that cg2glsl converts
it into. They agree when, in every frame, at least 99.5 % of the pixels are within 2/255 on
every channel. Each pass's output of the last frame is compared too, so a disagreement
names the first pass that differs. A preset that cgc itself cannot run (a program cgc
rejects, GLSL of cgc's that cannot be driven) cannot be compared, and says why.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field

import numpy as np

from .chain import ChainError
from .programs import CannotRender

AGREE, DISAGREE, OURS_FAIL, CANNOT = "agree", "disagree", "cg2glsl fails", "cannot compare"
TOLERANCE = 2.0            # 8-bit steps
MIN_WITHIN = 0.995
FRAMES = 3
SCROLL = (1, 0)            # the input moves a pixel a frame, so PREV differs from the frame


@dataclass
class PresetComparison:
    path: str
    status: str
    reason: str
    passes: int = 0
    frames: list = field(default_factory=list)         # per frame: {"within", "max_diff"}
    pass_metrics: list = field(default_factory=list)   # last frame, per pass
    cgc_image: np.ndarray | None = None
    ours_image: np.ndarray | None = None
    seconds: float = 0.0

    @property
    def agrees(self) -> bool:
        return self.status == AGREE

    def heatmap(self, scale: int = 1) -> np.ndarray | None:
        """cgc | cg2glsl | difference (imgdiff's heat map: blue within tolerance, red to white over)."""
        if self.cgc_image is None or self.ours_image is None:
            return None
        from ..render.imgdiff import heatmap
        a = np.clip(self.cgc_image[..., :3], 0, 1)
        b = np.clip(self.ours_image[..., :3], 0, 1)
        h = heatmap(a, b, TOLERANCE).astype(np.float32) / 255.0
        sep = np.full((a.shape[0], 2, 3), 0.5, np.float32)
        img = np.concatenate([a, sep, b, sep, h], 1)
        return np.repeat(np.repeat(img, scale, 0), scale, 1)


def metrics(a: np.ndarray, b: np.ndarray) -> dict:
    if a.shape != b.shape:
        return {"within": 0.0, "max_diff": 1.0, "shape": f"{a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]}"}
    d = np.abs(np.clip(a, 0, 1) - np.clip(b, 0, 1)).max(-1)
    return {"within": float((d <= TOLERANCE / 255.0 + 1e-6).mean()), "max_diff": float(d.max())}


def compare_preset(path: str, input_path: str, *, frames: int = FRAMES, viewport=None, ctx=None,
                   program_cache=None, convert_cache=None, texture_size: str = "pot") -> PresetComparison:
    import time
    from .command import render_preset
    t0 = time.perf_counter()
    kw = dict(frames=frames, viewport=viewport, scroll=SCROLL, ctx=ctx, program_cache=program_cache,
              texture_size=texture_size)
    try:
        a = render_preset(path, input_path, via="cgc", **kw)
    except (ChainError, CannotRender) as e:
        return PresetComparison(path, CANNOT, str(e), seconds=time.perf_counter() - t0)
    try:
        b = render_preset(path, input_path, via="glsl", convert_cache=convert_cache, **kw)
    except (ChainError, CannotRender) as e:
        return PresetComparison(path, OURS_FAIL, str(e), len(a.passes), cgc_image=a.image,
                                seconds=time.perf_counter() - t0)
    per_frame = [metrics(x, y) for x, y in zip(a.frames, b.frames)]
    per_pass = [metrics(x, y) for x, y in zip(a.pass_images, b.pass_images)]
    ok = all(m["within"] >= MIN_WITHIN for m in per_frame)
    worst = min(per_frame, key=lambda m: m["within"])
    text = (f"{len(per_frame)} frames, worst {100 * worst['within']:.2f}% of pixels within "
            f"{TOLERANCE:g}/255 (max diff {255 * worst['max_diff']:.0f}/255)")
    if not ok:
        bad = [i for i, m in enumerate(per_pass) if m["within"] < MIN_WITHIN]
        if bad:
            text += f"; pass {bad[0]} ({os.path.basename(a_path(path, bad[0]))}) is the first to differ"
    return PresetComparison(path, AGREE if ok else DISAGREE, text, len(a.passes), per_frame, per_pass,
                            a.image, b.image, time.perf_counter() - t0)


def a_path(preset_path: str, index: int) -> str:
    from .presetfile import load_chain
    try:
        return load_chain(preset_path).passes[index].path
    except (ChainError, IndexError):
        return f"pass {index}"


def default_input() -> str:
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return os.path.join(root, "tests", "data", "pixelart.png")
