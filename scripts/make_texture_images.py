#!/usr/bin/env python3
"""Writes the small synthetic texture images of the feature gallery (models/textures/*.png).

No image library needed: 8-bit sRGB PNGs written with zlib. The content is deterministic.
- aerial.png (128x128, meant at 0.5 m/pixel): a synthetic aerial photograph: fields of different albedo,
  two crossing roads, a river, and two pale roofs/yards, north up.
- facade.png (64x60): a facade with rows of windows, for the cylindrical building of the book's fig. 6.1.2.
"""
import math
import os
import struct
import zlib


def write_png(path, w, h, pixel):
    rows = bytearray()
    for y in range(h):
        rows.append(0)
        for x in range(w):
            rows.extend(pixel(x, y))
    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b"")
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(png)
    os.replace(tmp, path)


def hash01(i, j):
    h = (i * 73856093) ^ (j * 19349663) ^ 0x5bd1e995
    h = (h * 2654435761) & 0xFFFFFFFF
    return (h >> 8) / float(1 << 24)


def aerial(x, y):
    # Fields: 16x16-pixel parcels with a per-parcel colour (crops, bare soil, grass).
    palette = [(96, 120, 60), (140, 150, 80), (150, 125, 90), (80, 100, 55), (170, 160, 110), (110, 130, 70)]
    c = palette[int(hash01(x // 16, y // 16) * len(palette))]
    # Furrows: a faint stripe pattern inside a parcel.
    f = 0.92 if ((x + (y // 16) * 3) % 4 == 0) else 1.0
    c = tuple(int(v * f) for v in c)
    # River: a sine curve, 5 px wide, dark blue-green.
    if abs(y - (40 + 12 * math.sin(x / 14.0))) < 2.5:
        c = (40, 60, 70)
    # Roads: a north-south and an east-west asphalt road with pale verges.
    if abs(x - 70) < 3 or abs(y - 92) < 3:
        c = (85, 85, 90)
    elif abs(x - 70) < 4 or abs(y - 92) < 4:
        c = (190, 185, 170)
    # Two yards / roofs.
    if 80 <= x < 100 and 100 <= y < 116:
        c = (200, 195, 185)
    if 40 <= x < 58 and 70 <= y < 84:
        c = (175, 90, 70)
    return bytes(c)


def facade(x, y):
    wall = (200, 180, 150)
    # 8 columns and 6 rows of windows per image: windows 5x6 px inside 8x10 bays (64 px high: 6.4 bays).
    bx, by = x % 8, y % 10
    if 2 <= bx < 7 and 2 <= by < 8:
        return bytes((50, 70, 95) if (bx - 2 + by) % 7 else (90, 110, 140))
    if by == 9:
        return bytes((160, 140, 115))  # a floor band
    return bytes(wall)


if __name__ == "__main__":
    out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "models", "textures")
    os.makedirs(out, exist_ok=True)
    write_png(os.path.join(out, "aerial.png"), 128, 128, aerial)
    write_png(os.path.join(out, "facade.png"), 64, 60, facade)
