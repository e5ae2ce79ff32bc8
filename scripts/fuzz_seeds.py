#!/usr/bin/env python3
"""Writes the fuzzers' seed corpora: small hand-written glTF/GLB models covering what the loader
supports (index types, node hierarchies, matrices, colours, textures, file URIs, strips and
fans, texture transforms), OBJ and PLY (ASCII and binary) models, a piece of the built-in
wreck, the built-in scene, path.json files (hand-written, and planned when a flypath binary is
given) and typical command lines. Nothing here is committed as binary data. The compressed glTF
seeds (Draco, meshopt) need the libraries' encoders: fuzz/compressed_seeds.cpp writes them.

usage: fuzz_seeds.py OUT_DIR [FLYPATH_BINARY]
"""
import base64
import json
import os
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
                      {"pbrMetallicRoughness": {"baseColorTexture": {
                          "index": 1, "extensions": {"KHR_texture_transform": {
                              "offset": [0.5, 0], "rotation": 0.3, "scale": [2, 2],
                              "texCoord": 0}}}}}],
        "extensionsUsed": ["KHR_texture_transform"],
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

    b = Builder()
    pos = b.accessor("f", 5126, "VEC3", [(0, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 0), (2, 0, 0)],
                     minmax=True)
    idx = b.accessor("H", 5123, "SCALAR", [0, 1, 2, 3, 3, 4])
    doc = b.document({"meshes": [{"primitives": [
        {"attributes": {"POSITION": pos}, "indices": idx, "mode": 5},
        {"attributes": {"POSITION": pos}, "mode": 6}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})
    out.append(("strip_and_fan", doc, b))

    b = Builder()
    pos = b.accessor("f", 5126, "VEC3", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], minmax=True)
    moves = b.accessor("f", 5126, "VEC3", [(0, 0, 0), (2, 0, 0), (0, 0, 2)])
    turns = b.accessor("f", 5126, "VEC4", [(0, 0, 0, 1), (0, 0.7071, 0, 0.7071), (0, 0, 0, 1)])
    scales = b.accessor("f", 5126, "VEC3", [(1, 1, 1), (0.5, 0.5, 0.5), (2, 2, 2)])
    doc = b.document({"meshes": [{"primitives": [{"attributes": {"POSITION": pos}}]}],
                      "nodes": [{"mesh": 0, "extensions": {"EXT_mesh_gpu_instancing": {
                          "attributes": {"TRANSLATION": moves, "ROTATION": turns,
                                         "SCALE": scales}}}}],
                      "extensionsUsed": ["EXT_mesh_gpu_instancing"],
                      "extensionsRequired": ["EXT_mesh_gpu_instancing"]})
    out.append(("instanced", doc, b))
    return out


def wreck_piece(triangles=200):
    """The first triangles of the built-in wreck with the vertices they use, as (document,
    builder): the real model's layout (float POSITION, NORMAL, COLOR_0, uint32 indices, its
    material) in a seed small enough to mutate (libFuzzer truncates inputs over 1 MB)."""
    with open(os.path.join(SHIPWRECK, "wreck.glb"), "rb") as f:
        data = f.read()
    json_length = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + json_length])
    binary = data[20 + json_length + 8:]

    def read(accessor_index, fmt, width):
        accessor = doc["accessors"][accessor_index]
        view = doc["bufferViews"][accessor["bufferView"]]
        start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
        values = struct.unpack_from("<%d%s" % (accessor["count"] * width, fmt), binary, start)
        return [values[i:i + width] for i in range(0, len(values), width)]

    primitive = doc["meshes"][0]["primitives"][0]
    corners = [i[0] for i in read(primitive["indices"], "I", 1)[:3 * triangles]]
    used = sorted(set(corners))
    renumber = {v: i for i, v in enumerate(used)}
    b = Builder()
    attributes = {}
    for semantic, accessor in sorted(primitive["attributes"].items()):
        width = {"VEC2": 2, "VEC3": 3, "VEC4": 4}[doc["accessors"][accessor]["type"]]
        values = read(accessor, "f", width)
        attributes[semantic] = b.accessor("f", 5126, doc["accessors"][accessor]["type"],
                                          [values[v] for v in used], 34962,
                                          minmax=semantic == "POSITION")
    indices = b.accessor("I", 5125, "SCALAR", [renumber[c] for c in corners], 34963)
    piece = b.document({
        "asset": dict(doc["asset"], generator="scripts/fuzz_seeds.py (part of the wreck)"),
        "meshes": [{"name": doc["meshes"][0].get("name", "wreck"),
                    "primitives": [{"attributes": attributes, "indices": indices,
                                    "material": 0, "mode": 4}]}],
        "materials": doc["materials"], "nodes": doc["nodes"], "scenes": doc["scenes"],
        "scene": doc.get("scene", 0)})
    return piece, b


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


