#!/usr/bin/env python3
"""Hair shadow modes against the ray-traced reference: none, the seed's binary composite buffer, and
deep opacity maps, on the dense head and the grass under a low sun (the scenes of bench_methods.py).

    /usr/bin/python3 tools/bench_dom.py [--build build] [--out bench_out/dom] [--scale 0.5] [--ref-dir DIR]
                                        [--scenes head,grass]

The reference is bench_methods.py's (raytrace, --ref-spp, cached under its OUT/ref); pass --ref-dir to
reuse one, else it is rendered here. Writes OUT/dom.csv: GPU ms (medians of frames 2..N), FLIP, RMSE.
"""
import argparse
import glob
import os
import sys

from benchlib.files import read_exr, write_csv
from benchlib.metrics import FlipMetric, errors
from benchlib.runner import Renderer, reference
from benchlib.scenes import grass_scene, head_scene


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="bench_out/dom")
    ap.add_argument("--scale", type=float, default=0.5)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--ref-dir", default="bench_out/ref")
    ap.add_argument("--ref-spp", type=int, default=256)
    ap.add_argument("--scenes", default="head,grass", help="comma-separated: head, grass")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    r = Renderer(a.build, os.path.join(a.out, "work"), a.frames, snapshot=os.path.join(a.out, "snapshot"))
    metric = FlipMetric()
    rows = []
    scenes = {"head": head_scene, "grass": grass_scene}
    for name in a.scenes.split(","):
        if name not in scenes:
            raise SystemExit(f"bench_dom: unknown scene '{name}' (head, grass)")
        scene = scenes[name](a.scale)
        cached = sorted(glob.glob(os.path.join(a.ref_dir, f"{name}_spp{a.ref_spp}_*.exr")), key=os.path.getmtime)
        cached = [c for c in cached if read_exr(c)["A"].shape == (scene["camera"]["height"], scene["camera"]["width"])]
        if cached:
            ref = read_exr(cached[-1])
        else:
            ref, _ = reference(r, scene, name, a.ref_spp, os.path.join(a.out, "ref"))
        for mode in ("none", "binary", "dom"):
            for lod in ("on", "off"):
                stats, img = r.render(scene, ["--hair-shadows", mode, "--lod", lod], f"{name}_{mode}_lod{lod}")
                err = errors(ref, img, metric)
                row = {"scene": name, "hair_shadows": mode, "lod": lod, "frame_ms": round(stats["wall_ms"], 1),
                       "flip": round(err["flip"], 5), "rmse": round(err["rmse"], 5),
                       "passes": ";".join(f"{k}={v:.1f}" for k, v in stats["passes_ms"].items())}
                rows.append(row)
                print("  ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    write_csv(os.path.join(a.out, "dom.csv"), rows, list(rows[0].keys()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
