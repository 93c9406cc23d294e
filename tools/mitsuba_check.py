#!/usr/bin/env python3
"""An independent reference: Mitsuba 3 (LLVM variant) renders any filiform scene with the engine's lighting model.

    PY=/path/to/build/venv/bin/python     # tools/setup_bench.sh: mitsuba, flip-evaluator
    $PY tools/mitsuba_check.py --scene curtain [--scale 0.25] [--spp 64] [--build build] [--out bench_out/mitsuba]
    $PY tools/mitsuba_check.py --all [...]            # every bench scene (tools/bench_methods.py)
    $PY tools/mitsuba_check.py --render SCENE.ffx --spp 16,64 --out-prefix DIR/name [--warmup]

(The LLVM variant needs a libLLVM newer than Debian 12's 15, which aborts with "Cannot select: fmaximum":
setup_bench.sh installs libllvm19 and this script points DRJIT_LIBLLVM_PATH at it.)

Both renderers see the same geometry: `filiform-export` (apps/export_main.cpp) loads the scene through the
engine, generators, glTF meshes, hair files and all, and writes the full-detail strands, meshes, materials,
lights and camera that the engine's brute-force reference (`--method raytrace`, shaders/raytrace.comp)
traces. This script builds a Mitsuba scene from that file: strands as one `linearcurve` (round tapered
segments, radius = diameter / 2, spherical joints and end caps), meshes as `mi.Mesh` with the exported
vertex normals. A Python integrator (FfReference) does exactly what raytrace.comp does, with Mitsuba's
ray casts, sensor, stratified sampler and box-filtered film:
  meshes  ambient * albedo + sum_i S_i L_i albedo max(0, n.l), n the interpolated vertex normal turned
          toward the viewer; shadow rays from p + n * 1e-4 (1 + |p|), meshes and hair occlude;
  hair    Eq. 13.3 Ka + sum_i S_i L_i (Kd sin(theta) + Ks max(0, cos(theta + phi - pi - psi))^n), at the axis
          point (the hit projected onto its segment, u in [0, 1]), with the engine's interpolated tangents
          and Kd; shadow rays from the axis point, the strand's own segment and its two neighbours skipped
          (re-cast beyond them), every other segment and mesh occludes; strands of opacity < 1 are hit
          with probability = opacity (primary rays only; up to 16 crossings);
  lights  directional (L = color * intensity) and spot with a hard cone and no falloff (not Mitsuba's spot).
Alpha is the coverage; the image is premultiplied linear RGBA composited over the scene's background as
the engine does (README "Conventions"), so it compares directly with the engine's EXR.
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

from benchlib.files import channels
from benchlib.metrics import FlipMetric, composite, errors, srgb
from benchlib.runner import Renderer
from benchlib.scenes import bench_scenes

if "DRJIT_LIBLLVM_PATH" not in os.environ and os.path.exists("/usr/lib/x86_64-linux-gnu/libLLVM-19.so"):
    os.environ["DRJIT_LIBLLVM_PATH"] = "/usr/lib/x86_64-linux-gnu/libLLVM-19.so"


# ----------------------------------------------------------------------------------------------------------
# The export file (apps/export_main.cpp): "FFEXPORT", uint64 header length, JSON header, aligned arrays.

def read_export(path):
    """Returns (header dict, {array name: numpy array}) of a filiform-export file."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 16 or data[:8] != b"FFEXPORT":
        raise ValueError(f"{path}: not a filiform-export file (no FFEXPORT magic)")
    (hlen,) = struct.unpack_from("<Q", data, 8)
    header = json.loads(data[16:16 + hlen].decode("utf-8"))
    if header.get("format") != "filiform-export" or header.get("version") != 1:
        raise ValueError(f"{path}: unsupported export format {header.get('format')} {header.get('version')}")
    arrays = {}
    for name, a in header["arrays"].items():
        dt = np.dtype(a["dtype"])
        count = int(np.prod(a["shape"])) if a["shape"] else 1
        if a["offset"] + count * dt.itemsize > len(data):
            raise ValueError(f"{path}: array {name} runs past the end of the file")
        arrays[name] = np.frombuffer(data, dt, count, a["offset"]).reshape(a["shape"])
    return header, arrays


