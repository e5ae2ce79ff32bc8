#!/usr/bin/env python3
"""Writes the 0.4-unit statue of the precision tests (tests/support/survey_models.h: a box body,
a UV-sphere head) at the origin and at UTM coordinates (512345.67, 4123456.78, 100), as survey
software exports it: binary PLY with double coordinates, OBJ text with every digit, and glTF with
float vertices under a node translation; beside each a scene file that places it as --model
does, on the ellipse orbit (BENCHMARKS.md "Georeferenced models").

usage: georeferenced_statue.py OUTDIR
"""
import base64
import json
import math
import os
import struct
import sys

UTM = (512345.67, 4123456.78, 100.0)


def statue():
    positions, triangles = [], []
    lo, hi = (-0.1, 0.0, -0.05), (0.1, 0.24, 0.05)
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]

    def corner(i):
        return (hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1], hi[2] if i & 4 else lo[2])

    for face in faces:
        b = len(positions)
        positions += [corner(k) for k in face]
        triangles += [(b, b + 1, b + 2), (b, b + 2, b + 3)]
    rings, segments, b = 12, 24, len(positions)
    for i in range(rings + 1):
        theta = math.pi * i / rings
        for j in range(segments + 1):
            phi = 2 * math.pi * j / segments
            positions.append((0.07 * math.sin(theta) * math.cos(phi),
                              0.31 + 0.07 * math.cos(theta),
                              -0.07 * math.sin(theta) * math.sin(phi)))
    for i in range(rings):
        for j in range(segments):
            a = b + i * (segments + 1) + j
            c = a + segments + 1
            triangles += [(a, c, c + 1), (a, c + 1, a + 1)]
    return positions, triangles


def write_ply(path, positions, triangles, offset):
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\n"
              "property double y\nproperty double z\nelement face %d\n"
              "property list uchar uint vertex_indices\nend_header\n"
              % (len(positions), len(triangles))).encode()
    body = b"".join(struct.pack("<3d", *(p[k] + offset[k] for k in range(3))) for p in positions)
    body += b"".join(struct.pack("<B3I", 3, *t) for t in triangles)
    with open(path, "wb") as out:
        out.write(header + body)


def write_obj(path, positions, triangles, offset):
    with open(path, "w") as out:
        for p in positions:
            out.write("v %.17g %.17g %.17g\n" % tuple(p[k] + offset[k] for k in range(3)))
        for t in triangles:
            out.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def write_gltf(path, positions, triangles, offset):
    vertices = b"".join(struct.pack("<3f", *p) for p in positions)
    indices = b"".join(struct.pack("<3I", *t) for t in triangles)
    as_float = [[struct.unpack("<f", struct.pack("<f", p[k]))[0] for p in positions]
                for k in range(3)]
    document = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "translation": list(offset)}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": len(positions), "type": "VEC3",
             "min": [min(v) for v in as_float], "max": [max(v) for v in as_float]},
            {"bufferView": 1, "componentType": 5125, "count": 3 * len(triangles),
             "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteLength": len(vertices)},
                        {"buffer": 0, "byteOffset": len(vertices), "byteLength": len(indices)}],
        "buffers": [{"byteLength": len(vertices) + len(indices),
                     "uri": "data:application/octet-stream;base64,"
                            + base64.b64encode(vertices + indices).decode()}]}
    with open(path, "w") as out:
        json.dump(document, out)


def main():
    folder = sys.argv[1]
    os.makedirs(folder, exist_ok=True)
    positions, triangles = statue()
    for write, extension in ((write_ply, "ply"), (write_obj, "obj"), (write_gltf, "gltf")):
        for name, offset in (("origin", (0.0, 0.0, 0.0)), ("utm", UTM)):
            model = "%s.%s" % (name, extension)
            write(os.path.join(folder, model), positions, triangles, offset)
            scene = {"subject": {"model": model, "place_on_ground": True},
                     "environment": "studio", "orbit": {"shape": "ellipse"}}
            with open(os.path.join(folder, model + ".json"), "w") as out:
                json.dump(scene, out)


if __name__ == "__main__":
    main()
