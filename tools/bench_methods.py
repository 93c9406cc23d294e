#!/usr/bin/env python3
"""Speed against accuracy: every hair method against a ray-traced reference, on generated scenes.

    /usr/bin/python3 tools/bench_methods.py --out bench_out/ [--scale 0.5 | --quick] [--sweeps] [--flicker]
    /usr/bin/python3 tools/bench_methods.py --smoke --build build --out build/bench_smoke

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib; `python3` from pyenv may lack them).

Main bench (always): for each scene (sparse long wisps, a dense head, grass under a low sun, fur on the
glTF fox) and each method x setting (blend with K = 32/16/8/4, unsorted, zbuffer, wboit, raytrace at
1/4/16/64 spp, and the blend method's shadow variants: no hair shadows, PCF 1/5/7, shadow buffers 512 to
4096), `filiform-render --frames N --stats` gives the GPU milliseconds (per-pass medians of frames
2..N), the wall time and the image (linear EXR); /usr/bin/time -v gives the peak resident memory of the
process (lavapipe's device memory is host memory). Errors are against the scene's reference
(raytrace at --ref-spp samples per pixel, rendered once and cached under OUT/ref/):
  rmse, psnr   on linear RGB composited over the background colour (peak 1 for PSNR)
  alpha_rmse   on alpha (scenes are rendered over a transparent background)
  flip         mean LDR-FLIP of the sRGB-encoded composites (tools/flip.py; the flip_evaluator package
               when importable, e.g. from build/venv made by tools/setup_bench.sh)
Writes OUT/results.csv and OUT/chart.png (FLIP against GPU time, log-log, Pareto front, a panel per scene).

--sweeps  error against projected thickness (0.02..8 px), strand density, light elevation (grazing)
          and shadow-buffer resolution, for every method: OUT/sweep_*.png and OUT/sweeps.csv.
--flicker an 8-frame sequence with sub-pixel camera motion; flicker = mean |frame-to-frame change| of
          a method minus that of the reference sequence: OUT/flicker.png and OUT/flicker.csv.
--smoke   one tiny scene (64x48), a few methods, reference at 16 spp; checks the CSV's columns and that
          the reference converges (RMSE against 64 spp falls from 1 to 4 to 16 spp); exit 1 otherwise.
"""
import argparse
import csv
import json
import math
import os
import re
import struct
import subprocess
import sys
import time
import zlib

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench  # noqa: E402  (tools/bench.py: the shared head scene)
import flip  # noqa: E402  (tools/flip.py)

COLUMNS = ["scene", "method", "setting", "gpu_ms", "wall_ms", "peak_mem_MiB", "rmse", "psnr", "alpha_rmse", "flip",
           "width", "height", "fragments", "pixel_overflow", "pool_overflow", "pool_MiB", "bands", "passes", "note",
           "rmse_mitsuba", "alpha_rmse_mitsuba", "flip_mitsuba"]

FULL_W, FULL_H = 1280, 720


# ----------------------------------------------------------------------------------------------------------
# Reading the renderer's EXR output (scanline, NONE / ZIPS / ZIP compression, FLOAT or HALF channels).

def read_exr(path):
    """Returns a dict channel name -> H x W float32 array for the scanline EXRs filiform writes."""
    with open(path, "rb") as f:
        data = f.read()
    if struct.unpack_from("<I", data, 0)[0] != 20000630:
        raise ValueError(f"{path}: not an OpenEXR file")
    pos, header = 8, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        tend = data.index(b"\0", end + 1)
        size = struct.unpack_from("<i", data, tend + 1)[0]
        header[name] = data[tend + 5:tend + 5 + size]
        pos = tend + 5 + size
    pos += 1
    channels, cpos, raw = [], 0, header["channels"]
    while raw[cpos] != 0:
        end = raw.index(b"\0", cpos)
        ptype = struct.unpack_from("<i", raw, end + 1)[0]
        channels.append((raw[cpos:end].decode(), ptype))
        cpos = end + 17
    xmin, ymin, xmax, ymax = struct.unpack("<4i", header["dataWindow"])
    width, height = xmax - xmin + 1, ymax - ymin + 1
    compression = header["compression"][0]
    lines_per_block = {0: 1, 2: 1, 3: 16}.get(compression)
    if lines_per_block is None:
        raise ValueError(f"{path}: EXR compression {compression} not supported (NONE, ZIPS, ZIP are)")
    dtypes = {1: np.float16, 2: np.float32}
    nblocks = (height + lines_per_block - 1) // lines_per_block
    offsets = struct.unpack_from(f"<{nblocks}Q", data, pos)
    out = {name: np.zeros((height, width), np.float32) for name, _ in channels}
    for off in offsets:
        y0, size = struct.unpack_from("<ii", data, off)
        block = data[off + 8:off + 8 + size]
        lines = min(lines_per_block, ymax + 1 - y0)
        expected = lines * width * sum(np.dtype(dtypes[t]).itemsize for _, t in channels)
        if compression != 0 and size < expected:
            block = _unzip_exr(block)
        cursor = 0
        for line in range(lines):
            for name, ptype in channels:
                n = width * np.dtype(dtypes[ptype]).itemsize
                out[name][y0 - ymin + line] = np.frombuffer(block[cursor:cursor + n], dtypes[ptype])
                cursor += n
    return out


def _unzip_exr(block):
    """EXR's ZIP: zlib, then undo the byte predictor and the two-halves interleave."""
    t = np.frombuffer(zlib.decompress(block), np.uint8).astype(np.int64)
    t[1:] -= 128
    t = (np.cumsum(t) & 0xFF).astype(np.uint8)
    half = (len(t) + 1) // 2
    out = np.empty_like(t)
    out[0::2] = t[:half]
    out[1::2] = t[half:]
    return out.tobytes()


# ----------------------------------------------------------------------------------------------------------
# Scenes. Every scene is rendered over a transparent background (alpha is measured); the colour metrics
# composite the premultiplied result over BACKGROUND.

BACKGROUND = [0.55, 0.62, 0.7]


def _camera(eye, target, fov, scale):
    return {"eye": eye, "target": target, "fov_y": fov, "width": round(FULL_W * scale), "height": round(FULL_H * scale)}


