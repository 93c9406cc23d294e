#!/usr/bin/env python3
"""LDR-FLIP in numpy: the perceptual image difference of Andersson et al., "FLIP: A Difference
Evaluator for Alternating Images" (HPG 2020), written from the paper.

    err_map = flip_map(reference_srgb, test_srgb)   # H x W in [0, 1]
    mean = flip_mean(reference_srgb, test_srgb)

Inputs are H x W x 3 arrays of sRGB-encoded values in [0, 1] (display values, as for LDR-FLIP).
The pipeline:
  colour:  sRGB -> linear RGB -> YCxCz (linearised CIELab opponent space); each channel filtered with
           its contrast-sensitivity kernel (a sum of Gaussians in visual degrees); back to linear RGB,
           clamped; -> CIELab; Hunt-adjusted (a, b scaled by L/100); HyAB distance; raised to 0.7 and
           remapped so that large colour differences compress into [0.95, 1].
  feature: the achromatic channel (YCxCz Y, normalised to [0, 1]) of the unfiltered images; edges (first derivative of a
           Gaussian) and points (second derivative) at the scale of the viewing condition; the larger
           of the edge and point magnitude differences, scaled by 1/sqrt(2), raised to 0.5.
  total:   colour_error ** (1 - feature_error), per pixel.
Viewing condition: the paper's default, 67 pixels per degree (0.7 m from a 0.7 m wide 3840-pixel
screen). The command line (`python3 tools/flip.py A.png B.png`, the mean of two PNG files) is tools/flip.py.
"""
import math

import numpy as np

DEFAULT_PPD = 0.7 * 3840 / 0.7 * math.pi / 180.0  # pixels per degree, about 67.02

# Colour-pipeline constants (paper, Section 4.1 and Table 1).
_CSF = {  # per opponent channel: (a1, b1, a2, b2) of the two-Gaussian spatial filter
    "A": (1.0, 0.0047, 0.0, 1e-5),
    "RG": (1.0, 0.0053, 0.0, 1e-5),
    "BY": (34.1, 0.04, 13.5, 0.025),
}
_QC, _PC, _PT = 0.7, 0.4, 0.95
# Feature-pipeline constants.
_QF, _FEATURE_WIDTH_DEG = 0.5, 0.082

# sRGB primaries, D65 white.
_RGB_TO_XYZ = np.array([[0.4124564, 0.3575761, 0.1804375],
                        [0.2126729, 0.7151522, 0.0721750],
                        [0.0193339, 0.1191920, 0.9503041]])
_XYZ_TO_RGB = np.linalg.inv(_RGB_TO_XYZ)
_WHITE = _RGB_TO_XYZ @ np.ones(3)


def srgb_to_linear(c):
    """sRGB transfer function inverse (IEC 61966-2-1)."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    """sRGB transfer function, clamping to [0, 1] first."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def _apply(matrix, img):
    return np.einsum("ij,...j->...i", matrix, img)


def _xyz_to_ycxcz(xyz):
    n = xyz / _WHITE
    return np.stack([116.0 * n[..., 1] - 16.0, 500.0 * (n[..., 0] - n[..., 1]), 200.0 * (n[..., 1] - n[..., 2])], -1)


def _ycxcz_to_xyz(ycc):
    y = (ycc[..., 0] + 16.0) / 116.0
    x = ycc[..., 1] / 500.0 + y
    z = y - ycc[..., 2] / 200.0
    return np.stack([x, y, z], -1) * _WHITE


def _xyz_to_lab(xyz):
    n = xyz / _WHITE
    delta = 6.0 / 29.0
    f = np.where(n > delta ** 3, np.cbrt(n), n / (3 * delta * delta) + 4.0 / 29.0)
    return np.stack([116.0 * f[..., 1] - 16.0, 500.0 * (f[..., 0] - f[..., 1]), 200.0 * (f[..., 1] - f[..., 2])], -1)


def _hunt(lab):
    """Hunt effect: chroma scaled by lightness / 100."""
    return np.stack([lab[..., 0], 0.01 * lab[..., 0] * lab[..., 1], 0.01 * lab[..., 0] * lab[..., 2]], -1)


def _hyab(a, b):
    d = a - b
    return np.abs(d[..., 0]) + np.hypot(d[..., 1], d[..., 2])


def _separable_conv(img, kx, ky):
    """2-D convolution with a separable kernel, edges clamped (replicated)."""
    r = len(kx) // 2
    p = np.pad(img, ((r, r), (0, 0)), mode="edge")
    out = sum(ky[i] * p[i:i + img.shape[0], :] for i in range(len(ky)))
    p = np.pad(out, ((0, 0), (r, r)), mode="edge")
    return sum(kx[i] * p[:, i:i + img.shape[1]] for i in range(len(kx)))


