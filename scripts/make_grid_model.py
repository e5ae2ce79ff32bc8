#!/usr/bin/env python3
"""Writes a .glb (or, when OUT ends in .obj, an OBJ with texture coordinates and normals)
holding one bumpy grid of about TRIANGLES triangles (default 1,000,000), for measuring memory
and time on large models (BENCHMARKS.md "Memory", "Fuzzing").

usage: make_grid_model.py OUT.glb|OUT.obj [TRIANGLES]
"""
import array
import json
import math
import os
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
    if out.endswith(".obj"):
        write_obj(out, positions, indices, n)
        return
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


def write_obj(out, positions, indices, n):
    """The grid as OBJ: a vertex, texture coordinate and normal per grid point, faces v/vt/vn."""
    with open(out, "w") as f:
        f.write("# scripts/make_grid_model.py\no grid\n")
        for k in range(0, len(positions), 3):
            f.write("v %.6g %.6g %.6g\n" % (positions[k], positions[k + 1], positions[k + 2]))
        for k in range(len(positions) // 3):
            f.write("vt %.6g %.6g\n" % ((k % n) / (n - 1), (k // n) / (n - 1)))
        for k in range(0, len(positions), 3):
            x, z = positions[k], positions[k + 2]
            # The surface y = 1 + 0.5 sin(x) cos(z): its normal is (-dy/dx, 1, -dy/dz), normalized.
            nx, nz = -0.5 * math.cos(x) * math.cos(z), 0.5 * math.sin(x) * math.sin(z)
            length = math.sqrt(nx * nx + 1 + nz * nz)
            f.write("vn %.5f %.5f %.5f\n" % (nx / length, 1 / length, nz / length))
        for k in range(0, len(indices), 3):
            a, b, c = indices[k] + 1, indices[k + 1] + 1, indices[k + 2] + 1
            f.write("f %d/%d/%d %d/%d/%d %d/%d/%d\n" % (a, a, a, b, b, b, c, c, c))
    print("%s: %d triangles, %d bytes" % (out, len(indices) // 3, os.path.getsize(out)))


if __name__ == "__main__":
    main()
