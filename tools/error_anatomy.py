#!/usr/bin/env python3
"""Where an image's error against a reference lies, by scale (README "Hair shadows: binary or deep opacity maps").

    python3 tools/error_anatomy.py REFERENCE TEST [TEST...] [--second-reference REF2] [--alpha 0.9]

REFERENCE, TEST: the engine's EXRs or Mitsuba's .npy (H x W x RGBA, tools/mitsuba_check.py). Over the pixels the
reference covers (alpha above --alpha), on luminance: the mean ratio (a bias shows here), the rms difference per
pixel and of its means over 2x2 ... 16x16 blocks (an error that is local texture shrinks fast with the block, a
regional one does not), and the correlation of the two images' high-pass parts (luminance minus its 4x4 box
mean) with their energies (a test image whose fine structure is right but blurred has a high correlation and
less energy). With --second-reference (the same scene rendered again with another seed) the reference's own
noise per pixel and its high-pass correlation with itself, the floor of the last two.
"""
import argparse

import numpy as np

from benchlib.files import channels, read_exr


def load(path):
    return channels(np.load(path)) if path.endswith(".npy") else read_exr(path)


def luminance(d):
    return 0.2126 * d["R"] + 0.7152 * d["G"] + 0.0722 * d["B"]


def box_mean(x, k):
    """Mean over the k x k window centred on each pixel (edges clamped), by summed-area tables."""
    lo, hi = k // 2, k - k // 2
    p = np.pad(x.astype(np.float64), ((lo, hi), (lo, hi)), mode="edge")
    s = np.zeros((p.shape[0] + 1, p.shape[1] + 1))
    s[1:, 1:] = p.cumsum(0).cumsum(1)
    h, w = x.shape
    return (s[k:k + h, k:k + w] - s[:h, k:k + w] - s[k:k + h, :w] + s[:h, :w]) / (k * k)


def blocks(x, k):
    h, w = x.shape[0] // k * k, x.shape[1] // k * k
    return x[:h, :w].reshape(h // k, k, w // k, k)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("reference")
    ap.add_argument("tests", nargs="+")
    ap.add_argument("--second-reference", help="the reference rendered again with another seed")
    ap.add_argument("--alpha", type=float, default=0.9, help="pixels whose reference alpha exceeds this (default 0.9)")
    a = ap.parse_args()
    ref = load(a.reference)
    lr = luminance(ref)
    mask = ref["A"] > a.alpha
    inner = box_mean(mask.astype(float), 5) > 0.999  # away from the coverage's edges, for the high-pass parts
    hr = lr - box_mean(lr, 4)
    print(f"{a.reference}: {int(mask.sum())} pixels, mean luminance {lr[mask].mean():.4f}, "
          f"high-pass energy {hr[inner].std():.4f}")
    if a.second_reference:
        l2 = luminance(load(a.second_reference))
        h2 = l2 - box_mean(l2, 4)
        print(f"  its own noise: {(lr - l2)[mask].std() / np.sqrt(2):.4f} rms per pixel, high-pass correlation with "
              f"itself {np.corrcoef(hr[inner], h2[inner])[0, 1]:.3f}")
    for path in a.tests:
        t = load(path)
        lt = luminance(t)
        if lt.shape != lr.shape:
            raise SystemExit(f"error_anatomy: {path} is {lt.shape[1]}x{lt.shape[0]}, the reference {lr.shape[1]}x{lr.shape[0]}")
        d = lt - lr
        scales = []
        for k in (2, 4, 8, 16):
            full = blocks(mask, k).all(axis=(1, 3))
            scales.append(f"{k}x{k} {np.sqrt((blocks(d, k).mean(axis=(1, 3))[full] ** 2).mean()):.4f}")
        ht = lt - box_mean(lt, 4)
        print(f"{path}: mean ratio {lt[mask].mean() / lr[mask].mean():.3f}, rms difference per pixel "
              f"{np.sqrt((d[mask] ** 2).mean()):.4f}, of block means {', '.join(scales)}; high-pass correlation "
              f"{np.corrcoef(hr[inner], ht[inner])[0, 1]:.3f}, energy {ht[inner].std():.4f}")


if __name__ == "__main__":
    main()