def _csf_kernels(ppd):
    """1-D factors of the three (radially symmetric Gaussian-sum) CSF kernels.

    A sum of two Gaussians is not separable, so each Gaussian term is returned as its own 1-D
    factor with its 2-D weight; the filtered image is the weighted sum of separable passes.
    """
    b_max = max(max(c[1], c[3]) for c in _CSF.values())
    radius = int(math.ceil(3.0 * math.sqrt(b_max / (2.0 * math.pi ** 2)) * ppd))
    x = np.arange(-radius, radius + 1) / ppd  # degrees
    kernels = {}
    for name, (a1, b1, a2, b2) in _CSF.items():
        terms = []
        for a, b in ((a1, b1), (a2, b2)):
            if a == 0.0:
                continue
            g1 = np.exp(-math.pi ** 2 * x * x / b)  # 1-D factor; 2-D term = a sqrt(pi/b) g1 g1^T
            terms.append((a * math.sqrt(math.pi / b), g1))
        total = sum(w * g.sum() ** 2 for w, g in terms)  # normalise the 2-D kernel to sum 1
        kernels[name] = [(w / total, g) for w, g in terms]
    return kernels


def _filter_csf(channel, terms):
    return sum(w * _separable_conv(channel, g, g) for w, g in terms)


def _feature_kernels(ppd):
    """1-D factors of the edge (first derivative) and point (second derivative) Gaussian kernels."""
    sd = 0.5 * _FEATURE_WIDTH_DEG * ppd
    radius = int(math.ceil(3.0 * sd))
    x = np.arange(-radius, radius + 1, dtype=np.float64)
    g = np.exp(-x * x / (2 * sd * sd))
    # 2-D kernels: edge = -x g(x) g(y), point = (x^2/sd^2 - 1) g(x) g(y). Positive and negative parts are
    # normalised to sum +1 and -1 in 2-D; with separable factors that is a normalisation of the x factor
    # by the y factor's sum.
    gy = g / g.sum()
    edge = -x * g
    edge = edge / edge[edge > 0].sum()
    point = (x * x / (sd * sd) - 1.0) * g
    point = np.where(point > 0, point / point[point > 0].sum(), point / -point[point < 0].sum())
    return edge, point, gy


def _features(lum, edge, point, gy):
    ex = _separable_conv(lum, edge, gy)
    ey = _separable_conv(lum, gy, edge)
    px = _separable_conv(lum, point, gy)
    py = _separable_conv(lum, gy, point)
    return np.hypot(ex, ey), np.hypot(px, py)


def _color_cmax():
    green = _hunt(_xyz_to_lab(_RGB_TO_XYZ @ np.array([0.0, 1.0, 0.0])))
    blue = _hunt(_xyz_to_lab(_RGB_TO_XYZ @ np.array([0.0, 0.0, 1.0])))
    return _hyab(green, blue) ** _QC


def flip_map(reference, test, ppd=DEFAULT_PPD):
    """Per-pixel LDR-FLIP error in [0, 1] between two sRGB images (H x W x 3, values in [0, 1])."""
    ref = np.clip(np.asarray(reference, dtype=np.float64)[..., :3], 0, 1)
    tst = np.clip(np.asarray(test, dtype=np.float64)[..., :3], 0, 1)
    if ref.shape != tst.shape:
        raise ValueError(f"image shapes differ: {ref.shape} vs {tst.shape}")
    csf = _csf_kernels(ppd)
    edge, point, gy = _feature_kernels(ppd)

    def colour_lab(img):
        ycc = _xyz_to_ycxcz(_apply(_RGB_TO_XYZ, srgb_to_linear(img)))
        filtered = np.stack([_filter_csf(ycc[..., i], csf[n]) for i, n in enumerate(("A", "RG", "BY"))], -1)
        rgb = np.clip(_apply(_XYZ_TO_RGB, _ycxcz_to_xyz(filtered)), 0.0, 1.0)
        return _hunt(_xyz_to_lab(_apply(_RGB_TO_XYZ, rgb)))

    # Colour difference, remapped.
    cmax = _color_cmax()
    de = _hyab(colour_lab(ref), colour_lab(tst)) ** _QC
    knee = _PC * cmax
    de_c = np.where(de < knee, de * _PT / knee, _PT + (de - knee) / (cmax - knee) * (1.0 - _PT))

    # Feature difference on normalised lightness of the unfiltered images.
    def lightness(img):  # YCxCz Y normalised to [0, 1]: relative luminance Y / Yn
        return _apply(_RGB_TO_XYZ, srgb_to_linear(img))[..., 1] / _WHITE[1]

    er, pr = _features(lightness(ref), edge, point, gy)
    et, pt = _features(lightness(tst), edge, point, gy)
    de_f = (np.maximum(np.abs(er - et), np.abs(pr - pt)) / math.sqrt(2.0)) ** _QF

    return np.clip(de_c, 0.0, 1.0) ** (1.0 - de_f)


def flip_mean(reference, test, ppd=DEFAULT_PPD):
    """Mean LDR-FLIP error of two sRGB images."""
    return float(flip_map(reference, test, ppd).mean())
