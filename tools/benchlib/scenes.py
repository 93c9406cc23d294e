"""Scene builders: the scene dicts the benches hand to filiform-render (and filiform-export).

The head of bench.py and bench_scaling.py (`head`: sizes in pixels, opaque background), and the scenes of
bench_methods.py, bench_dom.py, bench_lod.py and mitsuba_check.py (`*_scene(scale)`: 1280x720 times scale).
Those are rendered over a transparent background, so that alpha can be measured; the colour metrics
composite the premultiplied result over BACKGROUND (metrics.composite).
"""
import json
import math
import os
import struct
import sys

import numpy as np

FULL_W, FULL_H = 1280, 720
BACKGROUND = [0.55, 0.62, 0.7]


# ----------------------------------------------------------------------------------------------------------
# bench.py's scenes (pixel sizes).

def head(strands, segments, width=1280, height=720, background_alpha=1):
    """The dense-head scene: strands x segments on a head, spot + fill."""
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
    """A ~100K-triangle sphere over a plane, directional + spot light, no hair (1280x720)."""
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


# ----------------------------------------------------------------------------------------------------------
# The accuracy benches' scenes (scaled, transparent background).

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
    """The dense head of bench.py (50K strands x 32 segments, spot + directional light), over a
    transparent background."""
    return head(count, segments, round(FULL_W * scale), round(FULL_H * scale), background_alpha=0)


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


def spheres_scene(scale):
    """A mesh-only check of the two references (mitsuba_check.py --scene spheres): spheres on a plane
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


# ----------------------------------------------------------------------------------------------------------
# The curtain: wavy strands under one directional light, no ambient, no meshes, so that Mitsuba 3
# (mitsuba_check.py) renders exactly the same lighting. Its strands are a .hair file written here.

CURTAIN_KD, CURTAIN_KS, CURTAIN_SHININESS = [0.45, 0.3, 0.12], [0.3, 0.27, 0.22], 40.0
CURTAIN_LIGHT_DIR, CURTAIN_LIGHT_L = [-0.4, -0.5, -0.75], [1.6, 1.55, 1.45]
CURTAIN_THICKNESS = 0.004


def curtain_strands(n=400, points=24, seed=2):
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
    header = b"HAIR" + struct.pack("<IIIIff", n, n * p, flags, p - 1, CURTAIN_THICKNESS, 0.0)
    header += struct.pack("<3f", *CURTAIN_KD) + b"\0" * 88
    assert len(header) == 128
    with open(path, "wb") as f:
        f.write(header)
        f.write(strands.astype("<f4").tobytes())


def curtain_engine_scene(hair_path, width, height):
    """The curtain's scene around a .hair file, over a black transparent background."""
    return {
        "camera": {"eye": [0, 1.25, 1.6], "target": [0, 1.2, 0], "fov_y": 35, "width": width, "height": height},
        "background": [0, 0, 0, 0], "ambient": [0, 0, 0],
        "lights": [{"type": "directional", "direction": CURTAIN_LIGHT_DIR, "color": CURTAIN_LIGHT_L,
                    "intensity": 1.0}],
        "hair": [{"file": hair_path, "thickness": CURTAIN_THICKNESS, "diffuse": CURTAIN_KD, "specular": CURTAIN_KS,
                  "shininess": CURTAIN_SHININESS, "shift_deg": 0, "ambient": [0, 0, 0]}],
    }


def curtain_scene(scale, folder):
    """The curtain as a bench scene: its .hair written into folder, over BACKGROUND (transparent)."""
    os.makedirs(folder, exist_ok=True)
    hair = os.path.abspath(os.path.join(folder, "curtain.hair"))
    write_hair(hair, curtain_strands())
    s = curtain_engine_scene(hair, round(FULL_W * scale), round(FULL_H * scale))
    s["background"] = BACKGROUND + [0]
    return s


# ----------------------------------------------------------------------------------------------------------
# The stability sweeps' scenes.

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


# ----------------------------------------------------------------------------------------------------------
# Scene sets.

def data_dir_default():
    """The shared data folder (Fox.glb): FF_DATA_DIR, else shared/data beside the repository."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return os.environ.get("FF_DATA_DIR", os.path.join(root, "..", "shared", "data"))


def bench_scenes(scale, folder, sweeps=False, extra=False, data_dir=None, log=True):
    """The bench's scenes as [(name, scene dict)]: wisps, head, grass, fox (when Fox.glb exists), curtain
    (its .hair under folder/curtain); with sweeps, every sweep point (sweep_<sweep>_<value>, sweep_base) at
    the same scale; with extra, the mesh-only check scene (spheres) and the curtain half transparent."""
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
