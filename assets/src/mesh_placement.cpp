#include "mesh_placement.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "flypath/core/large_array.h"

namespace flypath::mesh {
namespace {

// The largest world coordinate of a placed vertex (scene files bound theirs the same way).
// Embree intersects in single precision with products of three distances, so distances in the
// scene must stay well below the cube root of FLT_MAX (7e12): the model, its studio ground of
// 60 radii and the camera orbit all fit, and geo-referenced millimetre scans (5e9) still load.
constexpr double kMaxCoordinate = 1e10;
// Vertices (or triangles) a parallel loop gives each task at least.
constexpr std::size_t kGrain = 1 << 14;

// Area-weighted vertex normals: the cross product of two edges is twice the area times the
// face normal, so summing them weights each face by its area.
std::vector<glm::vec3> areaWeightedNormals(const std::vector<glm::vec3>& positions,
                                           const std::vector<glm::uvec3>& triangles) {
    std::vector<glm::dvec3> sums(positions.size(), glm::dvec3(0.0));
    for (const glm::uvec3& t : triangles) {
        const glm::dvec3 a(positions[t.x]), b(positions[t.y]), c(positions[t.z]);
        const glm::dvec3 faceNormal = glm::cross(b - a, c - a);
        sums[t.x] += faceNormal;
        sums[t.y] += faceNormal;
        sums[t.z] += faceNormal;
    }
    std::vector<glm::vec3> normals(positions.size());
    for (std::size_t i = 0; i < sums.size(); ++i) {
        const double length = glm::length(sums[i]);
        normals[i] = length > 0.0 && std::isfinite(length) ? glm::vec3(sums[i] / length)
                                                           : glm::vec3(0.0f, 1.0f, 0.0f);
    }
    return normals;
}

// Transforms normals like the inverse transpose but stays defined for singular matrices:
// cofactor(M) = det(M) * inverse(M)^T, so only the sign of det needs fixing.
glm::dmat3 normalFromMesh(const glm::dmat3& m) {
    const glm::dmat3 cofactor(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]),
                              glm::cross(m[0], m[1]));
    return glm::determinant(m) < 0.0 ? -cofactor : cofactor;
}

}  // namespace

Expected<TriangleMesh> place(const Geometry& geometry, const glm::dmat4& worldFromMesh,
                             const std::string& fileLabel, const std::string& mover) {
    Geometry copy;
    // One spare vertex of capacity: the renderer lets Embree read the array in place, with a
    // 16-byte load of the last vertex.
    reserveLarge(copy.positions, geometry.positions.size() + 1);
    copy.positions.assign(geometry.positions.begin(), geometry.positions.end());
    copy.normals = geometry.normals;
    copy.uvs = geometry.uvs;
    copy.colors = geometry.colors;
    copy.triangles = geometry.triangles;
    copy.material = geometry.material;
    return place(std::move(copy), worldFromMesh, fileLabel, mover);
}

