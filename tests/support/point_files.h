#pragma once
// Point clouds written by the tests as survey software exports them (docs/own_model.md "Point
// clouds"): points sampled over a model's triangles, as XYZ text, binary PLY without faces and
// LAS 1.2-1.4 (the header and point records laid out here, byte by byte). Header-only.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/glm.hpp>
#include <random>
#include <string>
#include <vector>

#include "flypath/core/mesh.h"

namespace flypath::testing {

struct PointSample {
    std::vector<glm::dvec3> positions;
    std::vector<glm::dvec3> normals;  // unit, facing out
    std::vector<std::array<std::uint8_t, 3>> colors;
};

// `count` points spread over the model's triangles by area (a fixed seed), each with its
// triangle's normal and a colour from its position.
inline PointSample samplePoints(const Model& model, std::size_t count, unsigned seed = 7) {
    std::vector<double> cumulative;
    std::vector<std::pair<const TriangleMesh*, std::size_t>> triangles;
    double total = 0.0;
    for (const TriangleMesh& mesh : model.meshes) {
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const glm::uvec3 tri = mesh.triangles[t];
            const glm::dvec3 a(mesh.positions[tri.x]), b(mesh.positions[tri.y]),
                c(mesh.positions[tri.z]);
            total += 0.5 * glm::length(glm::cross(b - a, c - a));
            cumulative.push_back(total);
            triangles.emplace_back(&mesh, t);
        }
    }
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    PointSample sample;
    for (std::size_t i = 0; i < count; ++i) {
        const double at = unit(random) * total;
        const std::size_t k = std::size_t(
            std::lower_bound(cumulative.begin(), cumulative.end(), at) - cumulative.begin());
        const auto [mesh, t] = triangles[std::min(k, triangles.size() - 1)];
        const glm::uvec3 tri = mesh->triangles[t];
        const glm::dvec3 a(mesh->positions[tri.x]), b(mesh->positions[tri.y]),
            c(mesh->positions[tri.z]);
        double u = unit(random), v = unit(random);
        if (u + v > 1.0) {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        const glm::dvec3 p = a + u * (b - a) + v * (c - a);
        sample.positions.push_back(p);
        sample.normals.push_back(glm::normalize(glm::cross(b - a, c - a)));
        sample.colors.push_back({std::uint8_t(100 + int(p.x * 50) % 100), 128, 200});
    }
    return sample;
}

inline std::string xyzText(const PointSample& sample, bool normals, bool colors,
                           const glm::dvec3& offset = glm::dvec3(0.0)) {
    std::string text;
    char line[256];
    for (std::size_t i = 0; i < sample.positions.size(); ++i) {
        const glm::dvec3 p = sample.positions[i] + offset;
        int n = std::snprintf(line, sizeof line, "%.9g %.9g %.9g", p.x, p.y, p.z);
        if (colors) {
            n += std::snprintf(line + n, sizeof line - std::size_t(n), " %d %d %d",
                               sample.colors[i][0], sample.colors[i][1], sample.colors[i][2]);
        }
        if (normals) {
            const glm::dvec3& q = sample.normals[i];
            n += std::snprintf(line + n, sizeof line - std::size_t(n), " %.6f %.6f %.6f", q.x, q.y,
                               q.z);
        }
        text += line;
        text += '\n';
    }
    return text;
}

inline void writeBytes(const std::filesystem::path& file, const std::string& bytes) {
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

template <class T>
void appendLittle(std::string& bytes, T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof raw);
    bytes.append(raw, sizeof raw);
}

// Binary little-endian PLY with only a vertex element: double x y z, float nx ny nz, uchar
// red green blue.
inline std::string plyPoints(const PointSample& sample, bool normals, bool colors) {
    std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                        std::to_string(sample.positions.size()) +
                        "\nproperty double x\nproperty double y\nproperty double z\n";
    if (normals) bytes += "property float nx\nproperty float ny\nproperty float nz\n";
    if (colors) bytes += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    bytes += "end_header\n";
    for (std::size_t i = 0; i < sample.positions.size(); ++i) {
        for (int k = 0; k < 3; ++k) appendLittle(bytes, sample.positions[i][k]);
        if (normals) {
            for (int k = 0; k < 3; ++k) appendLittle(bytes, float(sample.normals[i][k]));
        }
        if (colors) {
            for (int k = 0; k < 3; ++k) appendLittle(bytes, sample.colors[i][std::size_t(k)]);
        }
    }
    return bytes;
}

// A LAS 1.minor file (minor 2, 3 or 4) of the sample in `format` (0-3, 6-8), its coordinates
// (x, y, z as given: LAS is z-up) stored as integers of `scale` after `offset`, colours 16-bit.
struct LasOptions {
    int minor = 2;
    int format = 0;
    double scale = 0.0001;
    glm::dvec3 offset{0.0};
    std::size_t extraBytes = 0;  // after each record, as writers of extra attributes add
};

inline std::string lasFile(const PointSample& sample, const LasOptions& options) {
    const std::size_t sizes[] = {20, 28, 26, 34, 57, 63, 30, 36, 38};
    const int rgbAt[] = {-1, -1, 20, 28, -1, -1, -1, 30, 30};
    const std::size_t headerSize = options.minor == 4 ? 375 : options.minor == 3 ? 235 : 227;
    const std::size_t length = sizes[options.format] + options.extraBytes;
    std::string header(headerSize, '\0');
    std::memcpy(header.data(), "LASF", 4);
    header[24] = 1;
    header[25] = char(options.minor);
    auto put = [&](std::size_t at, auto value) { std::memcpy(&header[at], &value, sizeof value); };
    put(94, std::uint16_t(headerSize));
    put(96, std::uint32_t(headerSize));
    put(100, std::uint32_t(0));
    put(104, std::uint8_t(options.format));
    put(105, std::uint16_t(length));
    const auto count = sample.positions.size();
    put(107, std::uint32_t(options.minor == 4 && options.format >= 6 ? 0 : count));
    for (int k = 0; k < 3; ++k) {
        put(131 + 8 * std::size_t(k), options.scale);
        put(155 + 8 * std::size_t(k), options.offset[k]);
    }
    if (options.minor == 4) put(247, std::uint64_t(count));
    std::string bytes = header;
    for (std::size_t i = 0; i < count; ++i) {
        std::string record(length, '\0');
        for (int k = 0; k < 3; ++k) {
            const auto stored = std::int32_t(
                std::llround((sample.positions[i][k] - options.offset[k]) / options.scale));
            std::memcpy(&record[4 * std::size_t(k)], &stored, 4);
        }
        if (rgbAt[options.format] >= 0) {
            for (std::size_t c = 0; c < 3; ++c) {
                const auto value = std::uint16_t(sample.colors[i][c] * 257);
                std::memcpy(&record[std::size_t(rgbAt[options.format]) + 2 * c], &value, 2);
            }
        }
        bytes += record;
    }
    return bytes;
}

}  // namespace flypath::testing
