#!/usr/bin/env python3
"""Writes the fuzzers' seed corpora: small hand-written glTF/GLB models covering what the loader
supports (index types, node hierarchies, matrices, colours, textures), the built-in scene and
wreck, a planned path.json and typical command lines. Nothing here is committed as binary data.

usage: fuzz_seeds.py OUT_DIR [FLYPATH_BINARY]
"""
import base64
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHIPWRECK = os.path.join(ROOT, "scenes", "shipwreck")


def png_rgba(width, height, pixel):
    """A tiny RGBA8 PNG; pixel(x, y) -> (r, g, b, a)."""
    raw = b"".join(b"\0" + b"".join(bytes(pixel(x, y)) for x in range(width))
                   for y in range(height))

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) +
            chunk(b"IEND", b""))


class Builder:
    """Accumulates one binary buffer with its views and accessors."""

    def __init__(self):
        self.data = bytearray()
        self.views = []
        self.accessors = []

    def view(self, payload, target=None):
        while len(self.data) % 4:
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)}
        if target:
            view["target"] = target
        self.data += payload
        self.views.append(view)
        return len(self.views) - 1

    def accessor(self, fmt, component, kind, values, target=None, minmax=False):
        flat = [c for v in values for c in (v if isinstance(v, (list, tuple)) else [v])]
        view = self.view(struct.pack("<%d%s" % (len(flat), fmt), *flat), target)
        accessor = {"bufferView": view, "componentType": component, "count": len(values),
                    "type": kind}
        if minmax:
            accessor["min"] = [min(v[i] for v in values) for i in range(len(values[0]))]
            accessor["max"] = [max(v[i] for v in values) for i in range(len(values[0]))]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def document(self, extra, embed=True):
        doc = {"asset": {"version": "2.0"}, "accessors": self.accessors,
               "bufferViews": self.views, "buffers": [{"byteLength": len(self.data)}]}
        if embed:
            doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64," +
                                        base64.b64encode(bytes(self.data)).decode())
        doc.update(extra)
        return doc


QUAD = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
UVS = [(0, 1), (1, 1), (1, 0), (0, 0)]