def wisps_scene(scale, count=300):
    """Sparse long wisps: a few hundred long, curly strands on a small hidden sphere, no ground."""
    return {
        "camera": _camera([0, 1.2, 2.2], [0, 1.05, 0], 35, scale),
        "background": BACKGROUND + [0], "ambient": [0.08, 0.08, 0.08],
        "lights": [
            {"type": "spot", "position": [1.4, 2.8, 1.8], "direction": [-1.4, -1.7, -1.8], "cone_deg": 30,
             "color": [1, 0.97, 0.92], "intensity": 1.8},
            {"type": "directional", "direction": [0.6, -0.3, -0.7], "color": [0.85, 0.9, 1], "intensity": 0.4}],
        "meshes": [{"shape": "sphere", "radius": 0.12, "translate": [0, 1.45, 0], "color": [0.3, 0.3, 0.32]}],
        "hair": [{"generator": "scalp", "seed": 3, "count": count, "segments": 64, "length": 0.9, "curl": 0.03,
                  "curl_period": 0.2, "wave": 0.01, "fall": 0.8, "sphere": {"center": [0, 1.45, 0], "radius": 0.12},
                  "coverage_deg": 120, "thickness": 0.0012, "diffuse": [0.45, 0.3, 0.12],
                  "specular": [0.3, 0.27, 0.22], "shininess": 60, "shift_deg": 4}],
    }


def head_scene(scale, count=50000, segments=32):
    """The dense head of tools/bench.py (50K strands x 32 segments, spot + directional light), over a
    transparent background."""
    return bench.head_scene(count, segments, round(FULL_W * scale), round(FULL_H * scale), background_alpha=0)


def sun(elevation_deg, azimuth_deg=35.0):
    """Direction a directional light travels for a sun at the given elevation above the horizon."""
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    return [-math.cos(e) * math.sin(a), -math.sin(e), -math.cos(e) * math.cos(a)]


def grass_scene(scale, elevation_deg=10.0):
    """Grass under a low sun: 40K blades on a 4 x 4 patch, a directional light ~10 degrees up."""
    return {
        "camera": _camera([0, 0.55, 2.6], [0, 0.1, 0], 40, scale),
        "background": BACKGROUND + [0], "ambient": [0.1, 0.1, 0.1],
        "lights": [{"type": "directional", "direction": sun(elevation_deg), "color": [1, 0.9, 0.75], "intensity": 1.6},
                   {"type": "directional", "direction": [0.3, -1, 0.2], "color": [0.6, 0.7, 0.9], "intensity": 0.25}],
        "meshes": [{"shape": "plane", "size": [24, 24], "color": [0.35, 0.3, 0.22]}],
        "hair": [{"generator": "grass", "seed": 5, "count": 40000, "segments": 6, "size": [4, 4], "center": [0, 0, 0],
                  "height": 0.25, "height_jitter": 0.4, "bend": 0.4, "thickness": 0.004, "diffuse": [0.18, 0.35, 0.08],
                  "specular": [0.12, 0.14, 0.08], "shininess": 25, "shift_deg": 2}],
    }


def fox_scene(scale, data_dir):
    """Fur on the glTF fox (Fox.glb from the shared data folder), as in scenes/fox_fur.json."""
    return {
        "camera": _camera([140, 90, 160], [0, 35, 0], 35, scale),
        "background": BACKGROUND + [0], "ambient": [0.1, 0.1, 0.1],
        "lights": [
            {"type": "spot", "position": [120, 220, 120], "direction": [-120, -190, -120], "cone_deg": 28,
             "color": [1, 0.96, 0.9], "intensity": 1.6},
            {"type": "directional", "direction": [0.5, -0.6, -0.6], "color": [0.8, 0.85, 1], "intensity": 0.35}],
        "meshes": [{"file": os.path.join(data_dir, "Fox.glb"), "color": [0.75, 0.42, 0.2]},
                   {"shape": "plane", "size": [1200, 1200], "color": [0.45, 0.5, 0.4]}],
        "hair": [{"generator": "fur", "mesh": 0, "seed": 7, "count": 60000, "segments": 4, "length": 4.0, "bend": 0.35,
                  "thickness": 0.12, "diffuse": [0.5, 0.26, 0.1], "specular": [0.15, 0.12, 0.1], "shininess": 30,
                  "shift_deg": 3}],
    }


def curtain_scene(scale, folder):
    """Mitsuba's scene (tools/mitsuba_check.py): a curtain of 400 wavy strands under one directional
    light, no ambient, no meshes, so that Mitsuba 3 renders exactly the same lighting."""
    import mitsuba_check as mc
    os.makedirs(folder, exist_ok=True)
    hair = os.path.abspath(os.path.join(folder, "curtain.hair"))
    mc.write_hair(hair, mc.curtain())
    s = mc.engine_scene(hair, round(FULL_W * scale), round(FULL_H * scale))
    s["background"] = BACKGROUND + [0]
    return s


def _file_crc(path, crc=0):
    with open(path, "rb") as f:
        return zlib.crc32(f.read(), crc)