# libFuzzer dictionaries (OUT_DIR/TARGET.dict): the names a mutation is unlikely to spell by
# chance, and numbers at the edges of every range (huge, tiny, negative, integer limits).
NUMBERS = ["0", "-0", "1", "-1", "0.5", "1e-300", "-1e-300", "1e-6", "1e10", "-1e10",
           "1.0000001e10", "1e11", "1e18", "1e19", "3.5e38", "1e300", "-1e300", "1e309",
           "2147483647", "2147483648", "-2147483649", "4294967295", "4294967296",
           "9223372036854775807", "9223372036854775808", "18446744073709551615",
           "18446744073709551616", "65535", "65536", "16384", "16385", "1000001", "1e6"]
GLTF_KEYS = ["asset", "version", "generator", "scene", "scenes", "nodes", "children", "mesh",
             "meshes", "primitives", "attributes", "POSITION", "NORMAL", "TEXCOORD_0",
             "COLOR_0", "indices", "mode", "material", "materials", "pbrMetallicRoughness",
             "baseColorFactor", "baseColorTexture", "texCoord", "index", "textures", "source",
             "sampler", "samplers", "images", "uri", "mimeType", "bufferView", "bufferViews",
             "buffer", "buffers", "byteOffset", "byteLength", "byteStride", "accessors",
             "componentType", "normalized", "count", "type", "SCALAR", "VEC2", "VEC3", "VEC4",
             "MAT4", "min", "max", "sparse", "matrix", "translation", "rotation", "scale",
             "targets", "extensionsUsed", "extensionsRequired", "KHR_mesh_quantization",
             "KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_texture_transform",
             "ATTRIBUTES", "TRIANGLES", "INDICES", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL",
             "NONE", "fallback", "filter", "offset", "TEXCOORD_1", "extensions", "name",
             "extras", "5120", "5121", "5122", "5123", "5125", "5126", "34962", "34963",
             "data:application/octet-stream;base64,", "data:image/png;base64,", "model.gltf",
             "image/png", "image/jpeg", "../", "%2e%2e/", "/etc/passwd", "EXT_mesh_gpu_instancing",
             "TRANSLATION", "ROTATION", "SCALE", "EXT_texture_webp", "EXT_texture_avif",
             "image/webp", "image/avif", "data:image/webp;base64,", "RIFF", "WEBP", "ftypavif"]
SCENE_KEYS = ["description", "seed", "subject", "model", "wreck.glb", "translation",
              "rotation_deg", "scale", "place_on_ground", "environment", "underwater", "studio",
              "type", "water_color", "fog_density", "absorption", "seafloor_extent",
              "seafloor_resolution", "slope", "ripple_amplitude", "ripple_wavelength",
              "dune_amplitude", "rocks", "rock_size_min", "rock_size_max", "seaweed",
              "seaweed_height_min", "seaweed_height_max", "seaweed_sway", "bubbles",
              "bubble_radius", "bubble_rise_speed", "caustics_strength", "caustics_scale",
              "caustics_speed", "sun_elevation_deg", "sun_azimuth_deg", "sun_intensity",
              "ambient", "shadow_fade_depth", "surface_height", "ground_color", "sky_color",
              "orbit", "centre", "radius_min", "radius_max", "radius_delta", "z_scale",
              "arc_deg", "max_height", "min_clearance", "camera", "fov_deg", "height_min",
              "height_max", "pitch_min_deg", "pitch_max_deg", "height_delta",
              "pitch_delta_deg", "planner", "nodes", "root_candidates", "batch", "criterion",
              "thirds", "normals", "combo", "flat", "random", "max_evaluations", "high_weight",
              "expansion_start", "expansion_decay", "pitch_limit_min_deg",
              "pitch_limit_max_deg", "evaluation", "size", "subject_detector", "mask",
              "contour", "threshold", "normal_threshold", "spp", "render", "fps", "seconds"]