def export_scene(binary, scene_json, out_path):
    """Runs filiform-export on a scene file; raises RuntimeError with its message on failure."""
    p = subprocess.run([binary, scene_json, out_path, "-q"], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"filiform-export {scene_json}: {p.stderr.strip()[-2000:]}")
    return out_path


def point_tangents(points, first):
    """The engine's vertex tangents (shaders/include/strand_geometry.glsl): at each point the normalized sum of
    the unit directions of its two segments (one at a root or tip; +Y when both are degenerate)."""
    p = points.astype(np.float64)
    n = len(p)
    idx = np.arange(n)
    strand = np.searchsorted(first, idx, side="right") - 1
    lo, hi = first[strand], first[strand + 1] - 1
    prev = np.where(idx > lo, idx - 1, idx)
    nxt = np.where(idx < hi, idx + 1, idx)

    def unit(v):
        ln = np.linalg.norm(v, axis=1, keepdims=True)
        return np.where(ln > 0, v / np.where(ln > 0, ln, 1), 0)

    t = unit(p - p[prev]) + unit(p[nxt] - p)
    ln = np.linalg.norm(t, axis=1, keepdims=True)
    return np.where(ln > 0, t / np.where(ln > 0, ln, 1), np.array([0.0, 1.0, 0.0]))


def write_curves(path, header, arrays):
    """Mitsuba linearcurve text: "x y z radius" per control point, a blank line between curves. Strands with fewer
    than two points are left out. Returns the global point index of each curve segment's first point."""
    first = arrays["strand_first"].astype(np.int64)
    pts = arrays["strand_points"]
    rad = arrays["strand_thickness"] * 0.5
    counts = np.diff(first)
    keep = counts >= 2
    lines = np.char.add(np.char.add(np.char.add(np.char.mod("%.9g ", pts[:, 0]), np.char.mod("%.9g ", pts[:, 1])),
                                    np.char.mod("%.9g ", pts[:, 2])), np.char.mod("%.9g", rad))
    seg_a = []
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        for s in np.nonzero(keep)[0]:
            a, b = first[s], first[s + 1]
            f.write("\n".join(lines[a:b]))
            f.write("\n\n")
            seg_a.append(np.arange(a, b - 1))
    os.replace(tmp, path)
    return np.concatenate(seg_a) if seg_a else np.zeros(0, np.int64)


# ----------------------------------------------------------------------------------------------------------
# The Mitsuba side.