class MitsubaRefs:
    """The second, independent reference: Mitsuba 3 (tools/mitsuba_check.py --render, in a Python that has
    `mitsuba`, e.g. build/venv from tools/setup_bench.sh) on the geometry filiform-export writes. Renders are
    cached under cache_dir by scene content, spp and the versions of the exporter and the script.
    `ok` is False (and `why` says why) when Mitsuba or the exporter is missing: the bench then skips it."""

    def __init__(self, build, cache_dir, python=None):
        here = os.path.dirname(os.path.abspath(__file__))
        self.script = os.path.join(here, "mitsuba_check.py")
        self.export = os.path.join(build, "apps", "filiform-export")
        self.cache_dir = cache_dir
        candidates = [python, os.environ.get("FF_MITSUBA_PYTHON"), os.path.join(build, "venv", "bin", "python"),
                      os.path.join(here, "..", "build", "venv", "bin", "python")]
        self.python, self.ok, self.why = None, False, ""
        if not os.access(self.export, os.X_OK):
            self.why = f"no {self.export} (cmake --build {build} --target filiform-export)"
            return
        for py in candidates:
            if py and os.access(py, os.X_OK) and subprocess.run(
                    [py, "-c", "import mitsuba"], capture_output=True).returncode == 0:
                self.python = py
                break
        if not self.python:
            self.why = ("no Python with Mitsuba 3 (run tools/setup_bench.sh, or point --mitsuba-python / "
                        "FF_MITSUBA_PYTHON at one)")
            return
        self.version = _file_crc(self.export, _file_crc(self.script))
        self.ok = True

    def render(self, scene, name, spps):
        """{spp: (image dict, seconds)} for each spp (times after a 1-spp warm-up when anything is rendered)."""
        os.makedirs(self.cache_dir, exist_ok=True)
        key = zlib.crc32(json.dumps(scene, sort_keys=True).encode(), self.version) & 0xFFFFFFFF
        prefix = os.path.join(self.cache_dir, f"{name}_mitsuba_{key:08x}")
        times = {}
        if os.path.exists(prefix + ".json"):
            with open(prefix + ".json") as f:
                times = json.load(f)["seconds"]
        missing = [n for n in spps if str(n) not in times or not os.path.exists(f"{prefix}_{n}.npy")]
        if missing:
            scene_path, export = prefix + ".scene.json", prefix + ".ffx"
            with open(scene_path, "w") as f:
                json.dump(scene, f)
            p = subprocess.run([self.export, scene_path, export, "-q"], capture_output=True, text=True)
            if p.returncode != 0:
                raise RuntimeError(f"{name}: filiform-export failed: {p.stderr.strip()[-1500:]}")
            print(f"  mitsuba {name}: {','.join(map(str, missing))} spp ...", file=sys.stderr, flush=True)
            p = subprocess.run([self.python, self.script, "--render", export, "--spp", ",".join(map(str, missing)),
                                "--out-prefix", prefix + ".new", "--warmup"], capture_output=True, text=True)
            if p.returncode != 0:
                raise RuntimeError(f"{name}: Mitsuba failed: {p.stderr.strip()[-1500:]}")
            with open(prefix + ".new.json") as f:
                new = json.load(f)["seconds"]
            for n in missing:
                os.replace(f"{prefix}.new_{n}.npy", f"{prefix}_{n}.npy")
            times.update(new)
            with open(prefix + ".json.tmp", "w") as f:
                json.dump({"seconds": times}, f)
            os.replace(prefix + ".json.tmp", prefix + ".json")
            for tmp in (prefix + ".new.json", export, export + ".curves.txt"):
                if os.path.exists(tmp):
                    os.remove(tmp)
        out = {}
        for n in spps:
            rgba = np.load(f"{prefix}_{n}.npy")
            out[n] = ({c: rgba[..., i] for i, c in enumerate("RGBA")}, times[str(n)])
        return out


REF_COLUMNS = ["scene", "width", "height", "engine_spp", "engine_s", "mitsuba_spp", "mitsuba_s", "flip", "rmse",
               "alpha_rmse", "mean_alpha_engine", "mean_alpha_mitsuba", "mean_rgb_engine", "mean_rgb_mitsuba",
               "engine_floor_flip", "engine_floor_rmse", "mitsuba_floor_flip", "mitsuba_floor_rmse"]