PATH_KEYS = SCENE_KEYS + [
    "format", "flypath-path", "keyframes", "angle_deg", "radius", "height", "pitch_deg",
    "position", "direction", "up", "thirds_error", "normals_fraction", "weight", "quality",
    "valid", "clearance", "average_quality", "roadmap", "evaluations", "tree", "parent",
    "depth", "timing", "threads", "playback", "frames_checked", "worst_frame",
    "thirds_error_min", "thirds_error_max", "raised_keyframes", "settings", "aspect", "width",
    "best_of"]
CLI_WORDS = ["plan", "render", "still", "score", "run", "export-gltf", "report", "study",
             "--help", "--help-all", "-h", "-o", "--output", "-q", "--quiet", "--threads",
             "--model", "--environment", "underwater", "studio", "--allow-external-files",
             "--camera", "auto", "--keyframe", "path.json:0", "--size", "--spp", "--fps",
             "--seconds", "--frames", "--format", "png", "exr", "--video", "--criterion",
             "--seed", "--nodes", "--best-of", "--batch", "--detector", "--overlay", "--time",
             "--out", "--preview", "--with-model", "--paths", "--variations", "--shard",
             "--merge", "--only", "--no-top-image", "0:10", "1/2", "64x36", "=", "--"]


OBJ_WORDS = ["v ", "vt ", "vn ", "f ", "l ", "p ", "o ", "g ", "s ", "usemtl ", "mtllib ",
             "newmtl ", "Kd ", "d ", "map_Kd ", "/", "//", "-1", "\n", "model.mtl", "../",
             "model.obj", "Ka ", "Ks ", "Ke ", "Ns ", "Ni ", "Tr ", "illum ", "map_Ka ", "map_d ",
             "bump ", "refl ", "disp ", "norm ", "-clamp on ", "-bm ", "\xef\xbb\xbf"]
PLY_WORDS = ["ply\n", "format ascii 1.0\n", "format binary_little_endian 1.0\n",
             "format binary_big_endian 1.0\n", "element vertex ", "element face ",
             "property float x\n", "property uchar red\n", "property list uchar int vertex_indices\n",
             "property list int int vertex_indices\n", "end_header\n", "comment ", "double",
             "ushort", "texture_u", "nx", "alpha"]


def obj_ply_seeds(out):
    """OBJ (with a material library it cannot find, and polygons, lines, negative indices) and
    PLY (ASCII and both binary byte orders, with colours) seeds."""
    obj = ("mtllib model.mtl\no quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nusemtl red\n"
           "f 1/1/1 2/2/1 3/3/1 4/4/1\nf -4 -3 -2\nl 1 3\n")
    write(os.path.join(out, "obj"), "quad.obj", obj)
    write(os.path.join(out, "obj"), "colours.obj",
          "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\ng tri\ns 1\nf 1 2 3\n")
    # The target writes its input as model.obj, so this one is its own material library:
    # Assimp's MTL reader is fuzzed through it.
    write(os.path.join(out, "obj"), "own_library.obj",
          "mtllib model.obj\nnewmtl red\nKd 1 0 0\nd 0.5\nmap_Kd -clamp on model.obj\n"
          "bump model.obj\nusemtl red\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n")
    vertices = [(0, 0, 0, 255, 0, 0), (1, 0, 0, 0, 255, 0), (1, 1, 0, 0, 0, 255),
                (0, 1, 0, 9, 9, 9)]
    header = ("ply\nformat %s 1.0\ncomment flypath fuzz seed\nelement vertex 4\n"
              "property float x\nproperty float y\nproperty float z\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\n"
              "element face 2\nproperty list uchar int vertex_indices\nend_header\n")
    ascii_body = "".join("%g %g %g %d %d %d\n" % v for v in vertices) + "3 0 1 2\n4 0 1 2 3\n"
    write(os.path.join(out, "ply"), "ascii.ply", header % "ascii" + ascii_body)
    for order, name in (("<", "binary_little_endian"), (">", "binary_big_endian")):
        body = b"".join(struct.pack(order + "fffBBB", *v) for v in vertices)
        body += struct.pack(order + "Biii", 3, 0, 1, 2) + struct.pack(order + "Biiii", 4, 0, 1, 2, 3)
        write(os.path.join(out, "ply"), name + ".ply", (header % name).encode() + body)


