#!/usr/bin/env python3
"""Level of detail, measured: the dense head at 1x, 3x and 10x camera distance, with and without LOD.

    /usr/bin/python3 tools/bench_lod.py [--build build] [--out bench_out/lod] [--scale 1.0] [--frames 3]

For each distance: GPU milliseconds per frame (medians of frames 2..N) with `--lod off` and `--lod on --lod-px 0.5`,
and the FLIP of the LOD image against the full-detail image of the same method (the change LOD makes).
Then a slow dolly-out (8 frames from 3x to 3.5x distance): flicker = mean |frame-to-frame change| of
the LOD sequence minus that of the full-detail sequence (LOD must not add popping).
Writes OUT/lod.csv and OUT/lod.png. Uses benchlib's scenes, runner and FLIP (those of bench_methods.py).
"""
import argparse
import copy
import math
import os
import sys

import numpy as np

from benchlib.files import write_csv
from benchlib.metrics import FlipMetric, srgb
from benchlib.runner import Renderer
from benchlib.scenes import head_scene


def at_distance(scene, factor):
    """The scene's camera moved back along its view direction by `factor` times its distance."""
    s = copy.deepcopy(scene)
    eye, target = np.array(s["camera"]["eye"], float), np.array(s["camera"]["target"], float)
    s["camera"]["eye"] = list(target + (eye - target) * factor)
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="bench_out/lod")
    ap.add_argument("--scale", type=float, default=1.0, help="image size relative to 1280x720")
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--dolly-frames", type=int, default=8)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    r = Renderer(a.build, os.path.join(a.out, "work"), a.frames, snapshot=os.path.join(a.out, "snapshot"))
    metric = FlipMetric()
    base = head_scene(a.scale)
    rows = []
    for factor in (1, 3, 10):
        scene = at_distance(base, factor)
        s_off, img_off = r.render(scene, ["--lod", "off"], f"head_{factor}x_off")
        s_on, img_on = r.render(scene, ["--lod", "on", "--lod-px", "0.5"], f"head_{factor}x_on")
        f = metric(srgb(img_off), srgb(img_on))
        row = {"distance": factor, "gpu_ms_full": round(s_off["gpu_ms"], 1), "gpu_ms_lod": round(s_on["gpu_ms"], 1),
               "speedup": round(s_off["gpu_ms"] / s_on["gpu_ms"], 2), "flip_lod_vs_full": round(f, 5),
               "strands_drawn": s_on["lod"]["strands"], "strands_thinned": s_on["lod"]["thinned"],
               "strands_culled": s_on["lod"]["culled"], "segments_drawn": s_on["lod"]["segments"],
               "segments_full": s_off["segments"], "fragments_full": s_off["fragments"],
               "fragments_lod": s_on["fragments"]}
        rows.append(row)
        print("  ".join(f"{k}={v}" for k, v in row.items()), flush=True)

    # Dolly-out: the same small steps with and without LOD.
    flick = {}
    for mode in ("off", "on"):
        prev, deltas = None, []
        for i in range(a.dolly_frames):
            scene = at_distance(base, 3.0 + 0.5 * i / max(a.dolly_frames - 1, 1))
            _, img = r.render(scene, ["--lod", mode, "--lod-px", "0.5"], f"dolly_{mode}_{i}", frames=2)
            cur = srgb(img)
            if prev is not None:
                deltas.append(float(np.mean(np.abs(cur - prev))))
            prev = cur
        flick[mode] = float(np.mean(deltas))
    added = flick["on"] - flick["off"]
    print(f"dolly-out flicker: full detail {flick['off']:.5f}, lod {flick['on']:.5f}, added {added:+.5f}", flush=True)

    write_csv(os.path.join(a.out, "lod.csv"), rows, list(rows[0].keys()))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.8))
    d = [x["distance"] for x in rows]
    ax[0].plot(d, [x["gpu_ms_full"] for x in rows], "o-", label="full detail")
    ax[0].plot(d, [x["gpu_ms_lod"] for x in rows], "s-", label="LOD (lod_px 0.5)")
    ax[0].set_xscale("log"), ax[0].set_yscale("log")
    ax[0].set_xlabel("camera distance (x)"), ax[0].set_ylabel("GPU ms per frame"), ax[0].legend()
    ax[0].set_title("dense head: time")
    ax[1].plot(d, [x["flip_lod_vs_full"] for x in rows], "s-", color="C1")
    ax[1].set_xscale("log")
    ax[1].set_xlabel("camera distance (x)"), ax[1].set_ylabel("FLIP, LOD vs full detail")
    ax[1].set_title(f"change LOD makes; dolly flicker added {added:+.4f}")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "lod.png"), dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
