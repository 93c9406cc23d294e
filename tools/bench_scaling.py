#!/usr/bin/env python3
"""How the strand visibility scales: the head of tools/bench.py at 10K / 25K / 50K / 100K strands x 32 segments
and 640x360 / 1280x720 / 3840x2160, static frames (shadow buffers kept), for each visibility.

    python3 tools/bench_scaling.py [--build build] [--frames 3] [--visibility mask lists] [--out bench_out]

Each configuration is one `filiform-render --frames N --stats` run (frame 1 a warm-up; per-pass medians of
frames 2..N). Writes OUT/scaling.csv and docs/scaling.png: the frame's hair passes (strands.*) per drawn
segment and per pixel, and a least-squares cost model t = a * segments + b * pixels + c per visibility, with
each configuration's deviation from it. The strand visibility's device memory (visibility_bytes) and the
context's total (device_bytes) are in the CSV. Timings on a shared CPU are noisy: compare within one run.
"""
import argparse
import csv
import os
import sys

import numpy as np

from benchlib.runner import run_stats
from benchlib.scenes import head

STRANDS = [10000, 25000, 50000, 100000]
RESOLUTIONS = [(640, 360), (1280, 720), (3840, 2160)]


def hair_ms(stats):
    """The passes that draw strands (strands.shade, .bin, .sort, .tile; lists: strands, resolve)."""
    return sum(ms for name, ms in stats["passes_ms"].items() if name.startswith("strands") or name == "resolve")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--visibility", nargs="+", default=["mask", "lists"])
    ap.add_argument("--out", default="bench_out")
    ap.add_argument("--plot", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                                                   "scaling.png"))
    a = ap.parse_args()
    binary = os.path.join(a.build, "apps", "filiform-render")
    work = os.path.join(a.out, "scaling")
    os.makedirs(work, exist_ok=True)

    rows = []
    for vis in a.visibility:
        for w, h in RESOLUTIONS:
            for n in STRANDS:
                name = f"{vis}_{n // 1000}k_{w}x{h}"
                s = run_stats(binary, head(n, 32, w, h), ["--visibility", vis, "--shadow-cache", "on"],
                              a.frames, work, name)
                rows.append({"visibility": vis, "strands": n, "width": w, "height": h, "pixels": w * h,
                             "segments": s["lod"]["segments"], "frame_ms": s["wall_ms"], "hair_ms": hair_ms(s),
                             "surface_ms": s["passes_ms"].get("surface", 0.0),
                             "visibility_MiB": s["visibility_bytes"] / 2**20,
                             "device_MiB": s.get("device_bytes", 0) / 2**20, "bands": s["bands"],
                             "fragments": s["fragments"], "entry_overflow": s["entry_overflow"],
                             "pool_overflow": s["pool_overflow"]})
                print(f"  {name}: frame {s['wall_ms']:.0f} ms, hair {rows[-1]['hair_ms']:.0f} ms, "
                      f"visibility {rows[-1]['visibility_MiB']:.1f} MiB", file=sys.stderr, flush=True)

    # Cost model per visibility: hair time = a * segments + b * pixels + c, least squares.
    for vis in a.visibility:
        sel = [r for r in rows if r["visibility"] == vis]
        A = np.array([[r["segments"], r["pixels"], 1.0] for r in sel])
        t = np.array([r["hair_ms"] for r in sel])
        coef, *_ = np.linalg.lstsq(A, t, rcond=None)
        for r, fit in zip(sel, A @ coef):
            r["model_ms"] = fit
            r["model_error"] = r["hair_ms"] / fit - 1.0
        print(f"{vis}: hair ms = {coef[0] * 1e6:.1f} ns/segment * segments + {coef[1] * 1e6:.1f} ns/pixel * pixels"
              f" + {coef[2]:.0f} ms; worst deviation {max(abs(r['model_error']) for r in sel):.0%}", file=sys.stderr)

    path = os.path.join(a.out, "scaling.csv")
    with open(path, "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        wr.writeheader()
        wr.writerows(rows)
    print("wrote", path, file=sys.stderr)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    styles = {"mask": "-", "lists": "--", "independent": ":"}
    for vis in a.visibility:
        for (w, h), colour in zip(RESOLUTIONS, ["tab:blue", "tab:orange", "tab:green"]):
            sel = [r for r in rows if r["visibility"] == vis and r["width"] == w]
            axes[0].plot([r["segments"] / 1e6 for r in sel], [1e6 * r["hair_ms"] / r["segments"] for r in sel],
                         styles.get(vis, "-"), marker="o", color=colour, label=f"{vis} {w}x{h}")
        for n, colour in zip(STRANDS, ["tab:purple", "tab:red", "tab:brown", "tab:gray"]):
            sel = [r for r in rows if r["visibility"] == vis and r["strands"] == n]
            axes[1].plot([r["pixels"] / 1e6 for r in sel], [r["hair_ms"] for r in sel], styles.get(vis, "-"),
                         marker="o", color=colour, label=f"{vis} {n // 1000}K strands")
    axes[0].set_xlabel("segments drawn (millions)")
    axes[0].set_ylabel("hair passes per segment (ns)")
    axes[0].set_xscale("log")
    axes[0].set_ylim(bottom=0)
    axes[0].set_title("time per segment, by resolution")
    axes[1].set_xlabel("pixels (millions)")
    axes[1].set_ylabel("hair passes (ms)")
    axes[1].set_title("time against pixels, by strand count")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Strand visibility scaling: the head, 32 segments per strand, static frames (lavapipe, 2 cores)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(a.plot, dpi=110)
    print("wrote", a.plot, file=sys.stderr)


if __name__ == "__main__":
    main()