FORMAT_WORDS = ["solid ", "facet normal ", "outer loop\n", "vertex ", "endloop\n", "endfacet\n",
                "endsolid", "OFF\n", "COFF\n", "NOFF\n", "; FBX 7.4.0 project file\n",
                "Kaydara FBX Binary  \x00", "Objects:  {", "Geometry: ", "\"Mesh\"", "Vertices: *",
                "PolygonVertexIndex: *", "LayerElementNormal", "Connections:  {", "C: \"OO\",",
                "<?xml version=\"1.0\"?>", "<COLLADA version=\"1.4.1\">", "<float_array",
                "<triangles", "<polylist", "<vcount>", "<p>", "<instance_geometry url=",
                "<up_axis>Z_UP</up_axis>", "<image", "<init_from>", "MM", "=="]


XYZ_WORDS = [" ", "\t", ",", ";", "\n", "\r\n", "# ", "//", "-", "+", ".", "e", "E-", "1e308",
             "255", "0.5", "nan", "inf"]
LAS_WORDS = ["LASF", "\x01\x02", "\x01\x04", "\xe3\x00", "\x77\x01", "\x83", "\x87"]


def las_file(minor, point_format, points, record_length=None):
    """A LAS 1.minor file of `points` (x, y, z, r, g, b) in `point_format`, scale 0.001."""
    sizes = {0: 20, 1: 28, 2: 26, 3: 34, 6: 30, 7: 36, 8: 38}
    rgb_at = {2: 20, 3: 28, 7: 30, 8: 30}
    length = record_length or sizes[point_format]
    header_size = {2: 227, 3: 235, 4: 375}[minor]
    header = bytearray(header_size)
    header[0:4] = b"LASF"
    header[24], header[25] = 1, minor
    struct.pack_into("<HIIBHI", header, 94, header_size, header_size, 0, point_format, length,
                     len(points))
    struct.pack_into("<ddd", header, 131, 0.001, 0.001, 0.001)
    struct.pack_into("<ddd", header, 155, 512000.0, 4123000.0, 10.0)
    if minor == 4:
        struct.pack_into("<Q", header, 247, len(points))
    body = bytearray()
    for x, y, z, r, g, b in points:
        record = bytearray(length)
        struct.pack_into("<iii", record, 0, x, y, z)
        if point_format in rgb_at:
            struct.pack_into("<HHH", record, rgb_at[point_format], r, g, b)
        body += record
    return bytes(header) + bytes(body)


def point_seeds(out):
    """XYZ lines of each column count flypath reads, a PTS with its count line, and LAS files
    of 1.2-1.4 in point formats with and without colours."""
    corners = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
    xyz = os.path.join(out, "xyz")
    write(xyz, "plain.xyz", "".join("%g %g %g\n" % c for c in corners))
    write(xyz, "colours.xyz", "".join("%g,%g,%g,%d,%d,%d\n" % (c + (200, 100, 50)) for c in corners))
    write(xyz, "normals.xyz", "# x y z nx ny nz\n" +
          "".join("%g %g %g 0.0 1.0 0.0\n" % c for c in corners))
    write(xyz, "both.xyz", "".join("%g %g %g 10 20 30 0 0 1\n" % c for c in corners))
    write(xyz, "scan.pts", "5\n" + "".join("%g %g %g -120 200 100 50\n" % c for c in corners))
    points = [(1000 * x, 1000 * y, 1000 * z, 65535 * x, 300, 0) for x, y, z in corners]
    las = os.path.join(out, "las")
    write(las, "format0_12.las", las_file(2, 0, points))
    write(las, "format3_13.las", las_file(3, 3, points))
    write(las, "format7_14.las", las_file(4, 7, points))
    write(las, "format2_extra_bytes.las", las_file(2, 2, points, record_length=30))


def chunk3ds(ident, body):
    return struct.pack("<HI", ident, 6 + len(body)) + body


