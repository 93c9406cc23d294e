#!/usr/bin/env python3
"""Independent check of the in-engine reference (`--method raytrace`) with Mitsuba 3 (LLVM variant).

    build/venv/bin/python tools/mitsuba_check.py [--build build] [--out bench_out/mitsuba] [--spp 256]

(build/venv comes from tools/setup_bench.sh: `mitsuba` and `flip-evaluator` from PyPI. The LLVM
variant needs a libLLVM newer than Debian 12's 15 (LLVM 15 aborts: "Cannot select: fmaximum"):
setup_bench.sh installs libllvm19 and this script points DRJIT_LIBLLVM_PATH at it.)

Both renderers see the same strands: this script writes them as a Cem Yuksel .hair file (a curtain of
wavy strands) that the engine loads, and as a Mitsuba `linearcurve` file (round linear curves, the same
radius). Lighting is made comparable: one directional light, no ambient, no meshes, a transparent
background; the strands use Eq. 13.3 (Kajiya-Kay, shift 0) through a Python BSDF, so the only
differences are the intersection code, the curves' end caps and the sampling. Prints RMSE / FLIP of
the engine's reference against Mitsuba's image and the two renderers' times, and writes both PNGs.
"""
import argparse
import json
import math
import os
import struct
import subprocess
import sys
import time

import numpy as np

if "DRJIT_LIBLLVM_PATH" not in os.environ and os.path.exists("/usr/lib/x86_64-linux-gnu/libLLVM-19.so"):
    os.environ["DRJIT_LIBLLVM_PATH"] = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_methods as bm  # noqa: E402
import flip  # noqa: E402

KD, KS, SHININESS = [0.45, 0.3, 0.12], [0.3, 0.27, 0.22], 40.0
LIGHT_DIR, LIGHT_L = [-0.4, -0.5, -0.75], [1.6, 1.55, 1.45]
THICKNESS = 0.004


def curtain(n=400, points=24, seed=2):
    """n wavy strands hanging from a line at y = 1.6, root first: an (n, points, 3) array."""
    rng = np.random.default_rng(seed)
    strands = np.empty((n, points, 3))
    s = np.linspace(0, 1, points)
    for i in range(n):
        x0, z0 = rng.uniform(-0.35, 0.35), rng.uniform(-0.1, 0.1)
        length = rng.uniform(0.6, 0.9)
        phase, amp = rng.uniform(0, 2 * math.pi), rng.uniform(0.01, 0.04)
        strands[i, :, 0] = x0 + amp * np.sin(phase + 9 * s)
        strands[i, :, 1] = 1.6 - length * s
        strands[i, :, 2] = z0 + amp * np.cos(phase + 7 * s) + 0.1 * s * s
    return strands


def write_hair(path, strands):
    """Cem Yuksel's .hair: header with segment count per strand (all equal), then float3 points."""
    n, p, _ = strands.shape
    flags = 0x2  # points array only; segments, thickness, colour from the header defaults
    header = b"HAIR" + struct.pack("<IIIIff", n, n * p, flags, p - 1, THICKNESS, 0.0)
    header += struct.pack("<3f", *KD) + b"\0" * 88
    assert len(header) == 128
    with open(path, "wb") as f:
        f.write(header)
        f.write(strands.astype("<f4").tobytes())


def write_curves(path, strands):
    """Mitsuba linearcurve text: "x y z radius" per control point, a blank line between curves."""
    with open(path, "w") as f:
        for strand in strands:
            for x, y, z in strand:
                f.write(f"{x:.6f} {y:.6f} {z:.6f} {THICKNESS / 2:.6f}\n")
            f.write("\n")