def models():
    """(name, document, builder) for each seed model."""
    out = []
    for name, fmt, component in (("u8", "B", 5121), ("u16", "H", 5123), ("u32", "I", 5125)):
        b = Builder()
        pos = b.accessor("f", 5126, "VEC3", QUAD, 34962, minmax=True)
        idx = b.accessor(fmt, component, "SCALAR", [0, 1, 2, 0, 2, 3], 34963)
        doc = b.document({"meshes": [{"primitives": [{"attributes": {"POSITION": pos},
                                                      "indices": idx}]}],
                          "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})
        out.append(("indexed_" + name, doc, b))

    b = Builder()
    pos = b.accessor("f", 5126, "VEC3", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], minmax=True)
    nrm = b.accessor("f", 5126, "VEC3", [(0, 0, 1)] * 3)
    col = b.accessor("f", 5126, "VEC4", [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 0.5)])
    doc = b.document({
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos, "NORMAL": nrm, "COLOR_0": col},
                                    "material": 0}]},
                   {"primitives": [{"attributes": {"POSITION": pos}, "mode": 1}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.5, 0.2, 1]}}],
        "nodes": [{"children": [1, 2], "translation": [1, 2, 3], "rotation": [0, 0.7071, 0, 0.7071],
                   "scale": [2, 2, 2]},
                  {"mesh": 0, "matrix": [1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1]},
                  {"mesh": 1}],
        "scenes": [{"nodes": [0]}]})
    out.append(("hierarchy_colours_lines", doc, b))

    b = Builder()
    pos = b.accessor("f", 5126, "VEC3", QUAD, minmax=True)
    uv = b.accessor("f", 5126, "VEC2", UVS)
    idx = b.accessor("H", 5123, "SCALAR", [0, 1, 2, 0, 2, 3])
    image = png_rgba(4, 3, lambda x, y: (60 * x, 80 * y, 200, 255))
    image_view = b.view(image)
    doc = b.document({
        "meshes": [{"primitives": [{"attributes": {"POSITION": pos, "TEXCOORD_0": uv},
                                    "indices": idx, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
                      {"pbrMetallicRoughness": {"baseColorTexture": {"index": 1}}}],
        "textures": [{"source": 0, "sampler": 0}, {"source": 1}],
        "samplers": [{"wrapS": 10497, "wrapT": 33648}],
        "images": [{"bufferView": image_view, "mimeType": "image/png"},
                   {"uri": "data:image/png;base64," + base64.b64encode(image).decode()}],
        "nodes": [{"mesh": 0}]})
    out.append(("textured", doc, b))

    b = Builder()
    pos = b.accessor("f", 5126, "VEC3", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], minmax=True)
    doc = b.document({"meshes": [{"primitives": [{"attributes": {"POSITION": pos}}]}],
                      "nodes": [{"mesh": 0}]})
    out.append(("triangle_no_scene", doc, b))
    return out


def glb(doc, data):
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * ((4 - len(text) % 4) % 4)
    data = bytes(data) + b"\0" * ((4 - len(data) % 4) % 4)
    body = (struct.pack("<II", len(text), 0x4E4F534A) + text +
            struct.pack("<II", len(data), 0x004E4942) + data)
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def write(folder, name, payload):
    os.makedirs(folder, exist_ok=True)
    mode = "wb" if isinstance(payload, bytes) else "w"
    with open(os.path.join(folder, name), mode) as f:
        f.write(payload)


def main():
    out = sys.argv[1]
    flypath = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build", "flypath")

    for name, doc, b in models():
        write(os.path.join(out, "gltf_text"), name + ".gltf", json.dumps(doc, indent=1))
        binary = b.document({k: v for k, v in doc.items()
                             if k not in ("asset", "accessors", "bufferViews", "buffers")},
                            embed=False)
        write(os.path.join(out, "gltf_binary"), name + ".glb", glb(binary, b.data))
    shutil.copy(os.path.join(SHIPWRECK, "wreck.glb"), os.path.join(out, "gltf_binary"))

    with open(os.path.join(SHIPWRECK, "scene.json")) as f:
        scene = json.load(f)
    write(os.path.join(out, "scene_file"), "shipwreck.json", json.dumps(scene, indent=2))
    minimal = {"subject": {"model": "wreck.glb"}}
    write(os.path.join(out, "scene_file"), "minimal.json", json.dumps(minimal))
    studio = dict(scene, environment={"type": "studio", "studio": {"ambient": 0.5},
                                      "underwater": {"fog_density": 0.03, "rocks": 4}})
    write(os.path.join(out, "scene_file"), "studio.json", json.dumps(studio, indent=2))
    write(os.path.join(out, "scene_file"), "comments.json",
          '// a comment\n{"subject": {"model": "wreck.glb"}, /* block */ "seed": 12.0}\n')

    # A real path.json: plan the built-in wreck quickly (skipped when flypath is not built).
    if os.access(flypath, os.X_OK):
        with tempfile.TemporaryDirectory() as tmp:
            quick = dict(scene)
            quick["subject"] = dict(scene["subject"],
                                    model=os.path.join(SHIPWRECK, "wreck.glb"))
            quick["planner"] = dict(scene["planner"], root_candidates=20, nodes=4)
            quick["evaluation"] = dict(scene["evaluation"], size=[80, 60])
            with open(os.path.join(tmp, "scene.json"), "w") as f:
                json.dump(quick, f)
            path = os.path.join(tmp, "path.json")
            subprocess.run([flypath, "plan", os.path.join(tmp, "scene.json"), "-o", path, "-q"],
                           check=True)
            with open(path) as f:
                write(os.path.join(out, "path_file"), "planned.json", f.read())
    else:
        print("fuzz_seeds: %s not built; path_file corpus has only hand-written seeds" % flypath,
              file=sys.stderr)
    write(os.path.join(out, "path_file"), "minimal.json", json.dumps({
        "format": "flypath-path", "version": 1, "scene": "/tmp/scene.json", "criterion": "combo",
        "seed": 7, "camera": {"fov_deg": 50, "aspect": 1.3333},
        "keyframes": [{"index": i, "angle_deg": 90 * i, "radius": 27, "height": 8,
                       "pitch_deg": 20, "position": [27, 8, 0], "direction": [-1, -0.3, 0],
                       "up": [0, 1, 0], "thirds_error": 0.01, "normals_fraction": 0.2,
                       "weight": 1.2, "quality": 1.2} for i in range(2)],
        "average_quality": 1.2, "roadmap": {"nodes": 2, "evaluations": 2}}))

    lines = [
        ["plan", "scene.json", "-o", "path.json", "--criterion", "thirds", "--seed", "3",
         "--nodes", "6", "--best-of", "2", "--batch", "4", "--threads", "2", "-q"],
        ["render", "path.json", "-o", "frames", "--size", "320x180", "--fps", "10",
         "--seconds", "4", "--spp", "2", "--frames", "0:10", "--format", "png",
         "--video", "a.mp4"],
        ["still", "--model", "m.glb", "--environment", "studio", "--camera", "30,auto,auto,15",
         "-o", "a.png", "--size", "64x36"],
        ["still", "--keyframe", "path.json:2", "-o", "a.exr"],
        ["score", "--camera", "0,27,8,20", "--overlay", "o.png"],
        ["run", "--out", "out", "--preview", "--seed", "1"],
        ["export-gltf", "path.json", "-o", "camera.glb"],
        ["report", "path.json", "-o", "report.html"],
        ["study", "--paths", "3", "-o", "study"],
        ["--help-all"],
        ["render", "--help"],
    ]
    for i, line in enumerate(lines):
        write(os.path.join(out, "cli_args"), "line%02d.txt" % i, "\n".join(line))


if __name__ == "__main__":
    main()