def references(renderer, mitsuba, scene, name, ref_spp, mitsuba_spp, cache_dir, flip_metric, series=()):
    """Both references of a scene: (engine ref image, its stats, Mitsuba ref image or None, a REF_COLUMNS row
    or None, Mitsuba series rows). The row holds the two references' agreement (flip, rmse, alpha_rmse: engine
    at ref_spp against Mitsuba at mitsuba_spp), their mean coverage and radiance, and each one's noise floor:
    itself at a quarter of its samples against itself at full."""
    ref, ref_stats = reference(renderer, scene, name, ref_spp, cache_dir)
    if mitsuba is None or not mitsuba.ok:
        return ref, ref_stats, None, None, []
    q_e, q_m = max(1, ref_spp // 4), max(1, mitsuba_spp // 4)
    eng_q, _ = reference(renderer, scene, name, q_e, cache_dir)
    try:
        got = mitsuba.render(scene, name, sorted(set([q_m, mitsuba_spp] + list(series))))
    except RuntimeError as e:
        print(f"  {e}", file=sys.stderr)
        return ref, ref_stats, None, None, []
    m_ref, m_s = got[mitsuba_spp]
    agree = errors(ref, m_ref, flip_metric)
    fe, fm = errors(ref, eng_q, flip_metric), errors(m_ref, got[q_m][0], flip_metric)
    cam = scene["camera"]
    row = {"scene": name, "width": cam["width"], "height": cam["height"], "engine_spp": ref_spp,
           "engine_s": round(ref_stats["gpu_ms"] / 1000, 3), "mitsuba_spp": mitsuba_spp, "mitsuba_s": round(m_s, 3),
           "flip": agree["flip"], "rmse": agree["rmse"], "alpha_rmse": agree["alpha_rmse"],
           "mean_alpha_engine": float(ref["A"].mean()), "mean_alpha_mitsuba": float(m_ref["A"].mean()),
           "mean_rgb_engine": float(composite(ref)[0].mean()), "mean_rgb_mitsuba": float(composite(m_ref)[0].mean()),
           "engine_floor_flip": fe["flip"], "engine_floor_rmse": fe["rmse"],
           "mitsuba_floor_flip": fm["flip"], "mitsuba_floor_rmse": fm["rmse"]}
    row = {k: (round(v, 6) if isinstance(v, float) and math.isfinite(v) else v) for k, v in row.items()}
    print(f"  references {name}: engine {ref_spp} spp vs Mitsuba {mitsuba_spp} spp: flip {row['flip']:.4f} "
          f"rmse {row['rmse']:.4f}, mean alpha {row['mean_alpha_engine']:.4f} / {row['mean_alpha_mitsuba']:.4f}; "
          f"floors flip {row['engine_floor_flip']:.4f} / {row['mitsuba_floor_flip']:.4f}", file=sys.stderr, flush=True)
    rows = []
    for n in series:
        img, secs = got[n]
        stats = {"gpu_ms": secs * 1000, "wall_ms": secs * 1000, "peak_mem_MiB": float("nan"), "width": cam["width"],
                 "height": cam["height"], "note": "Mitsuba 3 llvm_ad_rgb, render call after a warm-up (CPU)"}
        r = row_for(name, "mitsuba", f"spp={n}", stats, errors(ref, img, flip_metric))
        r.update(_suffixed(errors(m_ref, img, flip_metric)))
        rows.append(r)
    return ref, ref_stats, m_ref, row, rows


def _suffixed(err):
    return {f"{k}_mitsuba": (round(v, 6) if math.isfinite(v) else v) for k, v in err.items() if k != "psnr"}


def spheres_scene(scale):
    """A mesh-only check of the two references (tools/mitsuba_check.py --scene spheres): spheres on a plane
    under a directional and a spot light (its cone's hard edge crosses the plane and a sphere), ambient."""
    return {
        "camera": _camera([0.4, 1.3, 3.0], [0, 0.5, 0], 40, scale),
        "background": BACKGROUND + [0], "ambient": [0.08, 0.08, 0.08],
        "lights": [
            {"type": "directional", "direction": [-0.5, -1, -0.3], "color": [1, 1, 1], "intensity": 0.6},
            {"type": "spot", "position": [1.5, 2.5, 1.5], "direction": [-1.6, -2.4, -1.4], "cone_deg": 20,
             "color": [1, 0.9, 0.8], "intensity": 1.2}],
        "meshes": [{"shape": "plane", "size": [6, 6], "color": [0.5, 0.48, 0.45]},
                   {"shape": "sphere", "radius": 0.5, "subdivisions": 32, "translate": [-0.2, 0.5, 0],
                    "color": [0.7, 0.3, 0.25]},
                   {"shape": "sphere", "radius": 0.25, "subdivisions": 24, "translate": [0.7, 0.25, 0.4],
                    "color": [0.3, 0.5, 0.7]}],
    }


def bench_scenes(scale, folder, sweeps=False, extra=False, data_dir=None, log=True):
    """The bench's scenes as [(name, scene dict)]: wisps, head, grass, fox (when Fox.glb exists), curtain;
    with sweeps, every sweep point (sweep_<sweep>_<value>, sweep_base) at the same scale; with extra, the
    mesh-only check scene (spheres)."""
    out = [("wisps", wisps_scene(scale)), ("head", head_scene(scale)), ("grass", grass_scene(scale))]
    dd = data_dir or data_dir_default()
    if os.path.exists(os.path.join(dd, "Fox.glb")):
        out.append(("fox", fox_scene(scale, os.path.abspath(dd))))
    elif log:
        print(f"bench_methods: skipping the fox scene: no Fox.glb in {dd}", file=sys.stderr)
    out.append(("curtain", curtain_scene(scale, os.path.join(folder, "curtain"))))
    if sweeps:
        base, sw, _ = sweep_scenes(scale)
        out.append(("sweep_base", base))
        for sweep, points in sw.items():
            out += [(f"sweep_{sweep}_{v}", sc) for v, sc in points]
    if extra:
        out.append(("spheres", spheres_scene(scale)))
        # The curtain half transparent (stochastic opacity) under a hard-edged spot across it, with hair ambient.
        c = json.loads(json.dumps(dict(out)["curtain"]))
        c["hair"][0].update(transparency=0.5, ambient=[0.03, 0.03, 0.03])
        c["lights"].append({"type": "spot", "position": [0.8, 1.9, 1.2], "direction": [-0.8, -0.7, -1.2],
                            "cone_deg": 12, "color": [1, 0.9, 0.8], "intensity": 1.5})
        out.append(("curtain_spot", c))
    return out


def smoke_scene():
    """A tiny head (64 x 48, 600 strands x 8 segments) for the test suite."""
    s = head_scene(1.0, count=600, segments=8)
    s["camera"].update(width=64, height=48)
    s["hair"][0]["thickness"] = 0.004
    return s


def data_dir_default():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    return os.environ.get("FF_DATA_DIR", os.path.join(here, "..", "shared", "data"))


# ----------------------------------------------------------------------------------------------------------
# Methods and settings: (method label, setting label, CLI arguments).

def main_configs(rt_spps=(1, 4, 16, 64)):
    # blend: masks on screen tiles; blend-lists: the first pipeline (per-pixel lists, back to front, the
    # default), the baseline row, whose per-pixel limit the k-buffers are; independent: Eq. 13.5 on the tiles.
    c = [("blend", "mask", ["--visibility", "mask"])]
    c += [("blend-lists", "lists K=32 (default)", ["--visibility", "lists"])]
    c += [("blend-independent", "independent", ["--visibility", "independent"])]
    c += [("k-buffer", f"K={k}", ["--visibility", "lists", "--max-per-pixel", str(k)]) for k in (16, 8, 4)]
    c += [("unsorted", "", ["--method", "unsorted"]), ("zbuffer", "", ["--method", "zbuffer"]),
          ("wboit", "", ["--method", "wboit"])]
    c += [("raytrace", f"spp={n}", ["--method", "raytrace", "--spp", str(n)]) for n in rt_spps]
    c += [("blend-dom", "dom-res=1024 (default)", ["--hair-shadows", "dom"])]
    c += [("blend-dom", f"dom-res={r}", ["--hair-shadows", "dom", "--dom-res", str(r)]) for r in (512, 2048)]
    c += [("blend-dom", "layers=8", ["--hair-shadows", "dom", "--dom-layers", "8"])]
    c += [("blend-shadows", "hair shadows off", ["--hair-shadows", "off"])]
    c += [("blend-shadows", f"pcf={k}", ["--pcf", str(k)]) for k in (1, 5, 7)]
    c += [("blend-shadows", f"res={r}", ["--shadow-res", str(r)]) for r in (512, 1024, 4096)]
    return c


def sweep_configs():
    """The methods the sweeps compare (each at its default setting)."""
    return [("blend", ["--method", "blend", "--visibility", "mask"]),
            ("blend dom", ["--method", "blend", "--visibility", "mask", "--hair-shadows", "dom"]),
            ("blend lists", ["--method", "blend", "--visibility", "lists"]),
            ("k-buffer K=4", ["--visibility", "lists", "--max-per-pixel", "4"]),
            ("unsorted", ["--method", "unsorted"]), ("zbuffer", ["--method", "zbuffer"]),
            ("wboit", ["--method", "wboit"]), ("raytrace 4spp", ["--method", "raytrace", "--spp", "4"])]


# ----------------------------------------------------------------------------------------------------------
# Running the renderer.

class Renderer:
    """Runs filiform-render on scene dicts in a work folder and reads back stats and images."""

    def __init__(self, build, work, frames, validation=False, snapshot=None):
        """snapshot: a folder to copy the renderer and its SPIR-V into first, so that a rebuild of
        `build` during a long bench cannot mix two versions (the copy runs with FF_SHADER_DIR set)."""
        self.binary = os.path.join(build, "apps", "filiform-render")
        if not os.access(self.binary, os.X_OK):
            raise SystemExit(f"bench_methods: no renderer at {self.binary} (build it, or pass --build)")
        self.env = dict(os.environ)
        self.version = "build"
        if snapshot:
            self.binary, shader_dir, self.version = _snapshot(build, snapshot)
            self.env["FF_SHADER_DIR"] = shader_dir
        self.work, self.frames, self.validation = work, frames, validation
        os.makedirs(work, exist_ok=True)
        self.has_time = os.access("/usr/bin/time", os.X_OK)

    def render(self, scene, args, name, frames=None, out=None, _retried=False):
        """Renders; returns (stats dict with peak_mem_MiB added, image dict from the EXR)."""
        path = os.path.join(self.work, name + ".json")
        with open(path, "w") as f:
            json.dump(scene, f)
        stats_path = os.path.join(self.work, name + ".stats.json")
        out = out or os.path.join(self.work, name + ".exr")
        cmd = [self.binary, path, "-o", out, "--frames", str(frames or self.frames), "--stats", stats_path, "-q"]
        cmd += list(args)
        if "raytrace" not in args and "--shadow-cache" not in args:
            # Time whole frames: shadow buffers remade every frame, as for moving hair (the renderer
            # keeps them between frames of a static scene by default).
            cmd += ["--shadow-cache", "off"]
        if self.validation:
            cmd.append("--validation")
        timed = (["/usr/bin/time", "-v"] + cmd) if self.has_time else cmd
        t0 = time.time()
        p = subprocess.run(timed, capture_output=True, text=True, env=self.env)
        if p.returncode != 0 and "terminated by signal" in p.stderr:
            # An intermittent crash of the renderer (seen once in ~300 runs, not reproducible): retry once.
            print(f"  {name}: renderer crashed ({p.stderr.strip().splitlines()[0]}); retrying", file=sys.stderr)
            t0 = time.time()
            p = subprocess.run(timed, capture_output=True, text=True, env=self.env)
        if p.returncode != 0:
            raise RuntimeError(f"{name}: filiform-render exited {p.returncode}: {p.stderr.strip()[-2000:]}")
        with open(stats_path) as f:
            stats = json.load(f)
        if _lost_fragments(stats, args) and not _retried:
            # An intermittent renderer fault: the strand pass stores no fragment at all (max_list reads
            # 2^23) and the hair vanishes from the image. Render again once; the stats keep a note.
            print(f"  {name}: renderer stored no hair fragments (max_list {stats.get('max_list')}); retrying",
                  file=sys.stderr, flush=True)
            stats, img = self.render(scene, args, name, frames, out, _retried=True)
            stats["note"] = "retried: first run lost all fragments"
            return stats, img
        if _lost_fragments(stats, args):
            stats["note"] = "renderer lost all hair fragments (twice)"
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr)
        stats["peak_mem_MiB"] = round(int(m.group(1)) / 1024.0, 1) if m else float("nan")
        stats["process_s"] = time.time() - t0
        return stats, read_exr(out)


