#!/usr/bin/env python3
"""Writes the fuzz seed corpora (tests/fuzz/corpus/<target>/) and the regression files
(tests/fuzz/regressions/<target>/) from scratch: small valid inputs of every kind the readers accept, and the
hostile inputs that once crashed or hung the renderer, each of which must now give a clean error.

    python3 tests/fuzz/make_seeds.py        (rewrites both folders; the output is deterministic)

File names the fuzz targets provide next to their input (tests/fuzz/fuzz_*.cpp):
  fuzz_gltf:  b.bin (48 bytes: a float3 triangle, then uint32 indices 0 1 2), t.gltf, folder d/
  fuzz_scene: a.hair, b.tfx, c.gltf + c.bin, d.glb
Files are written over, never removed: reproducers found by fuzzing are added to regressions/ by hand (their
commit says what they found) and stay when this script runs again.
"""
import base64
import json
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
written = {}  # path -> bytes


def put(kind, target, name, data):
    if isinstance(data, str):
        data = data.encode()
    written[os.path.join(HERE, kind, target, name)] = data


# ---- .hair ------------------------------------------------------------------------------------------------

SEG, PTS, THK, TRN, COL = 1, 2, 4, 8, 16


def hair(strand_points, flags=SEG | PTS, default_segments=0, thickness=0.01, transparency=0.0,
         color=(0.5, 0.4, 0.3), info=b"", points=None, hair_count=None, point_count=None, extra=None):
    """A .hair file; strand_points lists each hair's point count, the points are made up unless given."""
    n_pts = sum(strand_points)
    if points is None:
        points = []
        for s, n in enumerate(strand_points):
            points += [(float(s), 0.1 * k, 0.01 * k * k) for k in range(n)]
    h = b"HAIR" + struct.pack("<IIII", len(strand_points) if hair_count is None else hair_count,
                              n_pts if point_count is None else point_count, flags, default_segments)
    h += struct.pack("<ff3f", thickness, transparency, *color)
    h += info.ljust(88, b"\0")[:88]
    if flags & SEG:
        h += b"".join(struct.pack("<H", n - 1) for n in strand_points)
    h += b"".join(struct.pack("<3f", *p) for p in points)
    if flags & THK:
        h += b"".join(struct.pack("<f", 0.001 * (i + 1)) for i in range(n_pts))
    if flags & TRN:
        h += b"".join(struct.pack("<f", (i % 5) / 4.0) for i in range(n_pts))
    if flags & COL:
        h += b"".join(struct.pack("<3f", 0.1, 0.2 + 0.01 * i, 0.3) for i in range(n_pts))
    if extra is not None:
        h += extra
    return h


def hair_seeds():
    put("corpus", "hair", "segments_thickness.hair", hair([2, 3], SEG | PTS | THK))
    put("corpus", "hair", "default_segments.hair", hair([4, 4, 4], PTS, default_segments=3))
    put("corpus", "hair", "all_arrays.hair", hair([3, 1, 5], SEG | PTS | THK | TRN | COL, info=b"all arrays"))
    put("corpus", "hair", "transparency_color.hair", hair([2, 2], SEG | PTS | TRN | COL))
    put("corpus", "hair", "no_hairs.hair", hair([], SEG | PTS))
    put("corpus", "hair", "single_points.hair", hair([1, 1], PTS, default_segments=0))
    put("corpus", "hair", "info_full.hair", hair([2], SEG | PTS, info=b"x" * 88))
    put("corpus", "hair", "long_strand.hair", hair([40], SEG | PTS | COL))

    base = hair([2, 3], SEG | PTS | THK)
    put("regressions", "hair", "truncated.hair", base[:len(base) - 7])
    put("regressions", "hair", "header_only_truncated.hair", base[:100])
    # Counts that do not match the file size: far more points than the body holds, huge counts, trailing bytes.
    put("regressions", "hair", "counts_mismatch_points.hair", hair([2, 3], SEG | PTS, point_count=1000))
    put("regressions", "hair", "counts_mismatch_huge.hair",
        hair([2, 3], PTS, default_segments=0xFFFFFFFE, hair_count=0xFFFFFFFF, point_count=0xFFFFFFFF))
    put("regressions", "hair", "counts_mismatch_segments.hair", hair([2, 3], SEG | PTS, hair_count=0x7FFFFFFF))
    put("regressions", "hair", "counts_mismatch_trailing.hair", hair([2, 3], SEG | PTS, extra=b"\0" * 12))
    nan = struct.unpack("<f", struct.pack("<I", 0x7FC00000))[0]
    put("regressions", "hair", "nan_points.hair",
        hair([2, 2], SEG | PTS, points=[(0, 0, 0), (0, nan, 0), (1, 0, 0), (1, 1, 0)]))
    put("regressions", "hair", "inf_points.hair",
        hair([2], SEG | PTS, points=[(0, 0, 0), (float("inf"), 0, 0)]))
    put("regressions", "hair", "nan_default_thickness.hair", hair([2], SEG | PTS, thickness=nan))


