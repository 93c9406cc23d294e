"""Running build/apps/filiform-render on scene dicts and reading back its --stats JSON (and its image).

    run_stats  one plain run, stats only (bench.py, bench_scaling.py)
    Renderer   runs with the image read back as EXR, peak memory from /usr/bin/time, retries of the
               renderer's intermittent faults, optionally from a snapshot of the build (the accuracy benches)
    reference  a scene's ray-traced reference image, cached by scene content, spp and renderer version
    SEED_PIPELINE  the options of the seed pipeline as first built (the defaults before 2026-12-17)
"""
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time
import zlib

from .files import read_exr

# filiform-render's options for the seed pipeline as first built: per-pixel lists blended back to front, the
# binary hair shadow buffer, --lod-px 0.25, one surface sample, a 3x3 PCF kernel (the benches' `_seed` /
# `blend-seed` rows).
SEED_PIPELINE = ["--visibility", "lists", "--hair-shadows", "binary", "--lod-px", "0.25", "--surface-spp", "1",
                 "--pcf", "3"]


def run_stats(binary, scene, args, frames, workdir, name):
    """Writes the scene to workdir/name.json, renders it (PNG) for `frames` frames with --stats; returns the
    stats dict with process_ms added (the whole process, start-up included). Raises CalledProcessError."""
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


def reference(renderer, scene, name, spp, cache_dir):
    """The scene's reference image (raytrace at spp) and its stats, cached by scene content, spp and the
    renderer's version (a snapshot's hash; "build" without one)."""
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