def _snapshot(build, folder):
    """Copies apps/filiform-render and shaders/*.spv from build into folder; returns (binary, shader
    folder, a short content hash naming this version of the renderer)."""
    import hashlib
    import shutil
    shaders = os.path.join(folder, "shaders")
    os.makedirs(shaders, exist_ok=True)
    os.makedirs(os.path.join(folder, "apps"), exist_ok=True)
    h = hashlib.sha256()
    binary = os.path.join(folder, "apps", "filiform-render")
    shutil.copy2(os.path.join(build, "apps", "filiform-render"), binary + ".tmp")
    os.replace(binary + ".tmp", binary)
    with open(binary, "rb") as f:
        h.update(f.read())
    src = os.path.join(build, "shaders")
    for name in sorted(os.listdir(src)):
        if name.endswith(".spv"):
            shutil.copy2(os.path.join(src, name), os.path.join(shaders, name))
            with open(os.path.join(shaders, name), "rb") as f:
                h.update(name.encode() + f.read())
    return binary, shaders, h.hexdigest()[:10]


def _lost_fragments(stats, args):
    """True when a rasterising hair method produced no fragment although the scene has strands."""
    if "raytrace" in args or "--no-hair" in args or not stats.get("strands"):
        return False
    return stats.get("fragments", 0) == 0 or stats.get("max_list", 0) >= 1 << 23


# ----------------------------------------------------------------------------------------------------------
# Errors.

class FlipMetric:
    """Mean LDR-FLIP: the flip_evaluator package when importable, else tools/flip.py."""

    def __init__(self, prefer_package=True):
        self.package = None
        if prefer_package:
            try:
                import flip_evaluator
                self.package = flip_evaluator
            except ImportError:
                pass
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
    return math.sqrt(float(np.mean((composite(a)[0] - composite(b)[0]) ** 2)))


# ----------------------------------------------------------------------------------------------------------
# The bench.

def reference(renderer, scene, name, spp, cache_dir):
    """The scene's reference image (raytrace at spp), cached by scene content and spp."""
    os.makedirs(cache_dir, exist_ok=True)
    key = zlib.crc32((json.dumps(scene, sort_keys=True) + renderer.version).encode()) & 0xFFFFFFFF
    path = os.path.join(cache_dir, f"{name}_spp{spp}_{key:08x}.exr")
    meta = path + ".json"
    if os.path.exists(path) and os.path.exists(meta):
        with open(meta) as f:
            return read_exr(path), json.load(f)
    print(f"  reference {name}: raytrace {spp} spp ...", file=sys.stderr, flush=True)
    stats, img = renderer.render(scene, ["--method", "raytrace", "--spp", str(spp)], f"ref_{name}", frames=1,
                                 out=path + ".tmp.exr")
    os.replace(path + ".tmp.exr", path)
    with open(meta, "w") as f:
        json.dump(stats, f)
    print(f"    {stats['gpu_ms'] / 1000:.1f} s", file=sys.stderr, flush=True)
    return img, stats