def engine_scene(hair_path, width, height):
    return {
        "camera": {"eye": [0, 1.25, 1.6], "target": [0, 1.2, 0], "fov_y": 35, "width": width, "height": height},
        "background": [0, 0, 0, 0], "ambient": [0, 0, 0],
        "lights": [{"type": "directional", "direction": LIGHT_DIR, "color": LIGHT_L, "intensity": 1.0}],
        "hair": [{"file": hair_path, "thickness": THICKNESS, "diffuse": KD, "specular": KS, "shininess": SHININESS,
                  "shift_deg": 0, "ambient": [0, 0, 0]}],
    }


def render_mitsuba(curves_path, strands, cam, spp):
    """Renders the curves with the llvm_ad_rgb variant; returns (RGBA float array, seconds).

    The BSDF needs the strand's tangent, which Mitsuba's curve intersection leaves out of the
    default surface interaction (dp_du is zero; the shading frame is built from the normal alone): it
    is looked up per segment, by the hit's primitive index (one primitive per segment, in file order),
    and interpolated between the segment's end tangents by the hit's curve parameter, as the engine does.
    """
    import drjit as dr
    import mitsuba as mi
    mi.set_variant("llvm_ad_rgb")
    light = [c * 1.0 for c in LIGHT_L]
    # The engine's tangents (shaders/include/strand_geometry.glsl): at each point the mean of its two
    # segments' directions (one at a root or tip), interpolated along the segment.
    seg = np.diff(strands, axis=1)
    seg /= np.linalg.norm(seg, axis=-1, keepdims=True)
    pt = np.concatenate([seg[:, :1], seg[:, :-1] + seg[:, 1:], seg[:, -1:]], axis=1)
    pt /= np.linalg.norm(pt, axis=-1, keepdims=True)
    tangents0 = mi.Float(pt[:, :-1].reshape(-1).astype(np.float32))
    tangents1 = mi.Float(pt[:, 1:].reshape(-1).astype(np.float32))

    class KajiyaKay(mi.BSDF):
        """Eq. 13.3 without the shadow term (the integrator's shadow rays supply S_i), shift 0."""

        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            self.m_flags = mi.BSDFFlags.DiffuseReflection | mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
            self.m_components = [self.m_flags]

        def sample(self, ctx, si, sample1, sample2, active=True):
            return mi.BSDFSample3f(), mi.Color3f(0.0)

        def eval(self, ctx, si, wo, active=True):
            t0 = dr.gather(mi.Vector3f, tangents0, si.prim_index, active)
            t1 = dr.gather(mi.Vector3f, tangents1, si.prim_index, active)
            t = dr.normalize(dr.lerp(t0, t1, si.uv.x))
            l = si.to_world(wo)
            e = si.to_world(si.wi)
            ct = dr.clip(dr.dot(t, l), -1, 1)
            cp = dr.clip(dr.dot(t, e), -1, 1)
            st = dr.safe_sqrt(1 - ct * ct)
            sp = dr.safe_sqrt(1 - cp * cp)
            c = -(ct * cp - st * sp)
            spec = dr.select(c > 0, dr.power(dr.select(c > 1e-12, c, 1e-12), SHININESS), 0.0)
            return mi.Color3f(KD) * st + mi.Color3f(KS) * spec

        def pdf(self, ctx, si, wo, active=True):
            return mi.Float(0.0)

        def eval_pdf(self, ctx, si, wo, active=True):
            return self.eval(ctx, si, wo, active), mi.Float(0.0)

        def to_string(self):
            return "KajiyaKay"

    mi.register_bsdf("kajiya_kay", lambda props: KajiyaKay(props))
    scene = mi.load_dict({
        "type": "scene",
        "integrator": {"type": "direct", "emitter_samples": 1, "bsdf_samples": 0},
        "sensor": {
            "type": "perspective", "fov": cam["fov_y"], "fov_axis": "y",
            "to_world": mi.ScalarTransform4f().look_at(origin=cam["eye"], target=cam["target"], up=[0, 1, 0]),
            "film": {"type": "hdrfilm", "width": cam["width"], "height": cam["height"], "pixel_format": "rgba",
                     "rfilter": {"type": "box"}},
            "sampler": {"type": "stratified", "sample_count": spp},
        },
        "sun": {"type": "directional", "direction": LIGHT_DIR, "irradiance": {"type": "rgb", "value": light}},
        "hair": {"type": "linearcurve", "filename": curves_path, "bsdf": {"type": "kajiya_kay"}},
    })
    t0 = time.time()
    img = np.array(mi.render(scene, spp=spp))
    return img, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="bench_out/mitsuba")
    ap.add_argument("--spp", type=int, default=256)
    ap.add_argument("--strands", type=int, default=400, help="strands in the curtain (default 400)")
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=180)
    ap.add_argument("--series", help="comma-separated spp: only render Mitsuba at each (after a warm-up) into "
                                     "OUT/mitsuba_<spp>.npy, times in OUT/series.json (tools/bench_methods.py)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    strands = curtain(n=a.strands)
    if a.series:
        curves_path = os.path.abspath(os.path.join(a.out, "curtain.curves.txt"))
        write_curves(curves_path, strands)
        cam = engine_scene("", a.width, a.height)["camera"]
        render_mitsuba(curves_path, strands, cam, 1)  # warm-up: the JIT compiles the kernels
        times = {}
        for n in (int(v) for v in a.series.split(",")):
            img, secs = render_mitsuba(curves_path, strands, cam, n)
            np.save(os.path.join(a.out, f"mitsuba_{n}.npy"), img.astype(np.float32))
            times[str(n)] = secs
            print(f"mitsuba {n} spp: {secs:.2f} s", flush=True)
        with open(os.path.join(a.out, "series.json"), "w") as f:
            json.dump(times, f)
        return 0
    hair_path = os.path.abspath(os.path.join(a.out, "curtain.hair"))
    curves_path = os.path.abspath(os.path.join(a.out, "curtain.curves.txt"))
    write_hair(hair_path, strands)
    write_curves(curves_path, strands)
    scene = engine_scene(hair_path, a.width, a.height)
    r = bm.Renderer(a.build, os.path.join(a.out, "work"), 1)
    stats, eng = r.render(scene, ["--method", "raytrace", "--spp", str(a.spp)], "engine_ref", frames=1)
    print(f"engine raytrace {a.spp} spp: {stats['gpu_ms'] / 1000:.1f} s", flush=True)
    mimg, secs = render_mitsuba(curves_path, strands, scene["camera"], a.spp)
    print(f"mitsuba llvm_ad_rgb {a.spp} spp: {secs:.1f} s (incl. JIT compile)", flush=True)
    mts = {"R": mimg[..., 0], "G": mimg[..., 1], "B": mimg[..., 2], "A": mimg[..., 3]}
    e = bm.errors(eng, mts, bm.FlipMetric())
    # Noise floor: the engine against itself at a quarter of the samples.
    _, eng_q = r.render(scene, ["--method", "raytrace", "--spp", str(max(1, a.spp // 4))], "engine_q", frames=1)
    floor = bm.errors(eng, eng_q, bm.FlipMetric())
    mean_e = float(np.mean(bm.composite(eng)[0]))
    mean_m = float(np.mean(bm.composite(mts)[0]))
    result = {"spp": a.spp, "size": [a.width, a.height], "engine_s": stats["gpu_ms"] / 1000, "mitsuba_s": secs,
              "engine_vs_mitsuba": e, "engine_vs_engine_quarter_spp": floor,
              "mean_linear_engine": mean_e, "mean_linear_mitsuba": mean_m,
              "coverage_engine": float(eng["A"].mean()), "coverage_mitsuba": float(mimg[..., 3].mean())}
    print(json.dumps(result, indent=1))
    with open(os.path.join(a.out, "mitsuba_check.json"), "w") as f:
        json.dump(result, f, indent=1)
    import matplotlib.image as mpimg
    for name, img in (("engine", eng), ("mitsuba", mts)):
        mpimg.imsave(os.path.join(a.out, name + ".png"), flip.linear_to_srgb(bm.composite(img)[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
