#!/usr/bin/env python3
"""Writes the image fixtures of the reader tests (test/data/fixtures/).

Every fixture holds the same 7 x 5 picture of three phases, LABELS below (file
row 0 = the top row), encoded in one format. The encoders here are written from
the format specifications with the standard library only (zlib, struct), so
they are independent of the readers they test. Run from this folder:
    python3 make_fixtures.py
"""
import os
import struct
import zlib

LABELS = [
    [0, 0, 1, 1, 2, 2, 2],
    [0, 1, 1, 1, 2, 2, 0],
    [1, 1, 2, 2, 2, 0, 0],
    [2, 2, 2, 0, 0, 0, 1],
    [2, 0, 0, 0, 1, 1, 1],
]
W, H = 7, 5
GREY8 = [10, 128, 250]
GREY16 = [1000, 30000, 65000]
# Increasing as (R, G, B) tuples, so category k is label k.
RGB8 = [(0, 0, 255), (0, 255, 0), (255, 0, 0)]
RGB16 = [(0, 0, 65535), (0, 300, 0), (70, 0, 0)]
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures")


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png(name, colour_type, bit_depth, rows, plte=None, trns=None):
    raw = b"".join(b"\x00" + r for r in rows)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, bit_depth, colour_type, 0, 0, 0))
    if plte is not None:
        data += chunk(b"PLTE", plte)
    if trns is not None:
        data += chunk(b"tRNS", trns)
    data += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    write(name, data)


def write(name, data):
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)


def samples(table, fmt):
    return [b"".join(struct.pack(fmt, *(table[v] if isinstance(table[v], tuple) else (table[v],))) for v in row) for row in LABELS]


def tiff(name, spp, bits, photometric, rows_bytes, colormap=None):
    strip = b"".join(rows_bytes)
    entries = []
    extra = b""
    base = 8  # header
    # Layout: header, strip, extra arrays, IFD.
    strip_offset = base
    extra_offset = strip_offset + len(strip)

    def add_array(values, fmt):
        nonlocal extra
        offset = extra_offset + len(extra)
        extra += b"".join(struct.pack("<" + fmt, v) for v in values)
        if len(extra) % 2:
            extra += b"\x00"
        return offset

    SHORT, LONG = 3, 4
    entries.append((256, SHORT, 1, W))
    entries.append((257, SHORT, 1, H))
    if spp == 1:
        entries.append((258, SHORT, 1, bits))
    else:
        entries.append((258, SHORT, spp, add_array([bits] * spp, "H")))
    entries.append((259, SHORT, 1, 1))
    entries.append((262, SHORT, 1, photometric))
    entries.append((273, LONG, 1, strip_offset))
    entries.append((277, SHORT, 1, spp))
    entries.append((278, SHORT, 1, H))
    entries.append((279, LONG, 1, len(strip)))
    entries.append((284, SHORT, 1, 1))
    if colormap is not None:
        entries.append((320, SHORT, len(colormap), add_array(colormap, "H")))
    ifd_offset = extra_offset + len(extra)
    ifd = struct.pack("<H", len(entries))
    for tag, kind, count, value in sorted(entries):
        if kind == SHORT and count == 1:
            ifd += struct.pack("<HHIHH", tag, kind, count, value, 0)
        else:
            ifd += struct.pack("<HHII", tag, kind, count, value)
    ifd += struct.pack("<I", 0)
    write(name, b"II*\x00" + struct.pack("<I", ifd_offset) + strip + extra + ifd)


def main():
    os.makedirs(OUT, exist_ok=True)
    png("grey8.png", 0, 8, samples(GREY8, ">B"))
    png("grey16.png", 0, 16, samples(GREY16, ">H"))
    png("grey_alpha8.png", 4, 8, samples({0: (10, 255), 1: (128, 255), 2: (250, 255)}, ">BB"))
    png("rgb8.png", 2, 8, samples(RGB8, ">BBB"))
    png("rgb16.png", 2, 16, samples(RGB16, ">HHH"))
    png("rgba8.png", 6, 8, samples({k: RGB8[k] + (255,) for k in range(3)}, ">BBBB"))
    # Palette in reverse colour order: index 0 is the largest colour.
    plte = b"".join(struct.pack("BBB", *RGB8[k]) for k in (2, 1, 0))
    png("palette.png", 3, 8, samples({0: 2, 1: 1, 2: 0}, ">B"), plte=plte)
    png("palette_trns.png", 3, 8, samples({0: 2, 1: 1, 2: 0}, ">B"), plte=plte, trns=b"\xff\xff\xff")
    # 2-bit palette: four pixels a byte.
    def pack2(row):
        idx = [{0: 2, 1: 1, 2: 0}[v] for v in row] + [0] * 1
        return bytes((idx[k] << 6) | (idx[k + 1] << 4) | (idx[k + 2] << 2) | idx[k + 3] for k in range(0, 8, 4))
    png("palette2bit.png", 3, 2, [pack2(r) for r in LABELS], plte=plte)
    # Netpbm
    grey_text = "\n".join(" ".join(str(GREY8[v]) for v in row) for row in LABELS)
    write("plain.pgm", ("P2\n# a comment\n%d %d\n255\n%s\n" % (W, H, grey_text)).encode())
    write("binary8.pgm", b"P5\n%d %d\n255\n" % (W, H) + b"".join(samples(GREY8, ">B")))
    write("binary16.pgm", b"P5 %d %d 65535\n" % (W, H) + b"".join(samples(GREY16, ">H")))
    rgb_text = "\n".join(" ".join("%d %d %d" % RGB8[v] for v in row) for row in LABELS)
    write("plain.ppm", ("P3\n%d %d\n255\n%s\n" % (W, H, rgb_text)).encode())
    write("binary8.ppm", b"P6\n%d %d\n255\n" % (W, H) + b"".join(samples(RGB8, ">BBB")))
    write("binary16.ppm", b"P6\n%d %d\n65535\n" % (W, H) + b"".join(samples(RGB16, ">HHH")))
    # TIFF (uncompressed, one strip)
    tiff("grey8.tif", 1, 8, 1, samples(GREY8, "<B"))
    tiff("grey16.tif", 1, 16, 1, samples(GREY16, "<H"))
    tiff("rgb8.tif", 3, 8, 2, samples(RGB8, "<BBB"))
    tiff("rgb16.tif", 3, 16, 2, samples(RGB16, "<HHH"))
    cmap = [0] * (3 * 256)
    for k, (r, g, b) in enumerate(RGB8[::-1]):  # palette index 0 = largest colour
        cmap[k], cmap[256 + k], cmap[512 + k] = r * 257, g * 257, b * 257
    tiff("palette.tif", 1, 8, 3, samples({0: 2, 1: 1, 2: 0}, "<B"), colormap=cmap)
    # Labels whose values are not 0..k-1: 0, 1 and 300 (16-bit).
    write("labels16.pgm", b"P5\n%d %d\n65535\n" % (W, H) + b"".join(samples({0: 0, 1: 1, 2: 300}, ">H")))
    # Two bitmaps: label 0 -> black (PBM bit 1), others -> white.
    bits_text = "\n".join(" ".join("1" if v == 0 else "0" for v in row) for row in LABELS)
    write("plain.pbm", ("P1\n%d %d\n%s\n" % (W, H, bits_text)).encode())
    packed = b""
    for row in LABELS:
        byte = 0
        for k, v in enumerate(row):
            if v == 0:
                byte |= 0x80 >> k
        packed += bytes([byte])
    write("binary.pbm", b"P4\n%d %d\n" % (W, H) + packed)


if __name__ == "__main__":
    main()