def row_for(scene_name, method, setting, stats, err):
    passes = ";".join(f"{k}={v:.1f}" for k, v in stats.get("passes_ms", {}).items())
    r = {"scene": scene_name, "method": method, "setting": setting, "gpu_ms": round(stats["gpu_ms"], 2),
         "wall_ms": round(stats["wall_ms"], 2), "peak_mem_MiB": stats["peak_mem_MiB"],
         "width": stats["width"], "height": stats["height"], "fragments": stats.get("fragments", 0),
         "pixel_overflow": stats.get("pixel_overflow", 0), "pool_overflow": stats.get("pool_overflow", 0),
         "pool_MiB": round(stats.get("pool_bytes", 0) / 2 ** 20, 1), "bands": stats.get("bands", 1),
         "passes": passes, "note": stats.get("note", "")}
    r.update({k: (round(v, 6) if math.isfinite(v) else v) for k, v in err.items()})
    return r


def frames_for(args, default):
    """Frames per timed run. Frame 1 includes lavapipe's shader compilation, so at least 2; the
    expensive ray-traced runs are timed on frame 2 alone."""
    if "raytrace" in args:
        spp = int(args[args.index("--spp") + 1]) if "--spp" in args else 16
        return max(2, default) if spp <= 4 else 2
    return default


def write_csv(path, rows, columns):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)


def run_bench(renderer, scenes, configs, ref_spp, out, flip_metric, mitsuba=None, mitsuba_spp=None,
              mitsuba_series=(1, 4, 16, 64)):
    """Every config on every scene, with errors against the engine's reference (rmse, flip, ...) and, when
    mitsuba is given and works, against Mitsuba's (*_mitsuba columns); OUT/references.csv compares the two."""
    rows, ref_rows = [], []
    for scene_name, scene in scenes:
        t0 = time.time()
        ref, ref_stats, m_ref, ref_row, m_rows = references(
            renderer, mitsuba, scene, scene_name, ref_spp, mitsuba_spp or ref_spp, os.path.join(out, "ref"),
            flip_metric, series=mitsuba_series)
        r0 = row_for(scene_name, "reference", f"spp={ref_spp}", ref_stats,
                     {"rmse": 0.0, "psnr": float("inf"), "alpha_rmse": 0.0, "flip": 0.0})
        if m_ref is not None:
            r0.update(_suffixed(errors(m_ref, ref, flip_metric)))
            ref_rows.append(ref_row)
            write_csv(os.path.join(out, "references.csv"), ref_rows, REF_COLUMNS)
        rows.append(r0)
        rows += m_rows
        for method, setting, args in configs:
            name = f"{scene_name}_{method}_{setting}".replace(" ", "_").replace("=", "").replace("(", "").replace(")", "")
            try:
                stats, img = renderer.render(scene, args, name, frames=frames_for(args, renderer.frames))
            except RuntimeError as e:
                print(f"  {e}", file=sys.stderr)
                continue
            r = row_for(scene_name, method, setting, stats, errors(ref, img, flip_metric))
            extra = ""
            if m_ref is not None:
                r.update(_suffixed(errors(m_ref, img, flip_metric)))
                extra = f"  flip/mitsuba {r['flip_mitsuba']:.4f}"
            rows.append(r)
            print(f"  {scene_name:6s} {method:13s} {setting:16s} gpu {r['gpu_ms']:9.1f} ms  flip {r['flip']:.4f}  "
                  f"rmse {r['rmse']:.4f}  mem {r['peak_mem_MiB']} MiB{extra}", file=sys.stderr, flush=True)
        print(f"  {scene_name}: {time.time() - t0:.0f} s", file=sys.stderr, flush=True)
        write_csv(os.path.join(out, "results.csv"), rows, COLUMNS)
    return rows


# ----------------------------------------------------------------------------------------------------------
# Sweeps and flicker.

def projected_px(thickness, distance, fov_deg, height):
    """Projected width in pixels of a strand of the given diameter at a distance, for a camera."""
    return thickness / (2 * distance * math.tan(math.radians(fov_deg) / 2)) * height


def sweep_scene(scale, thickness=0.0008, count=6000, elevation=None, segments=24):
    """The sweeps' simple scene: a head of `count` strands, fixed camera; optionally a sun at `elevation`."""
    s = head_scene(scale, count=count, segments=segments)
    s["hair"][0]["thickness"] = thickness
    if elevation is not None:
        s["lights"] = [{"type": "directional", "direction": sun(elevation, 20.0), "color": [1, 0.95, 0.85],
                        "intensity": 1.6}]
    return s


def sweep_scenes(scale):
    """The sweeps' scenes: (base scene, {sweep: [(value, scene)]}, camera-to-head distance)."""
    base = sweep_scene(scale)
    cam = base["camera"]
    distance = math.dist(cam["eye"], [0, 1.4, 0])  # camera to the head's centre
    target_px = [0.02, 0.05, 0.1, 0.25, 0.5, 1, 2, 4, 8]
    sweeps = {
        "thickness": [(px, sweep_scene(scale, thickness=px * 2 * distance * math.tan(math.radians(cam["fov_y"]) / 2)
                                       / cam["height"])) for px in target_px],
        "density": [(n, sweep_scene(scale, count=n)) for n in (500, 2000, 8000, 32000)],
        "light_elevation": [(e, sweep_scene(scale, elevation=e)) for e in (2, 5, 10, 30, 60)],
    }
    return base, sweeps, distance


SWEEP_NAMES = ("thickness", "density", "light_elevation", "shadow_res")