# ---- .tfx -------------------------------------------------------------------------------------------------

def tfx4(strands, per_strand, thickness=True, uvs=False, positions_at=160, override=None, body_extra=b""):
    vertices = strands * per_strand
    body = b"".join(struct.pack("<4f", float(s), 0.1 * k, 0.0, 1.0 if k == 0 else 0.0)
                    for s in range(strands) for k in range(per_strand))
    at = positions_at + len(body)
    off_thick = off_suv = off_vuv = 0
    if thickness:
        off_thick = at
        body += b"".join(struct.pack("<f", 0.01 * (s + 1)) for s in range(strands))
        at += 4 * strands
    if uvs:
        off_suv = at
        body += b"".join(struct.pack("<2f", s / max(strands, 1), 0.5) for s in range(strands))
        at += 8 * strands
        off_vuv = at
        body += b"".join(struct.pack("<2f", 0.0, k / per_strand) for s in range(strands) for k in range(per_strand))
        at += 8 * vertices
    fields = {"version": 4.0, "strands": strands, "per_strand": per_strand, "positions": positions_at,
              "suv": off_suv, "vuv": off_vuv, "thickness": off_thick, "color": 0}
    fields.update(override or {})
    h = struct.pack("<fIIIIIII", fields["version"], fields["strands"], fields["per_strand"], fields["positions"],
                    fields["suv"], fields["vuv"], fields["thickness"], fields["color"])
    h = h.ljust(160, b"\0")
    pad = b"\0" * (positions_at - 160) if positions_at > 160 else b""
    return h + pad + body + body_extra


def tfx3(strands, per_strand, override_strands=None, positions_at=296):
    h = bytearray(296)
    struct.pack_into("<fII", h, 0, 3.0, strands if override_strands is None else override_strands, per_strand)
    struct.pack_into("<I", h, 144, positions_at)
    body = b"".join(struct.pack("<3f", float(s), 0.2 * k, 0.0) for s in range(strands) for k in range(per_strand))
    return bytes(h) + body


def tfx_seeds():
    put("corpus", "tfx", "v4_thickness.tfx", tfx4(2, 2))
    put("corpus", "tfx", "v4_plain.tfx", tfx4(3, 4, thickness=False))
    put("corpus", "tfx", "v4_uvs.tfx", tfx4(2, 3, uvs=True))
    put("corpus", "tfx", "v4_gap.tfx", tfx4(2, 2, positions_at=192))
    put("corpus", "tfx", "v4_1.tfx", tfx4(1, 8, override={"version": 4.1}))
    put("corpus", "tfx", "v3.tfx", tfx3(2, 4))
    put("corpus", "tfx", "v3_5.tfx", tfx3(5, 2))

    put("regressions", "tfx", "strands_past_file.tfx", tfx4(2, 2, override={"strands": 1000000}))
    put("regressions", "tfx", "strands_huge.tfx", tfx4(2, 2, override={"strands": 0xFFFFFFFF, "per_strand": 0xFFFFFFFF}))
    put("regressions", "tfx", "strands_past_file_v3.tfx", tfx3(2, 4, override_strands=1 << 30))
    put("regressions", "tfx", "offset_into_header.tfx", tfx4(2, 2, override={"positions": 16}))
    put("regressions", "tfx", "offset_into_header_v3.tfx", tfx3(2, 4, positions_at=8))
    put("regressions", "tfx", "thickness_offset_into_header.tfx", tfx4(2, 2, override={"thickness": 4}))
    put("regressions", "tfx", "uv_offset_into_header.tfx", tfx4(2, 2, override={"suv": 100}))
    put("regressions", "tfx", "offset_past_end.tfx", tfx4(2, 2, override={"positions": 0xFFFFFFF0}))
    put("regressions", "tfx", "truncated_header.tfx", tfx4(2, 2)[:100])


