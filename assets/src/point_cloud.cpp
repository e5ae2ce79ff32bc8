#include "point_cloud.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <nanoflann.hpp>
#include <type_traits>
#include <utility>

#include "file_sandbox.h"
#include "flypath/core/large_array.h"
#include "mesh_placement.h"

namespace flypath::points {
namespace {

// The largest placed coordinate, as for triangle meshes (mesh_placement.cpp).
constexpr double kMaxCoordinate = 1e10;
constexpr std::size_t kGrain = 1 << 12;
// The neighbours a normal's plane is fitted to, and the one whose distance is a disc's radius:
// for points spread at random over a surface, discs out to the 8th neighbour leave about
// e^-8 of it uncovered, and on a regular grid they overlap their neighbours'.
constexpr std::size_t kNormalNeighbours = 16;
constexpr std::size_t kRadiusNeighbour = 8;
// A point far from the others (an outlier, a stray return) gets a disc no wider than this many
// typical ones, so that it does not cover the view.
constexpr float kMaxRadiusOverMedian = 4.0f;

struct PositionsAdaptor {
    const std::vector<glm::vec3>& positions;
    std::size_t kdtree_get_point_count() const { return positions.size(); }
    float kdtree_get_pt(std::size_t index, std::size_t axis) const {
        return positions[index][int(axis)];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};
using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PositionsAdaptor>,
                                        PositionsAdaptor, 3, std::uint32_t>;

// The unit eigenvector of the smallest eigenvalue of a symmetric 3x3 matrix, and the
// eigenvalues, largest first (cyclic Jacobi rotations: exact enough in a few sweeps).
std::pair<glm::dvec3, glm::dvec3> smallestEigenvector(glm::dmat3 a) {
    glm::dmat3 v(1.0);
    for (int sweep = 0; sweep < 12; ++sweep) {
        const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        if (off < 1e-30 * (a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2]) || off == 0.0)
            break;
        for (int p = 0; p < 2; ++p) {
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0.0) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0.0 ? 1.0 : -1.0) /
                                 (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                glm::dmat3 r(1.0);
                r[p][p] = c;
                r[q][q] = c;
                r[q][p] = s;   // column q, row p
                r[p][q] = -s;  // column p, row q
                a = glm::transpose(r) * a * r;
                v = v * r;
            }
        }
    }
    std::array<int, 3> order{0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int i, int j) { return a[i][i] > a[j][j]; });
    return {glm::normalize(v[order[2]]),
            glm::dvec3(a[order[0]][order[0]], a[order[1]][order[1]], a[order[2]][order[2]])};
}

// Which way estimated normals face: away from the centroid for an object, up (+y) for a cloud
// as flat as a terrain or a seabed, whose centroid lies in it.
struct Outward {
    glm::dvec3 centroid{0.0};
    bool flat = false;
    glm::dvec3 up{0.0, 1.0, 0.0};
    glm::dvec3 of(const glm::dvec3& p) const { return flat ? up : p - centroid; }
};

Outward outwardOf(const std::vector<glm::vec3>& positions) {
    Outward outward;
    glm::dvec3 sum(0.0);
    for (const glm::vec3& p : positions) sum += glm::dvec3(p);
    outward.centroid = sum / double(std::max<std::size_t>(1, positions.size()));
    glm::dmat3 covariance(0.0);
    for (const glm::vec3& p : positions) {
        const glm::dvec3 d = glm::dvec3(p) - outward.centroid;
        covariance += glm::outerProduct(d, d);
    }
    const auto [normal, eigenvalues] = smallestEigenvector(covariance);
    // Thinner than a twentieth of its length.
    outward.flat = eigenvalues.z < 0.0025 * eigenvalues.x;
    outward.up = normal.y < 0.0 ? -normal : normal;
    return outward;
}

float median(std::vector<float> values) {
    if (values.empty()) return 0.0f;
    const auto middle = values.begin() + std::ptrdiff_t(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return *middle;
}

// The plane through a point's neighbours: its normal (the covariance's smallest axis).
glm::dvec3 fittedNormal(const std::vector<glm::vec3>& positions, const std::uint32_t* neighbours,
                        std::size_t count) {
    glm::dvec3 mean(0.0);
    for (std::size_t k = 0; k < count; ++k) mean += glm::dvec3(positions[neighbours[k]]);
    mean /= double(count);
    glm::dmat3 covariance(0.0);
    for (std::size_t k = 0; k < count; ++k) {
        const glm::dvec3 d = glm::dvec3(positions[neighbours[k]]) - mean;
        covariance += glm::outerProduct(d, d);
    }
    return smallestEigenvector(covariance).first;
}

// Spreads the low 21 bits of v to every third bit (a Morton code's one axis).
std::uint64_t spreadBits(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
}

// The cloud's points in Morton order: files list points in scan or random order, and the
// neighbour queries and Embree's build walk memory far faster when neighbours are neighbours
// in memory too. Ties keep the file's order, so the order is the same on every run.
void sortSpatially(TriangleMesh& mesh) {
    const std::size_t n = mesh.positions.size();
    Bounds bounds;
    for (const glm::vec3& p : mesh.positions) bounds.extend(p);
    const glm::vec3 extent = glm::max(bounds.size(), glm::vec3(1e-30f));
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(n);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              const glm::vec3 cell =
                                  glm::clamp((mesh.positions[i] - bounds.min) / extent, 0.0f,
                                             1.0f) *
                                  float(0x1fffff);
                              keys[i] = {spreadBits(std::uint64_t(cell.x)) |
                                             spreadBits(std::uint64_t(cell.y)) << 1 |
                                             spreadBits(std::uint64_t(cell.z)) << 2,
                                         std::uint32_t(i)};
                          }
                      });
    std::sort(keys.begin(), keys.end());
    const auto permute = [&](auto& values) {
        if (values.size() != n) return;
        std::remove_reference_t<decltype(values)> sorted;
        reserveLarge(sorted, n + 1);  // the renderer's spare vertex, for positions
        for (const auto& [key, index] : keys) sorted.push_back(values[index]);
        values.swap(sorted);
    };
    permute(mesh.positions);
    permute(mesh.normals);
    permute(mesh.colors);
}

}  // namespace