def format_seeds(out):
    """A triangle (or two) in each format the fuzz_formats target reaches by content: binary
    STL (its header starting with "solid", as exporters write it), ASCII STL, OFF with colours,
    COLLADA with a material, ASCII FBX and 3DS with a material and a texture name."""
    folder = os.path.join(out, "formats")
    triangle = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]
    header = b"solid binary".ljust(80, b" ")
    body = struct.pack("<I", 2)
    for corners in (triangle, [(1, 0, 0), (1, 1, 0), (0, 1, 0)]):
        body += struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *c) for c in corners)
        body += struct.pack("<H", 0)
    write(folder, "binary.stl", header + body)
    write(folder, "ascii.stl", "solid tri\nfacet normal 0 0 1\nouter loop\n" +
          "".join("vertex %g %g %g\n" % c for c in triangle) + "endloop\nendfacet\nendsolid tri\n")
    write(folder, "colours.off", "COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
          "1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n3 0 1 2\n4 0 1 2 3\n")
    write(folder, "model.dae", """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><up_axis>Z_UP</up_axis></asset>
<library_images><image id="img"><init_from>model.model</init_from></image></library_images>
<library_effects><effect id="fx"><profile_COMMON><technique sid="t"><phong>
<diffuse><color>0.8 0.2 0.1 1</color></diffuse></phong></technique></profile_COMMON></effect>
</library_effects>
<library_materials><material id="red"><instance_effect url="#fx"/></material></library_materials>
<library_geometries><geometry id="tri"><mesh>
<source id="p"><float_array id="pa" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/>
<param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
</source><vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<polylist count="1" material="m"><input semantic="VERTEX" source="#v" offset="0"/>
<vcount>4</vcount><p>0 1 2 3</p></polylist></mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="n"><matrix>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
<instance_geometry url="#tri"><bind_material><technique_common>
<instance_material symbol="m" target="#red"/></technique_common></bind_material>
</instance_geometry></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""")
    write(folder, "model.fbx", "; FBX 7.4.0 project file\n"
          "FBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
          "Objects:  {\n\tGeometry: 1000, \"Geometry::tri\", \"Mesh\" {\n"
          "\t\tVertices: *12 {\n\t\t\ta: 0,0,0,1,0,0,1,1,0,0,1,0\n\t\t}\n"
          "\t\tPolygonVertexIndex: *4 {\n\t\t\ta: 0,1,2,-4\n\t\t}\n\t}\n"
          "\tModel: 2000, \"Model::tri\", \"Mesh\" {\n\t}\n"
          "\tMaterial: 3000, \"Material::red\", \"\" {\n\t}\n}\n"
          "Connections:  {\n\tC: \"OO\",1000,2000\n\tC: \"OO\",3000,2000\n"
          "\tC: \"OO\",2000,0\n}\n")
    vertices = struct.pack("<H", 3) + b"".join(struct.pack("<3f", *c) for c in triangle)
    faces = struct.pack("<H", 1) + struct.pack("<4H", 0, 1, 2, 0)
    uvs = struct.pack("<H", 3) + struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    material_use = chunk3ds(0x4130, b"red\0" + struct.pack("<HH", 1, 0))
    mesh = chunk3ds(0x4100, chunk3ds(0x4110, vertices) + chunk3ds(0x4140, uvs) +
                    chunk3ds(0x4120, faces + material_use))
    material = chunk3ds(0xAFFF, chunk3ds(0xA000, b"red\0") +
                        chunk3ds(0xA020, chunk3ds(0x0011, b"\xcc\x22\x11")) +
                        chunk3ds(0xA200, chunk3ds(0xA300, b"model.model\0")))
    editor = chunk3ds(0x3D3D, material + chunk3ds(0x4000, b"tri\0" + mesh))
    write(folder, "model.3ds", chunk3ds(0x4D4D, chunk3ds(0x0002, struct.pack("<I", 3)) + editor))


def dictionary(words, quoted):
    def escape(text):
        return "".join(c if 32 <= ord(c) < 127 and c not in '"\\' else "\\x%02x" % ord(c)
                       for c in text)
    entries = ['"\\"%s\\""' % escape(w) if quoted else '"%s"' % escape(w) for w in words]
    return "\n".join(entries + ['"%s"' % n for n in NUMBERS]) + "\n"