Expected<TriangleMesh> place(Geometry&& geometry, const glm::dmat4& worldFromMesh,
                             const std::string& fileLabel, const std::string& mover) {
    TriangleMesh mesh;
    mesh.positions = std::move(geometry.positions);
    if (mesh.positions.capacity() == mesh.positions.size()) {
        // The spare vertex of capacity the renderer's Embree geometry needs (mesh.h).
        std::vector<glm::vec3> spare;
        reserveLarge(spare, mesh.positions.size() + 1);
        spare.assign(mesh.positions.begin(), mesh.positions.end());
        mesh.positions.swap(spare);
    }
    // The first NaN coordinate is named: no transform moves it anywhere.
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3& p = mesh.positions[i];
        if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z)) {
            const std::size_t moves = mover.find(" moves ");
            const std::string what =
                moves == std::string::npos ? "" : mover.substr(moves + 7) + " ";
            return Error::badInput(fileLabel + ": " + what + "vertex " + std::to_string(i) +
                                   " is NaN (not a number)");
        }
    }
    // Each vertex on its own, in place and in parallel (deterministic).
    std::atomic<bool> tooFar{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.positions.size(), kGrain),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t i = range.begin(); i != range.end(); ++i) {
                              const glm::dvec3 world(
                                  worldFromMesh * glm::dvec4(glm::dvec3(mesh.positions[i]), 1.0));
                              // NaN fails the comparison too. Past the bound, sizes computed in
                              // float (the bounding sphere, Embree's intersection tests) overflow
                              // and the scene becomes NaN.
                              if (!(std::fabs(world.x) <= kMaxCoordinate &&
                                    std::fabs(world.y) <= kMaxCoordinate &&
                                    std::fabs(world.z) <= kMaxCoordinate)) {
                                  tooFar = true;
                              }
                              mesh.positions[i] = glm::vec3(world);
                          }
                      });
    if (tooFar) {
        return Error::badInput(fileLabel + ": " + mover +
                               " to a position beyond +-1e10, the largest coordinate "
                               "flypath renders (its transform or coordinates are too "
                               "large)");
    }
    mesh.triangles = std::move(geometry.triangles);
    // A mirroring transform turns counter-clockwise triangles clockwise; swap two corners so
    // the front faces stay front faces.
    const glm::dmat3 linear(worldFromMesh);
    if (glm::determinant(linear) < 0.0) {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), kGrain),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              for (std::size_t i = range.begin(); i != range.end(); ++i) {
                                  std::swap(mesh.triangles[i].y, mesh.triangles[i].z);
                              }
                          });
    }

    mesh.normals = std::move(geometry.normals);
    std::atomic<bool> anyDegenerate{false};
    if (!mesh.normals.empty()) {
        const glm::dmat3 normalMatrix = normalFromMesh(linear);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.normals.size(), kGrain),
                          [&](const tbb::blocked_range<std::size_t>& range) {
                              for (std::size_t i = range.begin(); i != range.end(); ++i) {
                                  const glm::dvec3 n = normalMatrix * glm::dvec3(mesh.normals[i]);
                                  const double length = glm::length(n);
                                  if (length > 1e-30 && std::isfinite(length)) {
                                      mesh.normals[i] = glm::vec3(n / length);
                                  } else {
                                      // Marked for the computed normal below.
                                      mesh.normals[i] = glm::vec3(0.0f);
                                      anyDegenerate = true;
                                  }
                              }
                          });
    }
    if (mesh.normals.empty() || anyDegenerate) {
        const std::vector<glm::vec3> computed = areaWeightedNormals(mesh.positions, mesh.triangles);
        if (mesh.normals.empty()) {
            mesh.normals = computed;
        } else {
            for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
                if (mesh.normals[i] == glm::vec3(0.0f)) mesh.normals[i] = computed[i];
            }
        }
    }
    mesh.uvs = std::move(geometry.uvs);
    mesh.colors = std::move(geometry.colors);
    mesh.material = geometry.material;
    return mesh;
}

void PlacedBounds::add(const std::vector<glm::vec3>& positions, const glm::dmat4& worldFromMesh) {
    for (const glm::vec3& p : positions) add(glm::dvec3(worldFromMesh * glm::dvec4(p, 1.0)));
}

void PlacedBounds::add(const glm::dvec3& p) {
    min_ = glm::min(min_, p);
    max_ = glm::max(max_, p);
}

glm::dvec3 PlacedBounds::centre() const {
    return empty() ? glm::dvec3(0.0) : gridCentre(min_, max_);
}

glm::dvec3 gridCentre(const glm::dvec3& min, const glm::dvec3& max) {
    const glm::dvec3 extent = max - min;
    const double size = std::max({extent.x, extent.y, extent.z});
    if (!(size > 0.0) || !std::isfinite(size)) return glm::dvec3(0.0);
    // A power of two, so the rounding and the products are exact.
    const double grid = std::ldexp(2.0, std::ilogb(size) + 1);
    const glm::dvec3 centre = 0.5 * (min + max);
    return glm::round(centre / grid) * grid;
}

std::optional<std::string> lostPrecision(const std::vector<glm::vec3>& positions,
                                         const std::vector<glm::uvec3>& triangles) {
    float magnitude = 0.0f;
    for (const glm::vec3& p : positions) {
        magnitude = std::max({magnitude, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    }
    if (!(magnitude > 0.0f) || !std::isfinite(magnitude) || triangles.empty()) return std::nullopt;
    const float step = std::nextafter(magnitude, INFINITY) - magnitude;
    // Edges of up to 4096 triangles spread over the mesh: enough for a median.
    const std::size_t stride = std::max<std::size_t>(1, triangles.size() / 4096);
    std::vector<double> edges;
    for (std::size_t t = 0; t < triangles.size(); t += stride) {
        const glm::uvec3& tri = triangles[t];
        if (tri.x >= positions.size() || tri.y >= positions.size() || tri.z >= positions.size())
            continue;
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 a(positions[tri[k]]), b(positions[tri[(k + 1) % 3]]);
            edges.push_back(glm::length(b - a));
        }
    }
    if (edges.empty()) return std::nullopt;
    const auto middle = edges.begin() + std::ptrdiff_t(edges.size() / 2);
    std::nth_element(edges.begin(), middle, edges.end());
    if (*middle >= 4.0 * double(step)) return std::nullopt;
    char text[512];
    std::snprintf(text, sizeof text,
                  "its float32 coordinates have already lost precision: at magnitude %.3g a "
                  "float resolves %.3g, and its vertices are a median %.3g apart, so its shape is "
                  "rounded to that grid (export it with double coordinates, or with its "
                  "coordinates near the origin and the offset in a node)",
                  double(magnitude), double(step), *middle);
    return std::string(text);
}

}  // namespace flypath::mesh