class MitsubaReference:
    """A Mitsuba scene built from an export, and the integrator that shades it as raytrace.comp does."""

    def __init__(self, export_path, work_dir=None, variant="llvm_ad_rgb", hair_shadows=True):
        """hair_shadows False: strands occlude no shadow ray (meshes still do), as filiform-render --hair-shadows
        none; comparing the two separates an image's hair-shadow error from the rest."""
        import drjit as dr
        import mitsuba as mi
        mi.set_variant(variant)
        self.dr, self.mi = dr, mi
        self.hair_shadows = hair_shadows
        self.header, arrays = read_export(export_path)
        h = self.header
        work_dir = work_dir or os.path.dirname(os.path.abspath(export_path))
        cam = h["camera"]
        self.width, self.height = cam["width"], cam["height"]
        self.background = np.asarray(h["background"], np.float64)
        scene = {"type": "scene"}
        # Camera: the engine's pinhole (full vertical fov, row 0 at the top, box-filtered pixels).
        eye = np.asarray(cam["eye"], np.float64)
        extent = np.abs(arrays["strand_points"]).max() if len(arrays["strand_points"]) else 1.0
        if len(arrays["mesh_positions"]):
            extent = max(extent, float(np.abs(arrays["mesh_positions"]).max()))
        extent = max(float(extent), float(np.abs(eye).max()), 1.0)
        self.sensor_dict = {
            "type": "perspective", "fov": cam["fov_y"], "fov_axis": "y",
            "near_clip": 1e-6 * extent, "far_clip": 1e3 * extent,
            "to_world": mi.ScalarTransform4f().look_at(origin=cam["eye"], target=cam["target"], up=cam["up"]),
            "film": {"type": "hdrfilm", "width": self.width, "height": self.height, "pixel_format": "rgba",
                     "rfilter": {"type": "box"}},
            "sampler": {"type": "stratified", "sample_count": 4},
        }
        scene["sensor"] = self.sensor_dict
        # Meshes: one mi.Mesh per engine mesh, albedo as a per-face attribute.
        P, N, I = arrays["mesh_positions"], arrays["mesh_normals"], arrays["mesh_indices"]
        for m, md in enumerate(h["meshes"]):
            nt = md["triangle_count"]
            if nt == 0:
                continue
            v0, nv, t0 = md["first_vertex"], md["vertex_count"], md["first_triangle"]
            mesh = mi.Mesh(f"mesh{m}", nv, nt, has_vertex_normals=True)
            params = mi.traverse(mesh)
            params["vertex_positions"] = mi.Float(np.ascontiguousarray(P[v0:v0 + nv]).reshape(-1))
            params["vertex_normals"] = mi.Float(np.ascontiguousarray(N[v0:v0 + nv]).reshape(-1))
            params["faces"] = mi.UInt32((I[t0:t0 + nt] - v0).astype(np.uint32).reshape(-1))
            params.update()
            mesh.add_attribute("face_albedo", 3, mi.Float(np.tile(np.asarray(md["albedo"], np.float32), nt)))
            scene[f"mesh{m}"] = mesh
        # Strands: one linearcurve, segments in file order (si.prim_index), per-segment data for the integrator.
        first = arrays["strand_first"].astype(np.int64)
        self.has_hair = bool(np.any(np.diff(first) >= 2))
        self.any_transparent = False
        if self.has_hair:
            curves = os.path.join(work_dir, os.path.basename(export_path) + ".curves.txt")
            seg_a = write_curves(curves, h, arrays)
            scene["hair"] = {"type": "linearcurve", "filename": curves}
            pts = arrays["strand_points"].astype(np.float32)
            tan = point_tangents(pts, first).astype(np.float32)
            strand_of = (np.searchsorted(first, seg_a, side="right") - 1).astype(np.int64)
            local = seg_a - first[strand_of]
            mats = h["hair_materials"]
            mat = arrays["strand_material"][strand_of].astype(np.int64)
            amb = np.asarray([m_["ambient"] for m_ in mats], np.float32)[mat]
            spec = np.asarray([m_["specular"] for m_ in mats], np.float32)[mat]
            shin = np.asarray([m_["shininess"] for m_ in mats], np.float32)[mat]
            shift = np.asarray([m_["shift_rad"] for m_ in mats], np.float32)[mat]
            col = arrays["strand_color"].astype(np.float32)
            op = arrays["strand_opacity"].astype(np.float32)
            self.any_transparent = bool(np.any(op < 1))

            def v3(a):
                return mi.Float(np.ascontiguousarray(a, np.float32).reshape(-1))

            self.seg = {
                "a": v3(pts[seg_a]), "b": v3(pts[seg_a + 1]), "t0": v3(tan[seg_a]), "t1": v3(tan[seg_a + 1]),
                "kd0": v3(col[seg_a]), "kd1": v3(col[seg_a + 1]),
                "op0": mi.Float(op[seg_a]), "op1": mi.Float(op[seg_a + 1]),
                "strand": mi.UInt32(strand_of.astype(np.uint32)), "local": mi.UInt32(local.astype(np.uint32)),
                "ka": v3(amb), "ks": v3(spec), "n": mi.Float(shin), "psi": mi.Float(shift),
            }
        self.scene = mi.load_dict(scene)
        self.lights = h["lights"]
        self.ambient = h["ambient"]
        self.integrator = self._make_integrator()

    def _make_integrator(self):
        dr, mi = self.dr, self.mi
        owner = self

        class FfReference(mi.SamplingIntegrator):
            def __init__(self, props=mi.Properties()):
                mi.SamplingIntegrator.__init__(self, props)

            def sample(self, scene, sampler, ray, medium=None, active=True):
                return owner._sample(scene, sampler, ray, active)

            def aov_names(self):
                return []

            def to_string(self):
                return "FfReference"

        return FfReference()

    # Shading, vectorized over the wavefront.
    def _gather3(self, name, idx, active):
        return self.dr.gather(self.mi.Vector3f, self.seg[name], idx, active)

    def _light_dir(self, light, p):
        """(l, tmax, in_cone mask) of a light seen from p."""
        dr, mi = self.dr, self.mi
        d = mi.Vector3f(light["direction"])
        if light["type"] == "spot":
            v = mi.Vector3f(light["position"]) - p
            dist = dr.norm(v)
            l = v / dist
            return l, dist, dr.dot(-l, d) >= light["cos_cone"]
        return -d, mi.Float(1e30), mi.Bool(True)

    def _occluded_from_hair(self, scene, o, l, tmax, strand, local, active):
        """Shadow ray from a strand's axis point: True where a mesh or any segment other than the strand's own
        segment and its neighbours lies within tmax (without hair shadows: a mesh). Skipped hits are stepped over
        by re-casting beyond them."""
        dr, mi = self.dr, self.mi
        blocked = mi.Bool(False)
        searching = mi.Bool(active)
        origin = mi.Point3f(o)
        remaining = mi.Float(tmax)
        for _ in range(6 if self.hair_shadows else 64):
            ray = mi.Ray3f(origin, l)
            ray.maxt = remaining
            pi = scene.ray_intersect_preliminary(ray, active=searching)
            hit = searching & pi.is_valid()
            is_mesh = pi.shape.is_mesh()
            s2 = dr.gather(mi.UInt32, self.seg["strand"], pi.prim_index, hit & ~is_mesh)
            l2 = dr.gather(mi.UInt32, self.seg["local"], pi.prim_index, hit & ~is_mesh)
            near = (s2 == strand) & ((l2 + 1 == local) | (l2 == local) | (l2 == local + 1))
            skip = hit & ~is_mesh & near
            if not self.hair_shadows:
                skip = hit & ~is_mesh  # every strand is stepped over: only meshes occlude
            blocked |= hit & ~skip
            step = pi.t + 1e-5 * (1.0 + pi.t)
            origin = dr.select(skip, origin + l * step, origin)
            remaining = dr.select(skip, remaining - step, remaining)
            searching = skip & (remaining > 0)
        return blocked

    def _sample(self, scene, sampler, ray, active):
        dr, mi = self.dr, self.mi
        o = mi.Point3f(ray.o)
        d = mi.Vector3f(ray.d)
        # Primary ray: up to 16 crossings of transparent strands (stochastic opacity), as raytrace.comp.
        passes = 16 if self.any_transparent else 1
        pending = mi.Bool(active)
        found = mi.Bool(False)
        si_final = dr.zeros(mi.SurfaceInteraction3f)
        for _ in range(passes):
            r = mi.Ray3f(o, d)
            si = scene.ray_intersect(r, active=pending)
            hit = pending & si.is_valid()
            stop = pending & ~hit
            if self.any_transparent and self.has_hair:
                hair = hit & ~si.shape.is_mesh()
                a = self._gather3("a", si.prim_index, hair)
                b = self._gather3("b", si.prim_index, hair)
                ax = b - a
                u = dr.clip(dr.dot(si.p - a, ax) / dr.maximum(dr.squared_norm(ax), 1e-30), 0.0, 1.0)
                opac = dr.lerp(dr.gather(mi.Float, self.seg["op0"], si.prim_index, hair),
                               dr.gather(mi.Float, self.seg["op1"], si.prim_index, hair), u)
                through = hair & (sampler.next_1d(hair) >= opac)
            else:
                through = mi.Bool(False)
            accept = hit & ~through
            si_final[accept] = si
            found |= accept
            o = dr.select(through, si.p + d * (1e-5 * (1.0 + si.t)), o)
            pending = through & ~stop
        si = si_final
        is_mesh = found & si.shape.is_mesh()
        is_hair = found & ~si.shape.is_mesh() if self.has_hair else mi.Bool(False)
        L = mi.Color3f(0.0)
        # Meshes.
        n = si.sh_frame.n
        n = dr.select(dr.dot(n, d) > 0, -n, n)
        albedo = mi.Color3f(si.shape.eval_attribute_3("face_albedo", si, is_mesh))
        Lm = mi.Color3f(self.ambient) * albedo
        q = si.p + n * (1e-4 * (1.0 + dr.norm(si.p)))
        for light in self.lights:
            l, tmax, cone = self._light_dir(light, q)
            ndl = dr.dot(n, l)
            test = is_mesh & cone & (ndl > 0)
            sray = mi.Ray3f(q, l)
            sray.maxt = tmax
            if self.hair_shadows:
                occ = scene.ray_test(sray, active=test)
            else:  # meshes only (no strand is the ray's own: strand index ~0)
                occ = self._occluded_from_hair(scene, q, l, tmax, mi.UInt32(0xFFFFFFFF), mi.UInt32(0), test)
            lit = test & ~occ
            Lm += dr.select(lit, mi.Color3f(light["radiance"]) * albedo * ndl, 0.0)
        L = dr.select(is_mesh, Lm, L)
        # Hair: Eq. 13.3 at the axis point.
        if self.has_hair:
            k = si.prim_index
            a = self._gather3("a", k, is_hair)
            b = self._gather3("b", k, is_hair)
            ax = b - a
            u = dr.clip(dr.dot(si.p - a, ax) / dr.maximum(dr.squared_norm(ax), 1e-30), 0.0, 1.0)
            axis_p = dr.lerp(a, b, u)
            t = dr.normalize(dr.lerp(self._gather3("t0", k, is_hair), self._gather3("t1", k, is_hair), u))
            kd = dr.lerp(self._gather3("kd0", k, is_hair), self._gather3("kd1", k, is_hair), u)
            ks = self._gather3("ks", k, is_hair)
            ka = self._gather3("ka", k, is_hair)
            shin = dr.gather(mi.Float, self.seg["n"], k, is_hair)
            psi = dr.gather(mi.Float, self.seg["psi"], k, is_hair)
            strand = dr.gather(mi.UInt32, self.seg["strand"], k, is_hair)
            local = dr.gather(mi.UInt32, self.seg["local"], k, is_hair)
            e = dr.normalize(mi.Vector3f(ray.o) - axis_p)
            Lh = mi.Color3f(ka)
            cp = dr.clip(dr.dot(t, e), -1.0, 1.0)
            sp = dr.safe_sqrt(1.0 - cp * cp)
            for light in self.lights:
                l, tmax, cone = self._light_dir(light, axis_p)
                test = is_hair & cone
                occ = self._occluded_from_hair(scene, axis_p, l, tmax, strand, local, test)
                lit = test & ~occ
                ct = dr.clip(dr.dot(t, l), -1.0, 1.0)
                st = dr.safe_sqrt(1.0 - ct * ct)
                c = -((ct * cp - st * sp) * dr.cos(psi) + (st * cp + ct * sp) * dr.sin(psi))
                spec = dr.select(c > 0, dr.power(dr.maximum(c, 1e-30), shin), 0.0)
                f = mi.Color3f(kd) * st + mi.Color3f(ks) * spec
                Lh += dr.select(lit, mi.Color3f(light["radiance"]) * f, 0.0)
            L = dr.select(is_hair, Lh, L)
        return mi.Spectrum(L), found, []

    def render(self, spp, seed=0, max_samples=1 << 22):
        """Premultiplied linear RGBA (H x W x 4, float32) over the scene's background, and the seconds taken.
        Renders in passes of at most max_samples samples (a wavefront holds all its samples' state), each a
        stratified sqrt(k) x sqrt(k) grid per pixel; the passes are averaged."""
        mi = self.mi
        px = self.width * self.height
        side = max(1, int(round(math.sqrt(spp))))
        chunk_side = side
        while chunk_side > 1 and px * chunk_side * chunk_side > max_samples:
            chunk_side -= 1
        # Split spp into passes of chunk_side^2 (the last pass may be smaller).
        plan, left = [], spp
        while left > 0:
            k = min(left, chunk_side * chunk_side)
            plan.append(k)
            left -= k
        t0 = time.time()
        acc = np.zeros((self.height, self.width, 4), np.float64)
        for i, k in enumerate(plan):
            img = mi.render(self.scene, integrator=self.integrator, spp=k, seed=seed * 7919 + i)
            acc += np.array(img, np.float64) * k
        acc /= spp
        secs = time.time() - t0
        a = acc[..., 3:4]
        bg = self.background
        acc[..., :3] += (1.0 - a) * bg[:3] * bg[3]
        acc[..., 3:4] = a + (1.0 - a) * bg[3]
        return acc.astype(np.float32), secs