def main():
    out = sys.argv[1]
    flypath = sys.argv[2] if len(sys.argv) > 2 else os.path.join(ROOT, "build", "flypath")

    seeds = models()
    piece, piece_builder = wreck_piece()
    seeds.append(("wreck_piece", piece, piece_builder))
    for name, doc, b in seeds:
        write(os.path.join(out, "gltf_text"), name + ".gltf", json.dumps(doc, indent=1))
        binary = b.document({k: v for k, v in doc.items()
                             if k not in ("asset", "accessors", "bufferViews", "buffers")},
                            embed=False)
        binary["asset"] = doc["asset"]
        write(os.path.join(out, "gltf_binary"), name + ".glb", glb(binary, b.data))
    # A buffer and an image named by file: the fuzzer writes its input as model.gltf, so the
    # buffer is the document itself (padded to the byteLength it declares); the image is
    # missing, which loads without the texture.
    document = json.dumps({
        "asset": {"version": "2.0"}, "buffers": [{"uri": "model.gltf", "byteLength": 1024}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0}], "images": [{"uri": "missing%20image.png"}],
        "nodes": [{"mesh": 0}]}, indent=1)
    write(os.path.join(out, "gltf_text"), "file_uris.gltf", document.ljust(1023) + "\n")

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
    keyframes = [{"index": i, "angle_deg": 90 * i, "radius": 27, "height": 8, "pitch_deg": 20,
                  "position": [27 - 5 * i, 8, 3 * i], "direction": [-1, -0.3, 0.1 * i],
                  "up": [0, 1, 0], "thirds_error": 0.01, "normals_fraction": 0.2,
                  "weight": 1.2, "quality": 1.2} for i in range(3)]
    minimal = {"format": "flypath-path", "version": 1, "scene": "/tmp/scene.json",
               "criterion": "combo", "seed": 7, "camera": {"fov_deg": 50, "aspect": 1.3333},
               "keyframes": keyframes[:2], "average_quality": 1.2,
               "roadmap": {"nodes": 2, "evaluations": 2},
               "playback": {"min_clearance": 3.2, "frames_checked": 450}}
    write(os.path.join(out, "path_file"), "minimal.json", json.dumps(minimal))
    # Every optional field, written by hand in the order pathFileToJson uses.
    full = dict(minimal, scene={"model": "/models/statue.glb", "environment": "studio"},
                keyframes=[dict(k, valid=True, clearance=4.5) for k in keyframes],
                roadmap={"nodes": 3, "evaluations": 9, "tree": [
                    {"parent": i - 1, "depth": i, "angle_deg": 90 * i, "radius": 27,
                     "height": 8, "pitch_deg": 20, "quality": 1.1, "valid": i != 1}
                    for i in range(3)]},
                timing={"seconds": 0.5, "threads": 2},
                playback={"min_clearance": 3.2, "frames_checked": 450, "worst_frame": 17,
                          "fps": 30, "seconds": 15, "thirds_error_min": 0.0,
                          "thirds_error_max": 0.3, "raised_keyframes": [1]},
                settings={
                    "orbit": {"centre": [0, 1, 0], "radius_min": 25, "radius_max": 30,
                              "radius_delta": 1, "z_scale": 0.75, "arc_deg": 360,
                              "max_height": 20, "min_clearance": 1.5},
                    "camera": {"fov_deg": 50, "height_min": 4, "height_max": 12,
                               "pitch_min_deg": 0, "pitch_max_deg": 45, "height_delta": 2.5,
                               "pitch_delta_deg": 7.5},
                    "planner": {"nodes": 3, "root_candidates": 20, "batch": 8,
                                "criterion": "combo", "seed": 7, "max_evaluations": 50000,
                                "high_weight": {"thirds": 0.96, "normals": 0.25, "combo": 1.21},
                                "expansion_start": {"thirds": 0.8, "normals": 0.1,
                                                    "combo": 0.9},
                                "expansion_decay": 0.995, "pitch_limit_min_deg": -10,
                                "pitch_limit_max_deg": 60, "best_of": 1},
                    "evaluation": {"width": 80, "height": 60, "subject_detector": "mask",
                                   "threshold": 60, "normal_threshold": 0.7, "spp": 1},
                    "render": {"width": 1280, "height": 720, "fps": 30, "seconds": 15,
                               "spp": 4}})
    write(os.path.join(out, "path_file"), "full.json", json.dumps(full, indent=1))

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

    obj_ply_seeds(out)
    point_seeds(out)
    format_seeds(out)
    for target, words, quoted in (("gltf_text", GLTF_KEYS, True), ("gltf_binary", GLTF_KEYS, True),
                                  ("obj", OBJ_WORDS, False), ("ply", PLY_WORDS, False),
                                  ("xyz", XYZ_WORDS, False), ("las", LAS_WORDS, False),
                                  ("formats", FORMAT_WORDS, False),
                                  ("scene_file", SCENE_KEYS, True),
                                  ("path_file", PATH_KEYS, True), ("cli_args", CLI_WORDS, False)):
        write(out, target + ".dict", dictionary(words, quoted))


if __name__ == "__main__":
    main()
