#!/usr/bin/env python3
"""Writes an animated groom as one .hair file per frame (Cem Yuksel's format; engine/scene/hair_file.h):
a patch of grass-like strands on the ground swaying in a gust of wind, so that a sequence scene
(scenes/wind.json: "file": "wind/groom.%04d.hair") and its tests have reproducible per-frame input.

    python3 tools/groom_sequence.py OUT_DIR [--frames A-B] [--count N] [--segments S] [--seed K]

Strand k is rooted on a jittered grid over [-size/2, size/2]^2 in XZ; it rises along +Y and bends in the wind's
direction (+X) by an angle that grows along the strand, with the gust travelling across the patch:
    bend(t, x) = amplitude * (0.6 + 0.4 sin(2 pi (t / period - x / wavelength)))
Only the standard library is used, so it runs wherever Python 3 does."""
import argparse
import math
import os
import random
import struct
import sys


def strands(frame, count, segments, seed, size=1.0, height=0.3, amplitude=0.9, period=24.0, wavelength=1.5):
    rng = random.Random(seed)  # the same roots and lengths every frame
    side = max(1, int(math.ceil(math.sqrt(count))))
    out = []
    for k in range(count):
        gx, gz = k % side, k // side
        x = ((gx + rng.random()) / side - 0.5) * size
        z = ((gz + rng.random()) / side - 0.5) * size
        length = height * (0.7 + 0.6 * rng.random())
        phase = rng.random() * 0.3
        bend = amplitude * (0.6 + 0.4 * math.sin(2.0 * math.pi * (frame / period - x / wavelength) + phase))
        pts, p, step = [], (x, 0.0, z), length / segments
        pts.append(p)
        for s in range(segments):
            a = bend * (s + 0.5) / segments  # from vertical, growing towards the tip
            p = (p[0] + step * math.sin(a), p[1] + step * math.cos(a), p[2])
            pts.append(p)
        out.append(pts)
    return out


def write_hair(path, hairs, segments):
    points = [c for h in hairs for p in h for c in p]
    header = struct.pack("<4sIIIIff3f", b"HAIR", len(hairs), len(points) // 3, 0b10, segments, 0.004, 0.0,
                         0.45, 0.6, 0.25)
    info = b"filiform tools/groom_sequence.py".ljust(88, b"\0")
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:  # whole or not at all
        f.write(header + info + struct.pack("<%df" % len(points), *points))
    os.replace(tmp, path)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir")
    ap.add_argument("--frames", default="1-24", help="A-B (default 1-24)")
    ap.add_argument("--count", type=int, default=400)
    ap.add_argument("--segments", type=int, default=8)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    try:
        first, last = (int(v) for v in a.frames.split("-"))
    except ValueError:
        sys.exit("groom_sequence.py: --frames: expected A-B, got %r" % a.frames)
    if not (0 <= first <= last) or a.count < 1 or not (1 <= a.segments <= 65535):
        sys.exit("groom_sequence.py: expected 0 <= A <= B, --count >= 1 and --segments in 1..65535")
    os.makedirs(a.out_dir, exist_ok=True)
    for frame in range(first, last + 1):
        write_hair(os.path.join(a.out_dir, "groom.%04d.hair" % frame), strands(frame, a.count, a.segments, a.seed),
                   a.segments)
    print("wrote %d frames of %d strands to %s/groom.%%04d.hair" % (last - first + 1, a.count, a.out_dir))


if __name__ == "__main__":
    main()