def run_sweeps(renderer, scale, ref_spp, out, flip_metric, mitsuba=None, names=SWEEP_NAMES):
    """Error against thickness, density, light elevation and shadow resolution (those in names), for
    every method (and, with a MitsubaRefs, against Mitsuba's reference too)."""
    rows, ref_rows = [], []
    base, sweeps, distance = sweep_scenes(scale)
    sweeps = {k: v for k, v in sweeps.items() if k in names}
    methods = sweep_configs()
    for sweep, points in sweeps.items():
        for value, scene in points:
            tag = f"{sweep}_{value}"
            ref, _, m_ref, ref_row, _ = references(renderer, mitsuba, scene, f"sweep_{tag}", ref_spp, ref_spp,
                                                   os.path.join(out, "ref"), flip_metric)
            if ref_row:
                ref_rows.append(ref_row)
            for method, args in methods:
                try:
                    stats, img = renderer.render(scene, args, f"sw_{tag}_{method}".replace(" ", "_"), frames=1)
                except RuntimeError as e:
                    print(f"  {e}", file=sys.stderr)
                    continue
                e = errors(ref, img, flip_metric)
                if m_ref is not None:
                    e.update(_suffixed(errors(m_ref, img, flip_metric)))
                rows.append({"sweep": sweep, "value": value, "method": method, **e,
                             "pixel_overflow": stats.get("pixel_overflow", 0)})
                print(f"  sweep {sweep}={value} {method}: flip {e['flip']:.4f}", file=sys.stderr, flush=True)
    # Shadow-buffer resolution: the shadow-buffer methods only (the reference has exact shadows).
    if "shadow_res" not in names:
        return _write_sweeps(out, rows, ref_rows), distance
    ref, _, m_ref, ref_row, _ = references(renderer, mitsuba, base, "sweep_base", ref_spp, ref_spp,
                                           os.path.join(out, "ref"), flip_metric)
    if ref_row:
        ref_rows.append(ref_row)
    for res in (256, 512, 1024, 2048, 4096):
        for method, args in methods:
            if "raytrace" in method:
                continue
            # Deep opacity maps keep their default ratio to the hairless map (1024 : 2048).
            extra = ["--dom-res", str(res // 2)] if "dom" in args else []
            try:
                stats, img = renderer.render(base, args + ["--shadow-res", str(res)] + extra,
                                             f"sw_res{res}_{method}".replace(" ", "_"), frames=1)
            except RuntimeError as e:  # e.g. maps over the device's buffer limit: a missing point
                print(f"  {e}", file=sys.stderr)
                continue
            e = errors(ref, img, flip_metric)
            if m_ref is not None:
                e.update(_suffixed(errors(m_ref, img, flip_metric)))
            rows.append({"sweep": "shadow_res", "value": res, "method": method, **e,
                         "pixel_overflow": stats.get("pixel_overflow", 0)})
            print(f"  sweep shadow_res={res} {method}: flip {e['flip']:.4f}", file=sys.stderr, flush=True)
    return _write_sweeps(out, rows, ref_rows), distance


def _write_sweeps(out, rows, ref_rows):
    write_csv(os.path.join(out, "sweeps.csv"), rows,
              ["sweep", "value", "method", "rmse", "psnr", "alpha_rmse", "flip", "pixel_overflow",
               "rmse_mitsuba", "alpha_rmse_mitsuba", "flip_mitsuba"])
    if ref_rows:
        write_csv(os.path.join(out, "sweep_references.csv"), ref_rows, REF_COLUMNS)
    return rows


def run_flicker(renderer, scale, ref_spp, out, frames=8, step_px=0.3):
    """Flicker of each method over a sequence of sub-pixel camera moves, minus the reference's."""
    base = sweep_scene(scale, thickness=0.0006, count=12000)
    cam = base["camera"]
    eye, target = np.array(cam["eye"], float), np.array(cam["target"], float)
    # One pixel at the target distance, in world units; move eye and target together sideways (x).
    px_world = 2 * np.linalg.norm(target - eye) * math.tan(math.radians(cam["fov_y"]) / 2) / cam["height"]
    seqs = {}
    methods = [("reference", None)] + sweep_configs()
    for i in range(frames):
        scene = json.loads(json.dumps(base))
        shift = np.array([i * step_px * px_world, 0, 0])
        scene["camera"]["eye"] = list(eye + shift)
        scene["camera"]["target"] = list(target + shift)
        for method, args in methods:
            if args is None:
                img, _ = reference(renderer, scene, f"flicker_{i}", ref_spp, os.path.join(out, "ref"))
            else:
                _, img = renderer.render(scene, args, f"fl_{i}_{method}".replace(" ", "_"), frames=1)
            seqs.setdefault(method, []).append(composite(img)[0])
    rows = []
    change = {m: float(np.mean([np.abs(b - a).mean() for a, b in zip(s, s[1:])])) for m, s in seqs.items()}
    for method in seqs:
        rows.append({"method": method, "frame_change": change[method], "flicker": change[method] - change["reference"]})
        print(f"  flicker {method}: change {change[method]:.5f}  flicker {rows[-1]['flicker']:+.5f}",
              file=sys.stderr, flush=True)
    write_csv(os.path.join(out, "flicker.csv"), rows, ["method", "frame_change", "flicker"])
    return rows, step_px


# ----------------------------------------------------------------------------------------------------------
# Smoke test.

def run_smoke(renderer, out, flip_metric):
    """Tiny bench plus the reference's convergence check; returns the exit status."""
    scene = smoke_scene()
    configs = [c for c in main_configs(rt_spps=(1, 4)) if c[0] in ("blend", "zbuffer", "wboit", "raytrace")]
    rows = run_bench(renderer, [("smoke", scene)], configs, 16, out, flip_metric)
    failures = []
    with open(os.path.join(out, "results.csv")) as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        got = list(reader)
    if missing:
        failures.append(f"results.csv lacks columns {missing}")
    if len(got) != len(configs) + 1:
        failures.append(f"results.csv has {len(got)} rows, expected {len(configs) + 1}")
    for r in got:
        for c in ("gpu_ms", "rmse", "psnr", "alpha_rmse", "flip"):
            if r.get(c) in (None, ""):
                failures.append(f"{r['method']} {r['setting']}: empty {c}")
    # Convergence: RMSE of 1, 4, 16 spp against 64 spp must fall.
    _, hi = renderer.render(scene, ["--method", "raytrace", "--spp", "64"], "conv_64", frames=1)
    errs = []
    for n in (1, 4, 16):
        _, img = renderer.render(scene, ["--method", "raytrace", "--spp", str(n)], f"conv_{n}", frames=1)
        errs.append(rmse_linear(hi, img))
    print(f"  reference convergence, RMSE vs 64 spp: " + ", ".join(f"{n} spp {e:.5f}" for n, e in zip((1, 4, 16), errs)),
          file=sys.stderr)
    if not (errs[0] > errs[1] > errs[2]):
        failures.append(f"reference does not converge: RMSE vs 64 spp at 1/4/16 spp = {errs}")
    if not any(math.isfinite(float(r["flip"])) and float(r["flip"]) > 0 for r in got if r["method"] != "reference"):
        failures.append("no finite, positive FLIP error")
    for msg in failures:
        print("BenchSmoke FAILED: " + msg, file=sys.stderr)
    print(f"BenchSmoke: {len(rows)} rows, FLIP by {flip_metric.name}, "
          f"{'ok' if not failures else 'FAILED'}", file=sys.stderr)
    return 1 if failures else 0


# ----------------------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="CMake build folder holding apps/filiform-render")
    ap.add_argument("--out", default="bench_out", help="output folder (CSV, charts, cached references)")
    ap.add_argument("--scale", type=float, default=1.0, help="image size relative to 1280x720 (default 1)")
    ap.add_argument("--quick", action="store_true", help="320x180 (--scale 0.25) and a 64-spp reference")
    ap.add_argument("--ref-spp", type=int, default=256, help="reference samples per pixel (default 256)")
    ap.add_argument("--frames", type=int, default=3, help="frames per timed run (medians of frames 2..N)")
    ap.add_argument("--scenes", default="wisps,head,grass,fox,curtain", help="comma-separated subset of scenes")
    ap.add_argument("--sweeps", action="store_true", help="also run the stability sweeps")
    ap.add_argument("--flicker", action="store_true", help="also run the temporal-stability sequence")
    ap.add_argument("--sweep-names", default=",".join(SWEEP_NAMES),
                    help="comma-separated sweeps to run (default: all of " + ", ".join(SWEEP_NAMES) + ")")
    ap.add_argument("--sweep-scale", type=float, default=0.25, help="image size of sweeps and flicker (default 0.25)")
    ap.add_argument("--sweep-ref-spp", type=int, default=64, help="reference spp of sweeps and flicker (default 64)")
    ap.add_argument("--flicker-ref-spp", type=int, default=256,
                    help="reference spp of the flicker sequence (default 256: its own noise counts as change)")
    ap.add_argument("--no-bench", action="store_true", help="skip the main bench (sweeps / flicker only)")
    ap.add_argument("--own-flip", action="store_true", help="use tools/flip.py even if flip_evaluator is importable")
    ap.add_argument("--smoke", action="store_true", help="the test-suite configuration (seconds)")
    ap.add_argument("--mitsuba-spp", type=int, default=None,
                    help="Mitsuba 3 reference samples per pixel (default: --ref-spp; sweeps: --sweep-ref-spp)")
    ap.add_argument("--mitsuba-python", help="a Python with mitsuba (default: FF_MITSUBA_PYTHON, BUILD/venv, build/venv)")
    ap.add_argument("--no-mitsuba", action="store_true", help="skip the second reference (Mitsuba 3)")
    a = ap.parse_args()
    if a.quick:
        a.scale, a.ref_spp = 0.25, min(a.ref_spp, 64)
    os.makedirs(a.out, exist_ok=True)
    validation = os.environ.get("FF_VALIDATION") == "1"
    renderer = Renderer(a.build, os.path.join(a.out, "work"), a.frames, validation=validation,
                        snapshot=None if a.smoke else os.path.join(a.out, "renderer"))
    print(f"bench_methods: renderer {renderer.binary} (version {renderer.version})", file=sys.stderr)
    flip_metric = FlipMetric(prefer_package=not a.own_flip)
    print(f"bench_methods: FLIP by {flip_metric.name}", file=sys.stderr)
    if a.smoke:
        return run_smoke(renderer, a.out, flip_metric)

    import plots  # tools/plots.py (matplotlib)
    mitsuba = None
    if not a.no_mitsuba:
        mitsuba = MitsubaRefs(a.build, os.path.join(a.out, "ref"), python=a.mitsuba_python)
        if mitsuba.ok:
            print(f"bench_methods: second reference: Mitsuba 3 in {mitsuba.python}", file=sys.stderr)
        else:
            print(f"bench_methods: skipping the Mitsuba 3 reference: {mitsuba.why}", file=sys.stderr)
            mitsuba = None
    t_start = time.time()
    if not a.no_bench:
        wanted = a.scenes.split(",")
        known = dict(bench_scenes(a.scale, a.out, log="fox" in wanted, extra=True))
        scenes = []
        for name in wanted:
            if name in known:
                scenes.append((name, known[name]))
            elif name != "fox":
                raise SystemExit(f"bench_methods: unknown scene {name!r}")
        rows = run_bench(renderer, scenes, main_configs(), a.ref_spp, a.out, flip_metric, mitsuba=mitsuba,
                         mitsuba_spp=a.mitsuba_spp or a.ref_spp)
        plots.chart(rows, os.path.join(a.out, "chart.png"))
        print(f"bench: {time.time() - t_start:.0f} s", file=sys.stderr)
    if a.sweeps:
        t0 = time.time()
        rows, distance = run_sweeps(renderer, a.sweep_scale, a.sweep_ref_spp, a.out, flip_metric, mitsuba=mitsuba,
                                    names=a.sweep_names.split(","))
        plots.sweeps(rows, a.out)
        print(f"sweeps: {time.time() - t0:.0f} s", file=sys.stderr)
    if a.flicker:
        t0 = time.time()
        rows, step = run_flicker(renderer, a.sweep_scale, a.flicker_ref_spp, a.out)
        plots.flicker(rows, step, os.path.join(a.out, "flicker.png"))
        print(f"flicker: {time.time() - t0:.0f} s", file=sys.stderr)
    print(f"bench_methods: done in {time.time() - t_start:.0f} s; results in {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
