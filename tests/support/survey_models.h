#pragma once
// A small statue (a box body with a UV-sphere head, 0.4 units tall) written as survey software
// exports it: binary PLY with double or float coordinates, OBJ text, and glTF with float
// vertices under a node translation, at any offset (UTM-like coordinates) and with either axis
// up. For the precision and up-axis tests (docs/own_model.md "Georeferenced models").
// Header-only.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "support/gltf_builder.h"

namespace flypath::testing {

// Where survey software puts a model: UTM metres east, north, and a height.
inline const glm::dvec3 kUtmOffset{512345.67, 4123456.78, 100.0};

struct StatueMesh {
    std::vector<glm::dvec3> positions;  // y up, standing on y = 0
    std::vector<glm::uvec3> triangles;  // counter-clockwise seen from outside
};

inline StatueMesh statueMesh() {
    StatueMesh mesh;
    // The body: a 0.2 x 0.24 x 0.1 box, each face its own four corners. Wider than deep, so the
    // footprint track's long axis is clear.
    const glm::dvec3 lo(-0.1, 0.0, -0.05), hi(0.1, 0.24, 0.05);
    const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    auto corner = [&](int i) {
        return glm::dvec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    };
    for (const auto& face : faces) {
        const auto base = std::uint32_t(mesh.positions.size());
        for (int k = 0; k < 4; ++k) mesh.positions.push_back(corner(face[k]));
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
    }
    // The head: a sphere of radius 0.07 on top, 12 rings of 24 segments.
    const glm::dvec3 centre(0.0, 0.31, 0.0);
    const int rings = 12, segments = 24;
    const auto base = std::uint32_t(mesh.positions.size());
    for (int i = 0; i <= rings; ++i) {
        const double theta = M_PI * i / rings;
        for (int j = 0; j <= segments; ++j) {
            const double phi = 2.0 * M_PI * j / segments;
            mesh.positions.push_back(centre + 0.07 * glm::dvec3(std::sin(theta) * std::cos(phi),
                                                                std::cos(theta),
                                                                -std::sin(theta) * std::sin(phi)));
        }
    }
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            const auto a = base + std::uint32_t(i * (segments + 1) + j);
            const auto b = a + std::uint32_t(segments + 1);
            mesh.triangles.push_back({a, b, b + 1});
            mesh.triangles.push_back({a, b + 1, a + 1});
        }
    }
    return mesh;
}

// The statue's positions as a file holds them: turned to z up (the file's (x, y, z) is
// flypath's (x, z, -y)) when `zUp`, then offset.
inline std::vector<glm::dvec3> filePositions(const StatueMesh& mesh, const glm::dvec3& offset,
                                             bool zUp = false) {
    std::vector<glm::dvec3> out;
    for (const glm::dvec3& p : mesh.positions)
        out.push_back((zUp ? glm::dvec3(p.x, -p.z, p.y) : p) + offset);
    return out;
}

// A binary little-endian PLY of `positions` as doubles (or floats) and the statue's faces.
inline void writeStatuePly(const std::filesystem::path& file, const StatueMesh& mesh,
                           const std::vector<glm::dvec3>& positions, bool doubles = true) {
    const std::string type = doubles ? "double" : "float";
    std::vector<unsigned char> bytes =
        plyHeader(positions.size(),
                  "property " + type + " x\nproperty " + type + " y\nproperty " + type + " z\n",
                  mesh.triangles.size(), "uchar uint");
    for (const glm::dvec3& p : positions) {
        for (int k = 0; k < 3; ++k) {
            if (doubles) {
                appendBytes(bytes, &p[k], 8);
            } else {
                const float value = float(p[k]);
                appendBytes(bytes, &value, 4);
            }
        }
    }
    for (const glm::uvec3& t : mesh.triangles) {
        bytes.push_back(3);
        appendBytes(bytes, &t, 12);
    }
    writeBytes(file, bytes);
}

// An OBJ of `positions` with every digit a double holds.
inline void writeStatueObj(const std::filesystem::path& file, const StatueMesh& mesh,
                           const std::vector<glm::dvec3>& positions) {
    std::string text = "# a georeferenced statue\n";
    char line[128];
    for (const glm::dvec3& p : positions) {
        std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x, p.y, p.z);
        text += line;
    }
    for (const glm::uvec3& t : mesh.triangles) {
        std::snprintf(line, sizeof line, "f %u %u %u\n", t.x + 1, t.y + 1, t.z + 1);
        text += line;
    }
    writeText(file, text);
}

// A glTF of the statue's float vertices (about the origin) under a node translated by `offset`.
inline void writeStatueGltf(const std::filesystem::path& file, const StatueMesh& mesh,
                            const glm::dvec3& offset) {
    std::vector<unsigned char> buffer;
    glm::vec3 min(1e30f), max(-1e30f);
    for (const glm::dvec3& p : mesh.positions) {
        const glm::vec3 v(p);
        min = glm::min(min, v);
        max = glm::max(max, v);
        appendBytes(buffer, &v, 12);
    }
    const std::size_t positionBytes = buffer.size();
    for (const glm::uvec3& t : mesh.triangles) appendBytes(buffer, &t, 12);
    const nlohmann::json document = {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}, {"translation", {offset.x, offset.y, offset.z}}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", kFloat},
           {"count", mesh.positions.size()},
           {"type", "VEC3"},
           {"min", {min.x, min.y, min.z}},
           {"max", {max.x, max.y, max.z}}},
          {{"bufferView", 1},
           {"componentType", kUnsignedInt},
           {"count", 3 * mesh.triangles.size()},
           {"type", "SCALAR"}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteLength", positionBytes}},
          {{"buffer", 0},
           {"byteOffset", positionBytes},
           {"byteLength", buffer.size() - positionBytes}}}},
        {"buffers",
         {{{"byteLength", buffer.size()},
           {"uri", "data:application/octet-stream;base64," + base64(buffer)}}}}};
    writeText(file, document.dump());
}

}  // namespace flypath::testing
