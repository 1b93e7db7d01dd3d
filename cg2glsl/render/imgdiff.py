"""Image comparison: load PNGs, diff metrics, heatmaps (Pillow + NumPy only).

Tolerances are given in 8-bit units (``tolerance=2`` means 2/255); a pixel
is "over" when any channel differs by more than the tolerance.  A diff
passes when the fraction of pixels over is at most ``max_fraction``.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np


class ImageError(Exception):
    """An image could not be read or compared (missing, corrupt, unsupported, size mismatch)."""


@dataclasses.dataclass(frozen=True)
class DiffResult:
    max_abs: float          # largest channel difference, in [0, 1]
    rmse: float             # root mean square over all channels, in [0, 1]
    psnr: float             # dB (inf for identical images)
    fraction_over: float    # fraction of pixels with a channel over tolerance
    pixels_over: int
    pixels: int
    tolerance: float        # 8-bit units
    max_fraction: float
    passed: bool

    def report(self) -> str:
        psnr = "inf" if math.isinf(self.psnr) else f"{self.psnr:.2f} dB"
        return (f"{'PASS' if self.passed else 'FAIL'}: {self.pixels_over}/{self.pixels} pixels "
                f"({100 * self.fraction_over:.3f}%) over {self.tolerance:g}/255 "
                f"(allowed {100 * self.max_fraction:.3f}%); max abs {255 * self.max_abs:.2f}/255, "
                f"rmse {255 * self.rmse:.3f}/255, psnr {psnr}")


def _as_float(a) -> np.ndarray:
    a = np.asarray(a)
    if a.dtype == np.uint8:
        return a.astype(np.float64) / 255.0
    if a.dtype == np.uint16:
        return a.astype(np.float64) / 65535.0
    if a.dtype.kind == "f":
        return a.astype(np.float64)
    raise ImageError(f"unsupported image array dtype {a.dtype}")


def _as_hwc(a: np.ndarray) -> np.ndarray:
    if a.ndim == 2:
        return a[..., None]
    if a.ndim == 3 and a.shape[2] in (1, 2, 3, 4):
        return a
    raise ImageError(f"unsupported image array shape {a.shape}")


def load_image(path) -> np.ndarray:
    """Read an image file as float64 H x W x C in [0, 1] (C = 1, 3 or 4; row 0 = top)."""
    from PIL import Image, UnidentifiedImageError

    path = Path(path)
    if not path.exists():
        raise ImageError(f"{path}: no such file")
    if not path.is_file():
        raise ImageError(f"{path}: not a file")
    try:
        with Image.open(path) as im:
            im.load()
            mode = im.mode
            if mode in ("1", "L", "P", "LA", "PA", "CMYK", "YCbCr", "HSV"):
                im = im.convert("RGBA" if "A" in mode or mode in ("P", "PA") else "RGB")
            elif mode.startswith("I;16"):
                arr = np.asarray(im, dtype=np.uint16)
                return _as_hwc(arr.astype(np.float64) / 65535.0)
            elif mode not in ("RGB", "RGBA"):
                raise ImageError(f"{path}: unsupported image mode {mode}")
            arr = np.asarray(im)
    except UnidentifiedImageError:
        raise ImageError(f"{path}: not an image file (unsupported or unrecognised format)") from None
    except (OSError, SyntaxError, ValueError) as exc:
        raise ImageError(f"{path}: corrupt or truncated image ({exc})") from None
    return _as_hwc(_as_float(arr))


def _match_channels(a: np.ndarray, b: np.ndarray):
    """Compare RGB against RGBA by treating the missing alpha as opaque."""
    if a.shape[2] == b.shape[2]:
        return a, b

    def widen(x, c):
        if x.shape[2] == 1:
            x = np.repeat(x, 3, axis=2)
        if x.shape[2] == 3 and c == 4:
            x = np.concatenate([x, np.ones_like(x[..., :1])], axis=2)
        return x

    c = max(a.shape[2], b.shape[2])
    a, b = widen(a, c), widen(b, c)
    if a.shape != b.shape:
        raise ImageError(f"channel mismatch: {a.shape[2]} vs {b.shape[2]}")
    return a, b


def diff_images(a, b, tolerance: float = 2.0, max_fraction: float = 0.005,
                mask=None) -> DiffResult:
    """Compare two images (arrays: float in [0, 1] or uint8; H x W [x C]).

    tolerance: 8-bit units.  mask: optional bool H x W, True = pixel excluded.
    """
    a = _as_hwc(_as_float(a))
    b = _as_hwc(_as_float(b))
    if a.shape[:2] != b.shape[:2]:
        raise ImageError(f"size mismatch: {a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]}")
    if tolerance < 0 or not 0 <= max_fraction <= 1:
        raise ValueError("tolerance must be >= 0 and max_fraction in [0, 1]")
    a, b = _match_channels(a, b)
    d = np.abs(a - b)
    if mask is not None:
        mask = np.asarray(mask, dtype=bool)
        if mask.shape != a.shape[:2]:
            raise ImageError(f"mask shape {mask.shape} does not match image {a.shape[:2]}")
        d = d[~mask]
    else:
        d = d.reshape(-1, a.shape[2])
    pixels = d.shape[0]
    if pixels == 0:
        raise ImageError("no pixels to compare")
    per_pixel = d.max(axis=-1)
    # Half an 8-bit step of slack on top of the tolerance would hide real
    # errors; only guard against float rounding of exact k/255 values.
    over = int(np.count_nonzero(per_pixel > tolerance / 255.0 + 1e-9))
    mse = float(np.mean(d ** 2))
    rmse = math.sqrt(mse)
    psnr = math.inf if mse == 0 else 10.0 * math.log10(1.0 / mse)
    frac = over / pixels
    return DiffResult(float(per_pixel.max()), rmse, psnr, frac, over, pixels,
                      float(tolerance), float(max_fraction), frac <= max_fraction)


def heatmap(a, b, tolerance: float = 2.0) -> np.ndarray:
    """uint8 H x W x 3 heat map of max-channel |a - b|.

    Black = identical; within tolerance: dark blue..blue; over tolerance:
    red ramping to yellow/white as the error grows to 1.
    """
    a = _as_hwc(_as_float(a))
    b = _as_hwc(_as_float(b))
    if a.shape[:2] != b.shape[:2]:
        raise ImageError(f"size mismatch: {a.shape[1]}x{a.shape[0]} vs {b.shape[1]}x{b.shape[0]}")
    a, b = _match_channels(a, b)
    d = np.abs(a - b).max(axis=-1)
    tol = tolerance / 255.0
    out = np.zeros(d.shape + (3,), dtype=np.float64)
    within = (d > 0) & (d <= tol + 1e-9)
    out[within, 2] = 0.3 + 0.7 * (d[within] / max(tol, 1e-12))
    over = d > tol + 1e-9
    x = np.clip((d[over] - tol) / max(1.0 - tol, 1e-12), 0, 1) ** 0.5
    out[over, 0] = 1.0
    out[over, 1] = x
    out[over, 2] = np.clip(2 * x - 1, 0, 1)
    return np.clip(np.rint(out * 255), 0, 255).astype(np.uint8)


def png_bytes(image) -> bytes:
    """A float ([0, 1]) or uint8 H x W [x C] array encoded as PNG."""
    from PIL import Image

    arr = np.asarray(image)
    if arr.dtype != np.uint8:
        if arr.dtype.kind != "f":
            raise ImageError(f"save_png: unsupported dtype {arr.dtype}")
        arr = np.clip(np.rint(np.nan_to_num(arr) * 255.0), 0, 255).astype(np.uint8)
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[..., 0]
    if not (arr.ndim == 2 or (arr.ndim == 3 and arr.shape[2] in (3, 4))):
        raise ImageError(f"save_png: unsupported shape {arr.shape}")
    import io
    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(arr)).save(buf, format="PNG")
    return buf.getvalue()


def save_png(path, image) -> None:
    """Write a float ([0, 1]) or uint8 H x W [x C] array as PNG, atomically (outputs.py)."""
    from ..outputs import write_all
    write_all({os.fspath(path): png_bytes(image)})       # raises outputs.OutputError


def diff_command_main(a_path, b_path, tolerance: float = 2.0, max_fraction: float = 0.005,
                      heatmap_path=None) -> tuple[int, str]:
    """All of ``cg2glsl diff A.png B.png``: (exit code, report text).

    0 = within threshold, 1 = over threshold, 2 = error (unreadable
    image, size mismatch, bad arguments).
    """
    from ..outputs import OutputError
    try:
        a = load_image(a_path)
        b = load_image(b_path)
        res = diff_images(a, b, tolerance=tolerance, max_fraction=max_fraction)
        lines = [f"{a_path} vs {b_path}", res.report()]
        if heatmap_path is not None:
            save_png(heatmap_path, heatmap(a, b, tolerance))
            lines.append(f"heatmap written to {heatmap_path}")
    except OutputError as exc:
        return exc.exit_code, str(exc)
    except (ImageError, ValueError, OSError) as exc:
        return 2, f"error: {exc}"
    return (0 if res.passed else 1), "\n".join(lines)
