#!/usr/bin/env python3
"""Writes a .glb holding one bumpy grid of about TRIANGLES triangles (default 1,000,000), for
measuring memory and time on large models (BENCHMARKS.md "Memory").

usage: make_grid_model.py OUT.glb [TRIANGLES]
"""
import array
import json
import math
import struct
import sys


def main():
    out = sys.argv[1]
    triangles = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    side = max(1, int(math.sqrt(triangles / 2)))  # cells a side; two triangles a cell
    n = side + 1
    positions = array.array("f")
    for j in range(n):
        for i in range(n):
            x, z = 20.0 * i / side - 10.0, 20.0 * j / side - 10.0
            positions.extend((x, 1.0 + 0.5 * math.sin(x) * math.cos(z), z))
    indices = array.array("I")
    for j in range(side):
        for i in range(side):
            a = j * n + i
            indices.extend((a, a + n, a + 1, a + 1, a + n, a + n + 1))
    pos_bytes, idx_bytes = positions.tobytes(), indices.tobytes()
    data = pos_bytes + idx_bytes
    doc = {
        "asset": {"version": "2.0"},
        "buffers": [{"byteLength": len(data)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(pos_bytes)},
                        {"buffer": 0, "byteOffset": len(pos_bytes), "byteLength": len(idx_bytes)}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": n * n, "type": "VEC3",
                       "min": [-10, 0.5, -10], "max": [10, 1.5, 10]},
                      {"bufferView": 1, "componentType": 5125, "count": len(indices),
                       "type": "SCALAR"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0}
    text = json.dumps(doc).encode()
    text += b" " * ((4 - len(text) % 4) % 4)
    body = (struct.pack("<II", len(text), 0x4E4F534A) + text +
            struct.pack("<II", len(data), 0x004E4942) + data)
    with open(out, "wb") as f:
        f.write(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)
    print("%s: %d triangles, %d bytes" % (out, len(indices) // 3, 12 + len(body)))


if __name__ == "__main__":
    main()
