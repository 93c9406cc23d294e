"""Image errors of the benches: compositing over the background, RMSE / PSNR / alpha RMSE, FLIP.

Images are the channel dicts of files.read_exr (premultiplied linear RGBA, "R", "G", "B", "A")."""
import math

import numpy as np

from . import flip
from .scenes import BACKGROUND


class FlipMetric:
    """Mean LDR-FLIP: the flip_evaluator package (NVIDIA's) when importable, else benchlib/flip.py.
    The package is optional (build/venv from tools/setup_bench.sh); the numpy version agrees with it."""

    def __init__(self, prefer_package=True):
        self.package = None
        if prefer_package:
            try:
                import flip_evaluator
                self.package = flip_evaluator
            except ImportError:
                pass
        # "tools/flip.py": the name the logs and README have always used (its command line, same code).
        self.name = "flip_evaluator" if self.package else "tools/flip.py"

    def __call__(self, ref_srgb, test_srgb):
        if self.package:
            _, mean, _ = self.package.evaluate(ref_srgb.astype(np.float32), test_srgb.astype(np.float32), "LDR",
                                               inputsRGB=True, applyMagma=False)
            return float(mean)
        return flip.flip_mean(ref_srgb, test_srgb)


def composite(img):
    """Linear RGB of a premultiplied image over BACKGROUND (H x W x 3, float64) and its alpha."""
    a = img["A"].astype(np.float64)
    rgb = np.stack([img[c] for c in "RGB"], -1).astype(np.float64)
    return rgb + (1.0 - a)[..., None] * np.asarray(BACKGROUND), a


def srgb(img):
    """The display values (sRGB-encoded, in [0, 1]) of an image composited over BACKGROUND: what FLIP sees."""
    return flip.linear_to_srgb(composite(img)[0])


def errors(ref, test, flip_metric):
    """rmse, psnr, alpha_rmse, flip of a test image against the reference (EXR channel dicts)."""
    rc, ra = composite(ref)
    tc, ta = composite(test)
    mse = float(np.mean((rc - tc) ** 2))
    rmse = math.sqrt(mse)
    psnr = 10 * math.log10(1.0 / mse) if mse > 0 else float("inf")
    alpha_rmse = math.sqrt(float(np.mean((ra - ta) ** 2)))
    f = flip_metric(flip.linear_to_srgb(rc), flip.linear_to_srgb(tc)) if flip_metric else float("nan")
    return {"rmse": rmse, "psnr": psnr, "alpha_rmse": alpha_rmse, "flip": f}


def rmse_linear(a, b):
    """RMSE of two images' composites (linear RGB)."""
    return math.sqrt(float(np.mean((composite(a)[0] - composite(b)[0]) ** 2)))
