#!/usr/bin/env python3
"""Reproducible timing of filiform's passes: generated scenes, repeated frames, medians.

    python3 tools/bench.py [--build build] [--frames 4] [--out bench.csv]

Scenes (1280x720, 2048^2 shadow buffers):
  mesh100k   a ~100K-triangle sphere over a plane, directional + spot light, no hair,
             rendered with --surfaces bvh and --surfaces rayquery
  hair10k    10,000 strands x 32 segments on a head, spot + directional light
  hair50k    50,000 strands x 32 segments (the "dense head"), full detail and with level of detail;
             the default visibility (per-pixel lists) and masks on screen tiles (`_mask`, also for
             hair10k), each as whole frames (shadow buffers remade) and as static frames (`_static`:
             shadow buffers kept, as in the viewer), and one-shot runs (`_oneshot`: one frame in a
             fresh process, start-up included: the row's wall_ms is the process's)
Each configuration runs `filiform-render --frames N --stats` (frame 1 is a warm-up: lavapipe compiles
shaders on first use; the reported numbers are per-pass medians of frames 2..N). Timings on a
shared CPU are noisy: compare configurations measured in one run, as ratios.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time


def head_scene(strands, segments, width=1280, height=720, background_alpha=1):
    """The dense-head scene (shared with bench_methods.py): strands x segments on a head, spot + fill."""
    return {
        "camera": {"eye": [0, 1.75, 2.9], "target": [0, 1.2, 0], "fov_y": 35, "width": width, "height": height},
        "background": [0.55, 0.62, 0.7, background_alpha], "ambient": [0.08, 0.08, 0.08],
        "lights": [
            {"type": "spot", "position": [1.2, 3.0, 1.6], "direction": [-1.2, -1.6, -1.6], "cone_deg": 25,
             "color": [1, 0.97, 0.92], "intensity": 1.8},
            {"type": "directional", "direction": [-0.6, -0.4, -0.7], "color": [0.85, 0.9, 1], "intensity": 0.35}],
        "meshes": [{"shape": "plane", "size": [24, 24], "color": [0.5, 0.48, 0.45]},
                   {"shape": "sphere", "radius": 0.3, "translate": [0, 1.4, 0], "color": [0.75, 0.55, 0.45]}],
        "hair": [{"generator": "scalp", "seed": 1, "count": strands, "segments": segments, "length": 0.55,
                  "wave": 0.004, "curl_period": 0.25, "fall": 0.95, "sphere": {"center": [0, 1.4, 0], "radius": 0.3},
                  "coverage_deg": 100, "thickness": 0.0008, "diffuse": [0.16, 0.09, 0.045],
                  "specular": [0.22, 0.19, 0.16], "shininess": 60, "shift_deg": 4}],
    }


def mesh_scene():
    return {
        "camera": {"eye": [0, 1.6, 3.2], "target": [0, 0.9, 0], "fov_y": 40, "width": 1280, "height": 720},
        "background": [0.55, 0.62, 0.7, 1], "ambient": [0.08, 0.08, 0.08],
        "lights": [
            {"type": "directional", "direction": [-0.4, -1, -0.3], "color": [1, 1, 1], "intensity": 1},
            {"type": "spot", "position": [2, 3, 2], "direction": [-2, -2.1, -2], "cone_deg": 30,
             "color": [1, 0.9, 0.8], "intensity": 0.8}],
        # 4 * 158^2 ~ 100K triangles.
        "meshes": [{"shape": "plane", "size": [24, 24], "color": [0.5, 0.48, 0.45]},
                   {"shape": "sphere", "radius": 0.8, "subdivisions": 158, "translate": [0, 0.9, 0],
                    "color": [0.7, 0.7, 0.75]}],
    }


def run(binary, scene, args, frames, workdir, name):
    path = os.path.join(workdir, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f)
    stats = os.path.join(workdir, name + ".stats.json")
    cmd = [binary, path, "-o", os.path.join(workdir, name + ".png"), "--frames", str(frames), "--stats", stats,
           "-q"] + args
    print("running", " ".join(cmd[1:]), file=sys.stderr, flush=True)
    t0 = time.monotonic()
    subprocess.run(cmd, check=True)
    process_ms = 1000.0 * (time.monotonic() - t0)
    with open(stats) as f:
        s = json.load(f)
    s["process_ms"] = process_ms
    return s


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
        configs.append(("hair1k", head_scene(1000, 8), ["--width", "160", "--height", "90", "--shadow-res", "256"]))
    else:
        m = mesh_scene()
        configs += [("mesh100k_bvh", m, ["--surfaces", "bvh", "--shadow-cache", "off"]),
                    ("mesh100k_rayquery", m, ["--surfaces", "rayquery", "--shadow-cache", "off"])]
        # Whole frames (shadow buffers remade every frame), full detail and with level of detail.
        full = ["--shadow-cache", "off", "--lod", "off"]
        light, dense, mask = head_scene(10000, 32), head_scene(50000, 32), ["--visibility", "mask"]
        configs += [("hair10k", light, full), ("hair10k_mask", light, full + mask),
                    ("hair50k", dense, full), ("hair50k_mask", dense, full + mask),
                    ("hair50k_lod", dense, ["--shadow-cache", "off"]),
                    ("hair50k_lod_mask", dense, ["--shadow-cache", "off"] + mask),
                    ("hair50k_static", dense, []), ("hair50k_static_mask", dense, mask),
                    ("hair50k_oneshot", dense, []), ("hair50k_oneshot_mask", dense, mask)]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for name, scene, args in configs:
            try:
                s = run(binary, scene, args, 1 if "_oneshot" in name else a.frames,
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