# ---- glTF -------------------------------------------------------------------------------------------------

TRIANGLE = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
TRIANGLE_BIN = TRIANGLE + struct.pack("<3I", 0, 1, 2)  # = the fuzz targets' b.bin / c.bin, 48 bytes


def triangle_gltf(uri="b.bin", accessor=None, nodes=None, scenes=True, view_length=36, extra=None,
                  mesh_extra=None):
    acc0 = accessor or {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}
    doc = {"asset": {"version": "2.0"}}
    if extra:
        doc.update(extra)
    if scenes:
        doc["scene"] = 0
        doc["scenes"] = [{"nodes": [0]}]
    doc["nodes"] = nodes or [{"mesh": 0}]
    mesh = {"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}
    if mesh_extra:
        mesh.update(mesh_extra)
    doc["meshes"] = [mesh]
    doc["accessors"] = [acc0, {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}]
    doc["bufferViews"] = [{"buffer": 0, "byteLength": view_length},
                          {"buffer": 0, "byteOffset": 36, "byteLength": 12}]
    doc["buffers"] = [{"uri": uri, "byteLength": 48}]
    return json.dumps(doc, separators=(",", ":"))


def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()


def glb(doc_json, bin_chunk=None):
    j = doc_json.encode()
    j += b" " * (-len(j) % 4)
    out = struct.pack("<I", len(j)) + b"JSON" + j
    if bin_chunk is not None:
        b = bin_chunk + b"\0" * (-len(bin_chunk) % 4)
        out += struct.pack("<I", len(b)) + b"BIN\0" + b
    return b"glTF" + struct.pack("<II", 2, 12 + len(out)) + out


def gltf_seeds():
    put("corpus", "gltf", "triangle.gltf", triangle_gltf())
    put("corpus", "gltf", "triangle_noscene.gltf", triangle_gltf(scenes=False))
    put("corpus", "gltf", "triangle_embedded.gltf", triangle_gltf(uri=data_uri(TRIANGLE_BIN)))
    put("corpus", "gltf", "transforms.gltf", triangle_gltf(nodes=[
        {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 3, 1], "children": [1]},
        {"translation": [5, 0, 0], "rotation": [0, 0.7071068, 0, 0.7071068], "scale": [2, -2, 2], "mesh": 0}]))
    put("corpus", "gltf", "no_nodes.gltf", json.dumps({
        "asset": {"version": "2.0"},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "buffers": [{"uri": "b.bin", "byteLength": 48}]}))

    # Interleaved position + normal, strip and fan indices, lines and points, a material: an embedded buffer.
    vtx = struct.pack("<24f", 0, 0, 0, 0, 0, 2, 1, 0, 0, 0, 0, 2, 0, 1, 0, 0, 0, 2, 1, 1, 0, 0, 0, 2)
    quad = vtx + bytes([0, 1, 2, 3]) + bytes([0, 1, 3, 2])
    put("corpus", "gltf", "strip_fan_lines.gltf", json.dumps({
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.25, 0.5, 0.75, 1]}}],
        "meshes": [{"name": "quad", "primitives": [
            {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 2, "mode": 5, "material": 0},
            {"attributes": {"POSITION": 0, "NORMAL": 1}, "indices": 3, "mode": 6},
            {"attributes": {"POSITION": 0}, "indices": 2, "mode": 1},
            {"attributes": {"POSITION": 0}, "mode": 0}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 0, "byteOffset": 12, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5121, "count": 4, "type": "SCALAR"},
            {"bufferView": 1, "byteOffset": 4, "componentType": 5121, "count": 4, "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteLength": 96, "byteStride": 24},
                        {"buffer": 0, "byteOffset": 96, "byteLength": 8}],
        "buffers": [{"uri": data_uri(quad), "byteLength": 104}]}))

    # Sparse positions on an accessor without a buffer view; normalized short normals.
    sparse = struct.pack("<2H", 1, 2) + struct.pack("<6f", 1, 0, 0, 0, 1, 0)
    put("corpus", "gltf", "sparse.gltf", json.dumps({
        "asset": {"version": "2.0"}, "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1}}]}],
        "accessors": [
            {"componentType": 5126, "count": 3, "type": "VEC3",
             "sparse": {"count": 2, "indices": {"bufferView": 0, "componentType": 5123}, "values": {"bufferView": 1}}},
            {"bufferView": 2, "componentType": 5122, "normalized": True, "count": 3, "type": "VEC3"}],
        "bufferViews": [{"buffer": 0, "byteLength": 4}, {"buffer": 0, "byteOffset": 4, "byteLength": 24},
                        {"buffer": 0, "byteOffset": 28, "byteLength": 18}],
        "buffers": [{"uri": data_uri(sparse + struct.pack("<9h", 0, 0, 32767, 0, 0, 32767, 0, 0, -32768)),
                     "byteLength": 46}]}))

    doc = json.loads(triangle_gltf())
    del doc["buffers"][0]["uri"]
    put("corpus", "gltf", "triangle.glb", glb(json.dumps(doc, separators=(",", ":")), TRIANGLE_BIN))
    put("corpus", "gltf", "triangle_external.glb", glb(triangle_gltf()))

    # Hostile input. The accessor counts sit on a 48-byte buffer view (b.bin is 48 bytes).
    for exp in (20, 26, 28):  # 2^20: within the element limit, far past the view
        put("regressions", "gltf", f"accessor_count_2p{exp}.gltf", triangle_gltf(
            view_length=48, accessor={"bufferView": 0, "componentType": 5126, "count": 1 << exp, "type": "VEC3"}))
    put("regressions", "gltf", "accessor_no_view_count_2p28.gltf", triangle_gltf(
        accessor={"componentType": 5126, "count": 1 << 28, "type": "VEC3"}))
    put("regressions", "gltf", "accessor_no_view_count_2p24.gltf", triangle_gltf(
        accessor={"componentType": 5126, "count": 1 << 24, "type": "VEC3"}))
    for name, uri in (("dot", "."), ("slash", "/"), ("nul", "%00.bin"), ("folder", "d"), ("folder_slash", "d/"),
                      ("dotdot", "..")):
        put("regressions", "gltf", f"buffer_uri_{name}.gltf", triangle_gltf(uri=uri))
    deep = "[" * 100000 + "]" * 100000
    top = triangle_gltf()
    put("regressions", "gltf", "extras_deep_top.gltf", top[:1] + '"extras":{"a":' + deep + "}," + top[1:])
    mesh = triangle_gltf()
    at = mesh.index('"meshes":[{') + len('"meshes":[{')
    put("regressions", "gltf", "extras_deep_mesh.gltf", mesh[:at] + '"extras":' + deep + "," + mesh[at:])
    put("regressions", "gltf", "extras_deep.glb", glb('{"asset":{"version":"2.0"},"extras":' + deep + "}"))
    put("regressions", "gltf", "truncated.glb", b"glTF\x02\x00\x00\x00\xff\x00\x00\x00")
    put("regressions", "gltf", "base64_garbage_uri.gltf",
        triangle_gltf(uri="data:application/octet-stream;base64," + "A" * 3000 + "\n\x1b[2J"))


