"""Write the two small test images of the preset render tests (tests/data/), reproducibly.

photo.png (96x80): a photo-like scene -- sky gradient, a sun with a soft edge, hills with
noise texture, a lake reflecting the sky -- so smooth gradients, soft and hard edges and
fine detail all occur. pixelart.png (64x48): native-resolution pixel art -- a 16x16 robot sprite with a 6-colour palette,
drawn three times (once at 2x) over a dithered sky and a brick ground, one pixel per texel:
what CRT and pixel-art scalers are made for.
"""
import os
import sys

import numpy as np
from PIL import Image

OUT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "tests", "data")


def photo(w=96, h=80):
    rng = np.random.default_rng(7)
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    u, v = x / (w - 1), y / (h - 1)
    sky = np.stack([0.35 + 0.4 * v, 0.55 + 0.3 * v, 0.95 - 0.2 * v], -1)
    img = sky.copy()
    d = np.hypot(x - 0.72 * w, y - 0.25 * h)
    sun = np.clip((9.0 - d) / 3.0, 0, 1)[..., None]
    img = img * (1 - sun) + np.array([1.0, 0.92, 0.6]) * sun
    hill = 0.55 * h + 6 * np.sin(u * 7.0) + 3 * np.sin(u * 19.0 + 1)
    noise = rng.normal(0, 0.05, (h, w, 1))
    ground = np.stack([0.25 + 0.3 * u, 0.45 - 0.15 * v, 0.15 + 0.05 * u], -1) + noise
    m = (y > hill)[..., None]
    img = np.where(m, ground, img)
    lake = (y > 0.8 * h)[..., None]
    refl = sky[::-1] * 0.7 + 0.1 * np.sin(x * 0.9)[..., None] * 0.3
    img = np.where(lake, refl, img)
    return np.clip(np.rint(img * 255), 0, 255).astype(np.uint8)


SPRITE = [           # a small robot
    ".......55.......",
    ".......33.......",
    "...0000000000...",
    "..011111111110..",
    "..015501105510..",
    "..015501105510..",
    "..011111111110..",
    "..011222222110..",
    "...0000000000...",
    ".....044440.....",
    "..000444444000..",
    ".0440444444044..",
    ".0440411114044..",
    "..00.444444.00..",
    ".....00..00.....",
    "....000..000....",
]
PALETTE = np.array([[24, 20, 37], [228, 59, 68], [247, 118, 34], [254, 231, 97],
                    [99, 199, 77], [44, 232, 245]], dtype=np.uint8)


def pixelart(w=64, h=48):
    y, x = np.mgrid[0:h, 0:w]
    img = np.where(((x + y) % 2 == 0)[..., None] & (y < 20)[..., None],
                   np.array([44, 232, 245], np.uint8), np.array([38, 170, 210], np.uint8))
    img = np.where((y >= 20)[..., None], np.array([38, 170, 210], np.uint8), img).astype(np.uint8)
    ground = y >= 36
    brick = ((y - 36) % 4 == 0) | (((x + 4 * (((y - 36) // 4) % 2)) % 8) == 0)
    img[ground] = (116, 63, 57)
    img[ground & brick] = (24, 20, 37)
    spr = np.array([[c != "." for c in row] for row in SPRITE])
    col = np.array([[int(c) if c != "." else 0 for c in row] for row in SPRITE])

    def put(x0, y0, s):
        m = np.repeat(np.repeat(spr, s, 0), s, 1)
        c = PALETTE[np.repeat(np.repeat(col, s, 0), s, 1)]
        hh, ww = m.shape
        region = img[y0:y0 + hh, x0:x0 + ww]
        region[m[:region.shape[0], :region.shape[1]]] = c[:region.shape[0], :region.shape[1]][
            m[:region.shape[0], :region.shape[1]]]

    put(2, 20, 1)
    put(46, 20, 1)
    put(17, 4, 2)
    return img


def main():
    os.makedirs(OUT, exist_ok=True)
    Image.fromarray(photo()).save(os.path.join(OUT, "photo.png"), optimize=True)
    Image.fromarray(pixelart()).save(os.path.join(OUT, "pixelart.png"), optimize=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
