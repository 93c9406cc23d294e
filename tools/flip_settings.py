#!/usr/bin/env python3
"""FLIP of one renderer configuration against references that are already on disk (README "Against the targets
of issue 13": which settings reach FLIP 0.022 on the dense head).

    build/venv/bin/python tools/flip_settings.py --engine-ref bench_out/ref/head_spp256_XXXXXXXX.exr \\
        --mitsuba-ref bench_out/ref/head_mitsuba_XXXXXXXX_256.npy [--scene head] [--scale 0.5] [--build build] \\
        -- RENDER ARGS...

The references are the ones bench_methods.py caches (`--scenes head --scale 0.5` writes both, the engine's
256-spp `--method raytrace` image and Mitsuba 3's; README "The two references" says how they were checked).
Renders one of benchlib's bench scenes (default the dense head) at the same scale with the given filiform-render
options and prints RMSE, alpha RMSE and FLIP against each reference. It renders nothing else: the references
are never remade here.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

from benchlib.files import channels, read_exr
from benchlib.metrics import FlipMetric, errors
from benchlib.scenes import bench_scenes


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--engine-ref", required=True, help="the engine's reference EXR of the scene")
    ap.add_argument("--mitsuba-ref", help="Mitsuba 3's reference (.npy, H x W x RGBA) of the same scene")
    ap.add_argument("--scale", type=float, default=0.5, help="image size relative to 1280x720 (default 0.5)")
    ap.add_argument("--scene", default="head", help="a bench scene: wisps, head, grass, fox, curtain (default head)")
    ap.add_argument("--out", default="bench_out", help="the bench's output folder (the curtain's .hair file)")
    ap.add_argument("--build", default="build", help="CMake build folder holding apps/filiform-render")
    ap.add_argument("render_args", nargs=argparse.REMAINDER, help="filiform-render options, after --")
    a = ap.parse_args()
    args = a.render_args[1:] if a.render_args[:1] == ["--"] else a.render_args
    refs = {"engine": read_exr(a.engine_ref)}
    if a.mitsuba_ref:
        refs["mitsuba"] = channels(np.load(a.mitsuba_ref))
    scenes = dict(bench_scenes(a.scale, a.out, log=False))
    if a.scene not in scenes:
        sys.exit(f"flip_settings: no bench scene {a.scene!r} here (known: {', '.join(scenes)})")
    with tempfile.TemporaryDirectory() as tmp:
        scene, out = os.path.join(tmp, "scene.json"), os.path.join(tmp, "scene.exr")
        with open(scene, "w") as f:
            json.dump(scenes[a.scene], f)
        binary = os.path.join(a.build, "apps", "filiform-render")
        subprocess.run([binary, scene, "-o", out, "-q"] + args, check=True)
        test = read_exr(out)
    metric = FlipMetric()
    for name, ref in refs.items():
        if ref["A"].shape != test["A"].shape:
            sys.exit(f"flip_settings: {name} reference is {ref['A'].shape[1]}x{ref['A'].shape[0]}, the render "
                     f"{test['A'].shape[1]}x{test['A'].shape[0]}: give --scale of the reference")
        e = errors(ref, test, metric)
        print(f"{name}: flip {e['flip']:.4f}  rmse {e['rmse']:.4f}  alpha_rmse {e['alpha_rmse']:.4f}")


if __name__ == "__main__":
    main()