# ---- scenes -----------------------------------------------------------------------------------------------

def scene_seeds():
    full = {
        "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 1, 0], "fov_y": 50, "width": 320, "height": 200},
        "background": [0.1, 0.2, 0.3, 0.5],
        "ambient": [0.01, 0.02, 0.03],
        "lights": [
            {"type": "directional", "direction": [0, -2, 0], "color": [1, 0.5, 0.25], "intensity": 2},
            {"type": "spot", "position": [1, 4, 1], "direction": [0, 0, -3], "cone_deg": 20, "color": [1, 1, 1],
             "intensity": 5}],
        "meshes": [
            {"file": "c.gltf", "color": [0.7, 0.5, 0.4], "scale": 2.0, "translate": [0, 1, 0]},
            {"shape": "plane", "size": [3, 4], "color": [0.5, 0.5, 0.5], "translate": [0, -0.1, 0]},
            {"shape": "sphere", "radius": 0.25, "subdivisions": 8, "scale": 1.5},
            {"file": "d.glb"}],
        "hair": [
            {"file": "a.hair", "thickness": 0.001, "diffuse": [0.3, 0.2, 0.1], "specular": [0.4, 0.4, 0.4],
             "shininess": 80, "shift_deg": -5, "ambient": [0.02, 0.02, 0.02], "transparency": 0.25, "scale": 0.01,
             "translate": [0, 1.5, 0]},
            {"file": "b.tfx", "scale": 2},
            {"generator": "scalp", "seed": 7, "count": 50, "segments": 6, "length": 0.4, "curl": 0.02,
             "curl_period": 0.05, "wave": 0.01, "fall": 0.8, "sphere": {"center": [0, 1.4, 0], "radius": 0.28},
             "coverage_deg": 95, "mesh": 2, "diffuse": [0.1, 0.1, 0.1]},
            {"generator": "fur", "mesh": 0, "count": 30, "segments": 3, "length": 0.02, "bend": 0.5, "seed": 3},
            {"generator": "grass", "count": 40, "segments": 5, "size": [2, 3], "center": [0, 0, 1], "height": 0.3,
             "height_jitter": 0.2, "bend": 0.6}]}
    put("corpus", "scene", "full.json", json.dumps(full, indent=1))
    put("corpus", "scene", "empty.json", "{}")
    put("corpus", "scene", "defaults.json",
        '{"lights": [{}], "meshes": [{"shape": "sphere"}], "hair": [{"generator": "grass", "count": 100}]}')
    put("corpus", "scene", "scalp_sphere.json",
        '{"hair": [{"generator": "scalp", "count": 20, "segments": 4, "sphere": {"center": [0, 0, 0], "radius": 1}}]}')
    put("corpus", "scene", "fur_glb.json",
        '{"meshes": [{"file": "d.glb", "scale": 3}], "hair": [{"generator": "fur", "count": 25, "segments": 2}]}')
    put("corpus", "scene", "files.json",
        '{"meshes": [{"file": "c.gltf"}], "hair": [{"file": "a.hair"}, {"file": "b.tfx", "translate": [1, 2, 3]}]}')
    put("corpus", "scene", "animated.json", json.dumps({
        "camera": {"eye": [0, 1, 3], "target": [0, 1, 0],
                   "keys": [{"frame": 1, "eye": [1, 1, 3]}, {"frame": 12, "fov_y": 30, "up": [0, 1, 0.1]}]},
        "lights": [{"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0],
                    "keys": [{"frame": 0, "intensity": 2, "color": [1, 0.5, 0.5]}, {"frame": 9, "position": [1, 3, 0]}]}],
        "hair": [{"file": "a.hair"}, {"file": "b.%04d.tfx"}]}, indent=1))
    put("corpus", "scene", "turntable.json",
        '{"camera": {"turntable": {"frames": 24, "axis": [0, 1, 0], "center": [0, 1, 0], "first_frame": 3}},'
        ' "meshes": [{"file": "c.%d.gltf"}], "hair": [{"generator": "grass", "count": 10}]}')
    put("corpus", "scene", "unknown_keys.json",
        '{"comment": "x", "lights": [{"type": "directional", "cone_deg": 10, "note": 1}],'
        ' "hair": [{"generator": "grass", "count": 5, "scale": 2}]}')
    # The project's own scenes, their file references pointed at the fuzz target's files and counts made small.
    repo = os.path.dirname(os.path.dirname(HERE))
    scenes = os.path.join(repo, "scenes")
    for name in sorted(os.listdir(scenes)) if os.path.isdir(scenes) else []:
        if not name.endswith(".json"):
            continue
        with open(os.path.join(scenes, name)) as f:
            doc = json.load(f)
        for m in doc.get("meshes", []):
            if "file" in m:
                m["file"] = "d.glb"
        for h in doc.get("hair", []):
            if "file" in h:
                h["file"] = "b.tfx"
            if "count" in h:
                h["count"] = min(h["count"], 200)
        put("corpus", "scene", "project_" + name, json.dumps(doc, indent=1))

    put("regressions", "scene", "grass_10M_x400.json",
        '{"hair": [{"generator": "grass", "count": 10000000, "segments": 400}]}')
    put("regressions", "scene", "generators_total.json",
        '{"hair": [' + ",".join(['{"generator": "grass", "count": 10000000, "segments": 2}'] * 3) + "]}")
    put("regressions", "scene", "nested_100k_arrays.json", "[" * 100000 + "]" * 100000)
    put("regressions", "scene", "nested_100k_in_object.json", '{"lights": ' + "[" * 100000 + "]" * 100000 + "}")
    put("regressions", "scene", "light_type_newline_ansi.json",
        '{"lights": [{"type": "spot\\n\\u001b[31mred\\u001b[0m"}]}')
    put("regressions", "scene", "light_type_raw_control.json", '{"lights": [{"type": "spot\n\x1b[31mred"}]}')
    put("regressions", "scene", "string_10k.json", '{"lights": [{"type": "' + "x" * 10000 + '"}]}')
    put("regressions", "scene", "string_10k_file.json", '{"hair": [{"file": "' + "y" * 10000 + '.obj"}]}')
    put("regressions", "scene", "key_10k.json", '{"' + "k\\u001b" * 5000 + '": 1, "camera": 3}')
    put("regressions", "scene", "number_400_digits.json", '{"camera": {"fov_y": ' + "9" * 400 + "}}")
    put("regressions", "scene", "number_400_digits_fraction.json",
        '{"camera": {"fov_y": 0.' + "0" * 398 + "1}}")