# ----------------------------------------------------------------------------------------------------------
# Modes.

def render_mode(a):
    """--render EXPORT: Mitsuba at each of --spp, written to PREFIX_<spp>.npy with PREFIX.json (times)."""
    ref = MitsubaReference(a.render, hair_shadows=a.hair_shadows != "none")
    if a.warmup:
        ref.render(1, seed=99)  # the JIT compiles its kernels (cached on disk across runs)
    times = {}
    for n in (int(v) for v in str(a.spp).split(",")):
        rgba, secs = ref.render(n, seed=a.seed)
        path = f"{a.out_prefix}_{n}.npy"
        np.save(path + ".tmp.npy", rgba)
        os.replace(path + ".tmp.npy", path)
        times[str(n)] = secs
        print(f"mitsuba {n} spp: {secs:.2f} s", file=sys.stderr, flush=True)
    with open(a.out_prefix + ".json", "w") as f:
        json.dump({"seconds": times, "width": ref.width, "height": ref.height}, f)
    return 0


def compare_scene(name, scene, a, renderer, flip_metric, export_bin):
    """Renders one scene in both renderers; returns a result dict (and writes PNGs)."""
    work = os.path.join(a.out, name)
    os.makedirs(work, exist_ok=True)
    scene_json = os.path.join(work, "scene.json")
    with open(scene_json, "w") as f:
        json.dump(scene, f)
    export = export_scene(export_bin, scene_json, os.path.join(work, "scene.ffx"))
    spp, q = a.spp, max(1, a.spp // 4)
    st_e, eng = renderer.render(scene, ["--method", "raytrace", "--spp", str(spp)], f"{name}_engine", frames=1)
    st_q, eng_q = renderer.render(scene, ["--method", "raytrace", "--spp", str(q)], f"{name}_engine_q", frames=1)
    t0 = time.time()
    ref = MitsubaReference(export, work)
    load_s = time.time() - t0
    ref.render(1, seed=99)  # warm-up: JIT compilation
    m_rgba, m_s = ref.render(spp, seed=1)
    mq_rgba, mq_s = ref.render(q, seed=2)
    mts, mts_q = channels(m_rgba), channels(mq_rgba)
    e = errors(eng, mts, flip_metric)
    fe = errors(eng, eng_q, flip_metric)
    fm = errors(mts, mts_q, flip_metric)
    # Masks: where both see full coverage (thick regions) the colours can be compared on their own.
    both = (eng["A"] > 0.999) & (mts["A"] > 0.999)
    ce, cm = composite(eng)[0], composite(mts)[0]
    r = {"scene": name, "size": [ref.width, ref.height], "spp": spp,
         "strands": ref.header["counts"]["strands"], "segments": ref.header["counts"]["segments"],
         "triangles": ref.header["counts"]["triangles"],
         "flip": e["flip"], "rmse": e["rmse"], "alpha_rmse": e["alpha_rmse"],
         "mean_alpha_engine": float(eng["A"].mean()), "mean_alpha_mitsuba": float(mts["A"].mean()),
         "mean_rgb_engine": float(ce.mean()), "mean_rgb_mitsuba": float(cm.mean()),
         "covered_px": int(both.sum()),
         "rmse_covered": float(np.sqrt(np.mean((ce[both] - cm[both]) ** 2))) if both.any() else float("nan"),
         "mean_covered_engine": float(ce[both].mean()) if both.any() else float("nan"),
         "mean_covered_mitsuba": float(cm[both].mean()) if both.any() else float("nan"),
         "floor_engine_flip": fe["flip"], "floor_engine_rmse": fe["rmse"],
         "floor_mitsuba_flip": fm["flip"], "floor_mitsuba_rmse": fm["rmse"],
         "engine_s": st_e["gpu_ms"] / 1000, "mitsuba_s": m_s, "mitsuba_load_s": load_s}
    import matplotlib.image as mpimg
    for tag, img in (("engine", eng), ("mitsuba", mts)):
        mpimg.imsave(os.path.join(work, tag + ".png"), np.clip(srgb(img), 0, 1))
    diff = np.abs(ce - cm).mean(-1)
    mpimg.imsave(os.path.join(work, "diff.png"), np.clip(diff * 5, 0, 1), cmap="magma")
    return r


def print_table(rows):
    cols = [("scene", "{:<22s}"), ("flip", "{:7.4f}"), ("rmse", "{:7.4f}"), ("mean_alpha_engine", "{:7.4f}"),
            ("mean_alpha_mitsuba", "{:7.4f}"), ("mean_rgb_engine", "{:7.4f}"), ("mean_rgb_mitsuba", "{:7.4f}"),
            ("floor_engine_flip", "{:7.4f}"), ("floor_engine_rmse", "{:7.4f}"), ("floor_mitsuba_flip", "{:7.4f}"),
            ("floor_mitsuba_rmse", "{:7.4f}"), ("engine_s", "{:7.1f}"), ("mitsuba_s", "{:7.1f}")]
    heads = ["scene", "FLIP", "RMSE", "a eng", "a mts", "rgb eng", "rgb mts", "fl.e FLIP", "fl.e RMSE",
             "fl.m FLIP", "fl.m RMSE", "eng s", "mts s"]
    print("| " + " | ".join(heads) + " |")
    print("|" + "---|" * len(heads))
    for r in rows:
        print("| " + " | ".join(fmt.format(r[c]).strip() for c, fmt in cols) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="bench_out/mitsuba")
    ap.add_argument("--spp", default="64", help="samples per pixel (--render: a comma-separated list)")
    ap.add_argument("--scale", type=float, default=0.25, help="image size relative to 1280x720 (default 0.25)")
    ap.add_argument("--scene", help="comma-separated bench scenes (tools/benchlib/scenes.py bench_scenes; "
                                    "also sweep_* and spheres)")
    ap.add_argument("--all", action="store_true", help="every bench scene and sweep scene")
    ap.add_argument("--render", metavar="EXPORT", help="render a filiform-export file with Mitsuba only")
    ap.add_argument("--out-prefix", help="--render: output prefix (PREFIX_<spp>.npy, PREFIX.json)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--warmup", action="store_true", help="--render: a 1-spp render first (JIT compilation)")
    ap.add_argument("--hair-shadows", choices=["on", "none"], default="on",
                    help="--render: none lets strands occlude no shadow ray (compare with filiform-render "
                         "--hair-shadows none: the image's error without its hair shadows)")
    ap.add_argument("--own-flip", action="store_true", help="use tools/flip.py even if flip_evaluator is importable")
    a = ap.parse_args()
    if a.render:
        if not a.out_prefix:
            raise SystemExit("mitsuba_check: --render needs --out-prefix")
        return render_mode(a)
    a.spp = int(a.spp)
    os.makedirs(a.out, exist_ok=True)
    wanted = (a.scene or "curtain").split(",")
    scenes = bench_scenes(a.scale, os.path.join(a.out, "inputs"),
                             sweeps=a.all or any(n.startswith("sweep") for n in wanted), extra=True)
    names = [n for n, _ in scenes] if a.all else wanted
    lookup = dict(scenes)
    for n in names:
        if n not in lookup:
            raise SystemExit(f"mitsuba_check: unknown scene {n!r}; known: {', '.join(lookup)}")
    export_bin = os.path.join(a.build, "apps", "filiform-export")
    if not os.access(export_bin, os.X_OK):
        raise SystemExit(f"mitsuba_check: no {export_bin} (cmake --build {a.build} --target filiform-export)")
    renderer = Renderer(a.build, os.path.join(a.out, "work"), 1)
    flip_metric = FlipMetric(prefer_package=not a.own_flip)
    rows = []
    for n in names:
        r = compare_scene(n, lookup[n], a, renderer, flip_metric, export_bin)
        rows.append(r)
        print(json.dumps(r), file=sys.stderr, flush=True)
        with open(os.path.join(a.out, "mitsuba_check.json"), "w") as f:
            json.dump(rows, f, indent=1)
    print(f"engine raytrace vs Mitsuba, {a.spp} spp, noise floors = each renderer at {max(1, a.spp // 4)} spp "
          f"against itself at {a.spp}; FLIP by {flip_metric.name}")
    print_table(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
