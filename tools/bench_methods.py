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
--smoke   one tiny scene (64x48), a few methods, reference at 16 spp; checks the CSV's columns, that
          the reference converges (RMSE against 64 spp falls from 1 to 4 to 16 spp) and that the tools'
          scripts import benchlib and not each other (benchlib/layout.py); exit 1 otherwise.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time
import zlib

import numpy as np

from benchlib.files import channels, write_csv
from benchlib.layout import import_problems
from benchlib.metrics import FlipMetric, composite, errors, rmse_linear
from benchlib.runner import SEED_PIPELINE, Renderer, reference
from benchlib.scenes import bench_scenes, smoke_scene, sweep_scene, sweep_scenes

COLUMNS = ["scene", "method", "setting", "gpu_ms", "wall_ms", "peak_mem_MiB", "rmse", "psnr", "alpha_rmse", "flip",
           "width", "height", "fragments", "pixel_overflow", "pool_overflow", "pool_MiB", "bands", "passes", "note",
           "rmse_mitsuba", "alpha_rmse_mitsuba", "flip_mitsuba"]


# ----------------------------------------------------------------------------------------------------------
# The second reference: Mitsuba 3, run as `mitsuba_check.py --render` in a Python that has it.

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
            out[n] = (channels(rgba), times[str(n)])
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


# ----------------------------------------------------------------------------------------------------------
# Methods and settings: (method label, setting label, CLI arguments).

def main_configs(rt_spps=(1, 4, 16, 64)):
    # blend: the defaults (masks on screen tiles, deep opacity maps, --lod-px 0.1, surfaces 3x3 at edges);
    # blend-seed: the seed pipeline as first built (per-pixel lists back to front, the binary hair shadow buffer,
    # --lod-px 0.25, one surface sample, --pcf 3: the defaults before 2026-12-17), the baseline row;
    # blend-lists: the lists with the other defaults, whose per-pixel limit the k-buffers are; independent:
    # Eq. 13.5 on the tiles.
    c = [("blend", "mask (default)", [])]
    c += [("blend-seed", "lists, binary, lod 0.25, 1 spp, pcf 3", SEED_PIPELINE)]
    c += [("blend-lists", "lists K=32", ["--visibility", "lists"])]
    c += [("blend-independent", "independent", ["--visibility", "independent"])]
    c += [("k-buffer", f"K={k}", ["--visibility", "lists", "--max-per-pixel", str(k)]) for k in (16, 8, 4)]
    c += [("unsorted", "", ["--method", "unsorted"]), ("zbuffer", "", ["--method", "zbuffer"]),
          ("wboit", "", ["--method", "wboit"])]
    c += [("raytrace", f"spp={n}", ["--method", "raytrace", "--spp", str(n)]) for n in rt_spps]
    c += [("blend-dom", f"dom-res={r}", ["--dom-res", str(r)]) for r in (512, 2048)]
    c += [("blend-dom", "layers=8", ["--dom-layers", "8"])]
    c += [("blend-shadows", "binary", ["--hair-shadows", "binary"])]
    c += [("blend-shadows", "hair shadows off", ["--hair-shadows", "off"])]
    c += [("blend-shadows", f"pcf={k}", ["--pcf", str(k)]) for k in (1, 5, 7)]
    c += [("blend-shadows", f"res={r}", ["--shadow-res", str(r)]) for r in (512, 1024, 4096)]
    return c


def sweep_configs():
    """The methods the sweeps compare (each at its default setting)."""
    return [("blend", ["--method", "blend"]),
            ("blend binary", ["--method", "blend", "--hair-shadows", "binary"]),
            ("blend seed", ["--method", "blend"] + SEED_PIPELINE),
            ("k-buffer K=4", ["--visibility", "lists", "--max-per-pixel", "4"]),
            ("unsorted", ["--method", "unsorted"]), ("zbuffer", ["--method", "zbuffer"]),
            ("wboit", ["--method", "wboit"]), ("raytrace 4spp", ["--method", "raytrace", "--spp", "4"])]


# ----------------------------------------------------------------------------------------------------------
# The bench.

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
    # The scripts' import rule (no script imports another; no cycle in benchlib), kept by the test suite.
    failures = import_problems(os.path.dirname(os.path.abspath(__file__)))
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

    from benchlib import plots  # matplotlib: loaded only where charts are drawn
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