void estimateDiscs(TriangleMesh& mesh) {
    const std::vector<glm::vec3>& positions = mesh.positions;
    const std::size_t n = positions.size();
    mesh.pointRadii.assign(n, 0.0f);
    const bool estimateNormals = mesh.normals.size() != n;
    if (estimateNormals) mesh.normals.assign(n, glm::vec3(0.0f, 1.0f, 0.0f));
    if (n < 2) {
        mesh.pointRadii.assign(n, 1.0f);
        return;
    }
    const PositionsAdaptor adaptor{positions};
    const KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    const Outward outward = estimateNormals ? outwardOf(positions) : Outward{};
    const std::size_t wanted = std::min(n, kNormalNeighbours + 1);  // the point itself first
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          std::array<std::uint32_t, kNormalNeighbours + 1> neighbours{};
                          std::array<float, kNormalNeighbours + 1> squared{};
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              const std::size_t found = tree.knnSearch(
                                  &positions[i].x, wanted, neighbours.data(), squared.data());
                              mesh.pointRadii[i] =
                                  std::sqrt(squared[std::min(found - 1, kRadiusNeighbour)]);
                              if (!estimateNormals || found < 3) continue;
                              glm::dvec3 normal = fittedNormal(positions, neighbours.data(), found);
                              if (glm::dot(normal, outward.of(glm::dvec3(positions[i]))) < 0.0)
                                  normal = -normal;
                              mesh.normals[i] = glm::vec3(normal);
                          }
                      });
    // Repeated points have neighbours at distance 0; they and outliers get a typical disc.
    const float typical = median(mesh.pointRadii);
    const float fallback =
        typical > 0.0f ? typical : 1e-3f * glm::length(mesh.positions[0]) + 1e-6f;
    for (float& radius : mesh.pointRadii) {
        if (!(radius > 0.0f)) radius = fallback;
        radius = std::min(radius, kMaxRadiusOverMedian * fallback);
    }
}

Expected<Model> toModel(Cloud&& cloud, const glm::dmat4& worldFromFile,
                        const std::string& fileLabel, const GltfLoadOptions& options) {
    const std::size_t n = cloud.positions.size();
    if (n == 0) return Error::badInput(fileLabel + ": has no points: there is nothing to render");
    if (n > options.maxPoints) {
        return Error::badInput(fileLabel + ": has more points than the limit maxPoints (" +
                               std::to_string(options.maxPoints) + ")");
    }
    Model model;
    model.warnings = std::move(cloud.warnings);
    mesh::PlacedBounds bounds;
    for (glm::dvec3& p : cloud.positions) {
        p = glm::dvec3(worldFromFile * glm::dvec4(p, 1.0));
        if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate &&
              std::fabs(p.z) <= kMaxCoordinate)) {
            return Error::badInput(fileLabel + ": point " +
                                   std::to_string(&p - cloud.positions.data()) +
                                   " is placed beyond +-1e10, the largest coordinate flypath "
                                   "renders (its transform or coordinates are too large)");
        }
        bounds.add(p);
    }
    if (options.recentre) model.origin = bounds.centre();
    TriangleMesh mesh;
    reserveLarge(mesh.positions, n + 1);  // the renderer's spare vertex (mesh_placement.h)
    for (const glm::dvec3& p : cloud.positions) mesh.positions.emplace_back(p - model.origin);
    cloud.positions = {};
    if (cloud.normals.size() == n) {
        const glm::dmat3 linear(worldFromFile);
        const glm::dmat3 normalFromFile = glm::transpose(glm::inverse(linear));
        mesh.normals = std::move(cloud.normals);
        for (glm::vec3& normal : mesh.normals) {
            const glm::dvec3 turned = normalFromFile * glm::dvec3(normal);
            const double length = glm::length(turned);
            // A zero normal in the file is one to estimate: all are, then.
            if (!(length > 1e-30) || !std::isfinite(length)) {
                mesh.normals.clear();
                break;
            }
            normal = glm::vec3(turned / length);
        }
    }
    if (cloud.colors.size() == n) mesh.colors = std::move(cloud.colors);
    sortSpatially(mesh);
    estimateDiscs(mesh);
    model.meshes.push_back(std::move(mesh));
    return model;
}

Expected<Model> loadPointFile(const std::filesystem::path& file, ModelFormat format,
                              const GltfLoadOptions& options, const glm::mat4& placement) {
    const std::string fileLabel = file.string();
    try {
        std::vector<unsigned char> bytes;
        if (auto reason = files::readWholeFile(file, options.maxFileBytes, bytes)) {
            return Error::badInput(fileLabel + ": " + *reason);
        }
        if (bytes.empty()) return Error::badInput(fileLabel + ": is empty");
        Expected<Cloud> cloud =
            format == ModelFormat::Las
                ? readLas(bytes, fileLabel, options)
                : readText(bytes, format == ModelFormat::Pts ? TextLayout::Pts : TextLayout::Xyz,
                           fileLabel, options);
        if (!cloud) return cloud.error();
        bytes = {};
        return toModel(std::move(cloud).value(), glm::dmat4(placement), fileLabel, options);
    } catch (const std::bad_alloc&) {
        return Error::badInput(fileLabel + ": needs more memory than is available");
    }
}

}  // namespace flypath::points
