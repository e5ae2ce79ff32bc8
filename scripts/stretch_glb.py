#!/usr/bin/env python3
"""Writes a copy of a .glb stretched along one axis of its meshes (positions scaled, normals
turned to match), for trying long subjects: the built-in wreck stretched 4x along x is a
107-unit hull (docs/camera_track.md, BENCHMARKS.md "Long subjects").

usage: stretch_glb.py IN.glb OUT.glb FACTOR [AXIS]   (AXIS x, y or z; default x)

Only float VEC3 POSITION and NORMAL accessors in uncompressed buffer views are changed; a file
with compressed geometry is refused.
"""
import json
import math
import struct
import sys


def read_glb(path):
    data = open(path, "rb").read()
    magic, version, _ = struct.unpack_from("<III", data, 0)
    if magic != 0x46546C67 or version != 2:
        sys.exit(f"{path}: not a glTF 2.0 binary")
    offset, chunks = 12, []
    while offset < len(data):
        length, kind = struct.unpack_from("<II", data, offset)
        chunks.append((kind, bytearray(data[offset + 8 : offset + 8 + length])))
        offset += 8 + length
    gltf = json.loads(chunks[0][1].decode("utf-8"))
    binary = chunks[1][1] if len(chunks) > 1 else bytearray()
    return gltf, binary


def write_glb(path, gltf, binary):
    text = json.dumps(gltf, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    total = 12 + 8 + len(text) + 8 + len(binary)
    with open(path, "wb") as out:
        out.write(struct.pack("<III", 0x46546C67, 2, total))
        out.write(struct.pack("<II", len(text), 0x4E4F534A) + text)
        out.write(struct.pack("<II", len(binary), 0x004E4942) + bytes(binary))


def vectors(gltf, accessor):
    view = gltf["bufferViews"][accessor["bufferView"]]
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    stride = view.get("byteStride", 12)
    return [start + i * stride for i in range(accessor["count"])]


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    source, target, factor = sys.argv[1], sys.argv[2], float(sys.argv[3])
    axis = "xyz".index(sys.argv[4] if len(sys.argv) == 5 else "x")
    gltf, binary = read_glb(source)
    if gltf.get("extensionsRequired"):
        sys.exit(f"{source}: requires {gltf['extensionsRequired']}; not stretched")
    done = set()
    for mesh in gltf["meshes"]:
        for primitive in mesh["primitives"]:
            for name in ("POSITION", "NORMAL"):
                index = primitive["attributes"].get(name)
                if index is None or index in done:
                    continue
                done.add(index)
                accessor = gltf["accessors"][index]
                if accessor["componentType"] != 5126 or accessor["type"] != "VEC3":
                    sys.exit(f"{source}: accessor {index} is not float VEC3")
                low, high = [math.inf] * 3, [-math.inf] * 3
                for at in vectors(gltf, accessor):
                    v = list(struct.unpack_from("<3f", binary, at))
                    if name == "POSITION":
                        v[axis] *= factor
                    else:  # normals take the inverse transpose, then unit length again
                        v[axis] /= factor
                        length = math.sqrt(sum(c * c for c in v)) or 1.0
                        v = [c / length for c in v]
                    struct.pack_into("<3f", binary, at, *v)
                    low = [min(a, b) for a, b in zip(low, struct.unpack_from("<3f", binary, at))]
                    high = [max(a, b) for a, b in zip(high, struct.unpack_from("<3f", binary, at))]
                if "min" in accessor:
                    accessor["min"], accessor["max"] = low, high
    write_glb(target, gltf, binary)


if __name__ == "__main__":
    main()