# ---- filiform-render's command line: arguments separated by NUL ------------------------------------------

def args(*a):
    return "\0".join(a)


def options_seeds():
    put("corpus", "options", "scene_output.args", args("scene.json", "-o", "out.exr", "--width", "640", "--height", "360"))
    put("corpus", "options", "methods.args", args("--method", "raytrace", "--spp", "16", "--surfaces", "bvh", "-q"))
    put("corpus", "options", "visibility.args", args("--visibility", "mask", "--max-per-pixel", "8",
                                                     "--fragment-budget", "64", "--frames", "4", "--stats", "s.json"))
    put("corpus", "options", "shadows.args", args("--hair-shadows", "dom", "--dom-layers", "6", "--dom-res", "512",
                                                  "--dom-spacing", "0.002", "--dom-growth", "1.5", "--dom-pcf", "3",
                                                  "--shadow-res", "1024", "--pcf", "5", "--shadow-cache", "off"))
    put("corpus", "options", "lod.args", args("--lod", "on", "--lod-px", "0.5", "--no-hair", "--validation",
                                              "--surface-spp", "2"))
    put("corpus", "options", "help.args", args("--help"))
    put("corpus", "options", "sequence.args", args("shot.json", "--frame-range", "1-24:2", "--skip-existing",
                                                   "--slurm-array", "-o", "out.%04d.exr"))
    put("corpus", "options", "deep.args", args("--frame-range", "7", "--deep", "-o", "deep.exr"))
    put("corpus", "options", "aovs.args", args("--aovs", "-o", "layers.exr", "--max-per-pixel", "4"))
    put("corpus", "options", "surface_aa.args", args("--surface-spp", "3", "--surface-aa", "edges", "--surface-aa", "all"))
    # Each must be refused with one clean line.
    put("regressions", "options", "unknown_ansi.args", args("--\x1b[2Jgone\nnext"))
    put("regressions", "options", "value_missing.args", args("--width"))
    put("regressions", "options", "width_zero.args", args("--width", "0"))
    put("regressions", "options", "width_negative.args", args("--width", "-1"))
    put("regressions", "options", "width_2_32.args", args("--width", "4294967296"))
    put("regressions", "options", "lod_px_nan.args", args("--lod-px", "nan"))
    put("regressions", "options", "dom_growth_inf.args", args("--dom-growth", "inf"))
    put("regressions", "options", "method_10k.args", args("--method", "x" * 10000))
    put("regressions", "options", "two_scenes.args", args("a.json", "b.json"))
    put("regressions", "options", "budget_zero.args", args("--fragment-budget", "0"))
    # Found by fuzz_options: an empty -o (or --stats) was taken as a file name ("" or, for --stats, none at all).
    put("regressions", "options", "output_empty.args", args("%tscene.json", "-o", "i.json", "-o", ""))
    put("regressions", "options", "stats_empty.args", args("--stats", ""))


def main():
    hair_seeds()
    tfx_seeds()
    gltf_seeds()
    scene_seeds()
    options_seeds()
    for kind in ("corpus", "regressions"):
        for target in ("hair", "tfx", "scene", "gltf", "options"):
            os.makedirs(os.path.join(HERE, kind, target), exist_ok=True)
    for path, data in sorted(written.items()):
        with open(path, "wb") as f:
            f.write(data)
    total = sum(len(d) for d in written.values())
    print(f"make_seeds.py: {len(written)} files, {total} bytes", file=sys.stderr)


if __name__ == "__main__":
    main()
