#!/usr/bin/env python3
"""Reproducible timing of filiform's passes: generated scenes, repeated frames, medians.

    python3 tools/bench.py [--build build] [--frames 4] [--out bench.csv]

Scenes (1280x720, 2048^2 shadow buffers):
  mesh100k   a ~100K-triangle sphere over a plane, directional + spot light, no hair,
             rendered with --surfaces bvh and --surfaces rayquery
  hair10k    10,000 strands x 32 segments on a head, spot + directional light
  hair50k    50,000 strands x 32 segments (the "dense head"), full detail and with level of detail;
             the default settings (masks on screen tiles, deep opacity maps, --lod-px 0.1, surfaces 3x3
             at edges) and the seed pipeline as first built (`_seed`, also for hair10k: per-pixel
             lists, the binary hair shadow buffer, --lod-px 0.25, one surface sample, --pcf 3: the
             defaults before 2026-12-17), each as whole frames (shadow buffers remade) and as static
             frames (`_static`: shadow buffers kept, as in the viewer), and one-shot runs (`_oneshot`:
             one frame in a fresh process, start-up included: the row's wall_ms is the process's)
Each configuration runs `filiform-render --frames N --stats` (frame 1 is a warm-up: lavapipe compiles
shaders on first use; the reported numbers are per-pass medians of frames 2..N). Timings on a
shared CPU are noisy: compare configurations measured in one run, as ratios.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

from benchlib.runner import SEED_PIPELINE, run_stats
from benchlib.scenes import head, mesh_scene


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--out", default="bench.csv")
    ap.add_argument("--quick", action="store_true", help="small scenes (smoke test)")
    a = ap.parse_args()
    binary = os.path.join(a.build, "apps", "filiform-render")
    configs = []
    if a.quick:
        configs.append(("hair1k", head(1000, 8), ["--width", "160", "--height", "90", "--shadow-res", "256"]))
    else:
        m = mesh_scene()
        configs += [("mesh100k_bvh", m, ["--surfaces", "bvh", "--shadow-cache", "off"]),
                    ("mesh100k_rayquery", m, ["--surfaces", "rayquery", "--shadow-cache", "off"])]
        # Whole frames (shadow buffers remade every frame), full detail and with level of detail.
        full = ["--shadow-cache", "off", "--lod", "off"]
        light, dense = head(10000, 32), head(50000, 32)
        seed = SEED_PIPELINE
        configs += [("hair10k", light, full), ("hair10k_seed", light, full + seed),
                    ("hair50k", dense, full), ("hair50k_seed", dense, full + seed),
                    ("hair50k_lod", dense, ["--shadow-cache", "off"]),
                    ("hair50k_lod_seed", dense, ["--shadow-cache", "off"] + seed),
                    ("hair50k_static", dense, []), ("hair50k_static_seed", dense, seed),
                    ("hair50k_oneshot", dense, []), ("hair50k_oneshot_seed", dense, seed)]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name, scene, args in configs:
            try:
                s = run_stats(binary, scene, args, 1 if "_oneshot" in name else a.frames,
                        work, name)
            except subprocess.CalledProcessError as e:
                print(f"{name}: failed ({e})", file=sys.stderr)
                continue
            row = {"config": name, "surface_path": s["surface_path"], "width": s["width"], "height": s["height"],
                   "triangles": s["triangles"], "strands": s["strands"], "segments": s["segments"],
                   "fragments": s["fragments"], "pool_MiB": s["pool_bytes"] >> 20, "bands": s["bands"],
                   "pixel_overflow": s["pixel_overflow"], "visibility": s.get("visibility", ""),
                   "visibility_MiB": round(s.get("visibility_bytes", 0) / 2**20, 1), "gpu_ms": round(s["gpu_ms"], 1),
                   "wall_ms": round(s["process_ms"] if "oneshot" in name else s["wall_ms"], 1)}
            for k, v in s["passes_ms"].items():
                row[k + "_ms"] = round(v, 1)
            rows.append(row)
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    tmp = a.out + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, a.out)
    for r in rows:
        print("  ".join(f"{k}={v}" for k, v in r.items()))
    return 0 if len(rows) == len(configs) else 1


if __name__ == "__main__":
    sys.exit(main())
