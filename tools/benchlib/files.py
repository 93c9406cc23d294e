"""The files the benches read and write: the renderer's EXR output and result CSVs."""
import csv
import os
import struct
import zlib

import numpy as np


def read_exr(path):
    """Returns a dict channel name -> H x W float32 array for the scanline EXRs filiform writes (NONE, ZIPS or
    ZIP compression, FLOAT or HALF channels). numpy and zlib only: the system Python has no OpenEXR module."""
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
        # A block that would not shrink is stored raw, whatever the header's compression.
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


def channels(rgba):
    """An H x W x 4 RGBA array (Mitsuba's renders, as mitsuba_check.py saves them) as read_exr's channel dict."""
    return {c: rgba[..., i] for i, c in enumerate("RGBA")}


def write_csv(path, rows, columns):
    """rows (dicts) as a CSV with the given columns, keys beyond them ignored; written to a temporary file and
    renamed, so that an interrupted bench never leaves half a table."""
    tmp = path + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)
