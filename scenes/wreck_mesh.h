#pragma once
// The wreck generator's building blocks: seeded randomness and noise, the weathering that
// colours every vertex from its position and normal, and the mesh builder (plates, boxes,
// beams, cylinders) that the hull in generate_wreck.cpp is made of; writeGlb (wreck_glb.cpp)
// writes the result. All randomness is seeded here, so the model is byte-identical for a seed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <string>
#include <vector>

namespace wreckgen {

constexpr double kPlateThickness = 0.06;

// ---- Weathering colours (linear RGB) ----
constexpr glm::vec3 kDarkSteel{0.06f, 0.06f, 0.065f};
constexpr glm::vec3 kRustBrown{0.27f, 0.11f, 0.045f};
constexpr glm::vec3 kRustOrange{0.52f, 0.19f, 0.05f};
constexpr glm::vec3 kPaintGrey{0.13f, 0.15f, 0.14f};
constexpr glm::vec3 kGrowthGreen{0.09f, 0.16f, 0.05f};
constexpr glm::vec3 kGrowthOlive{0.19f, 0.18f, 0.07f};
constexpr glm::vec3 kSediment{0.25f, 0.23f, 0.17f};
constexpr glm::vec3 kWindowDark{0.01f, 0.012f, 0.012f};
constexpr float kGrowthOnTop = 0.55f;    // growth on upward-facing surfaces
constexpr float kGrowthNoise = 0.9f;     // patchiness of the growth
constexpr float kSedimentHeight = 0.6f;  // sediment creeps this high up the hull
constexpr float kSiltOnTop = 0.5f;       // silt cover on upward-facing surfaces
constexpr float kInteriorShade = 0.6f;   // inside the hull: less light, less growth
constexpr float kSeamRust = 0.45f;       // rust bleeding from plate seams

// ---- Seeded randomness ----

inline std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    double uniform() { return double(splitmix64(state_) >> 11) * 0x1.0p-53; }  // [0, 1)
    double range(double low, double high) { return low + (high - low) * uniform(); }
    bool chance(double p) { return uniform() < p; }

private:
    std::uint64_t state_;
};

// Value noise on the integer lattice, hashed from the seed: smooth, repeatable, in [0, 1].
class Noise {
public:
    explicit Noise(std::uint64_t seed) : seed_(seed) {}

    double value(glm::dvec3 p) const {
        const glm::dvec3 cell = glm::floor(p);
        const glm::dvec3 f = p - cell;
        const glm::dvec3 w = f * f * (3.0 - 2.0 * f);
        double result = 0.0;
        for (int corner = 0; corner < 8; ++corner) {
            const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
            const double weight =
                (dx ? w.x : 1.0 - w.x) * (dy ? w.y : 1.0 - w.y) * (dz ? w.z : 1.0 - w.z);
            result += weight * lattice(std::int64_t(cell.x) + dx, std::int64_t(cell.y) + dy,
                                       std::int64_t(cell.z) + dz);
        }
        return result;
    }

    // Fractal sum of octaves, still in [0, 1].
    double fbm(glm::dvec3 p, int octaves) const {
        double sum = 0.0, amplitude = 0.5, total = 0.0;
        for (int i = 0; i < octaves; ++i) {
            sum += amplitude * value(p + double(i) * 17.31);
            total += amplitude;
            amplitude *= 0.5;
            p *= 2.03;
        }
        return sum / total;
    }

private:
    double lattice(std::int64_t x, std::int64_t y, std::int64_t z) const {
        std::uint64_t state = seed_ ^ (std::uint64_t(x) * 0x8CB92BA72F3D8DD7ull) ^
                              (std::uint64_t(y) * 0xD6E8FEB86659FD93ull) ^
                              (std::uint64_t(z) * 0xA0761D6478BD642Full);
        return double(splitmix64(state) >> 11) * 0x1.0p-53;
    }

    std::uint64_t seed_;
};

inline double smoothstep(double edge0, double edge1, double x) {
    const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

// ---- Weathering ----

enum class Surface {
    Outside,   // exposed steel: rust, paint remnants, growth on top
    Interior,  // inside the hull and under the deck: darker, less growth
    Window,    // openings that read as dark holes
};

// Colour from position and normal only, so every piece of the wreck weathers alike.
class Weathering {
public:
    explicit Weathering(std::uint64_t seed)
        : rust_(seed ^ 0x5275737400000001ull),
          streaks_(seed ^ 0x5275737400000002ull),
          growth_(seed ^ 0x4772777400000003ull),
          paint_(seed ^ 0x5061696e00000004ull),
          grain_(seed ^ 0x4772616e00000005ull) {}

    glm::vec3 colour(const glm::dvec3& p, const glm::dvec3& n, Surface surface,
                     double seam = 0.0) const {
        if (surface == Surface::Window) return kWindowDark;
        const double up = n.y;
        const double rustAmount = smoothstep(0.35, 0.7, rust_.fbm(p * 0.45, 4));
        glm::dvec3 c = glm::mix(glm::dvec3(kDarkSteel), glm::dvec3(kRustBrown), rustAmount);
        // Rust runs down the sides in streaks: noise stretched vertically.
        const double streak = streaks_.fbm({p.x * 1.7, p.y * 0.22, p.z * 1.7}, 3);
        c = glm::mix(c, glm::dvec3(kRustOrange), 0.85 * smoothstep(0.5, 0.72, streak));
        c = glm::mix(c, glm::dvec3(kRustOrange) * 0.8, kSeamRust * seam);
        const double paint = smoothstep(0.62, 0.74, paint_.fbm(p * 0.7, 3));
        c = glm::mix(c, glm::dvec3(kPaintGrey), 0.75 * paint);

        double growth = kGrowthOnTop * std::max(up, 0.0) +
                        kGrowthNoise * (growth_.fbm(p * 0.35, 4) - 0.5) + 0.12;
        if (surface == Surface::Interior) growth *= 0.4;
        growth = std::clamp(growth, 0.0, 0.9);
        const double olive = growth_.value(p * 0.9 + 40.0);
        const glm::dvec3 algae =
            glm::mix(glm::dvec3(kGrowthGreen), glm::dvec3(kGrowthOlive), olive);
        c = glm::mix(c, algae, growth);

        // Silt settles on whatever faces up, and banks against the hull near the seabed.
        const double silt =
            smoothstep(0.6, 0.95, up) * smoothstep(0.4, 0.7, growth_.fbm(p * 0.6 + 11.0, 3));
        c = glm::mix(c, glm::dvec3(kSediment), kSiltOnTop * silt);
        const double low = 1.0 - smoothstep(0.0, kSedimentHeight, p.y);
        c = glm::mix(c, glm::dvec3(kSediment) * 0.8, 0.4 * low);

        if (surface == Surface::Interior) c *= kInteriorShade;
        c *= 0.82 + 0.36 * grain_.value(p * 6.0);  // fine mottling
        return glm::vec3(glm::clamp(c, 0.0, 1.0));
    }

private:
    Noise rust_, streaks_, growth_, paint_, grain_;
};

// ---- Mesh building ----

// An orientation and origin: columns of `axes` are the local x, y, z directions.
struct Placement {
    glm::dvec3 origin{0.0};
    glm::dmat3 axes{1.0};

    glm::dvec3 point(const glm::dvec3& local) const { return origin + axes * local; }
};

inline glm::dmat3 rotationAbout(const glm::dvec3& axis, double degrees) {
    const double a = glm::radians(degrees);
    const glm::dvec3 u = glm::normalize(axis);
    const double c = std::cos(a), s = std::sin(a), t = 1.0 - c;
    // Columns of the Rodrigues rotation matrix.
    return glm::dmat3(
        glm::dvec3(t * u.x * u.x + c, t * u.x * u.y + s * u.z, t * u.x * u.z - s * u.y),
        glm::dvec3(t * u.x * u.y - s * u.z, t * u.y * u.y + c, t * u.y * u.z + s * u.x),
        glm::dvec3(t * u.x * u.z + s * u.y, t * u.y * u.z - s * u.x, t * u.z * u.z + c));
}

// Sides of a plate panel with no neighbouring panel (MeshBuilder::panel closes them).
constexpr int kOpenUMin = 1, kOpenUMax = 2, kOpenVMin = 4, kOpenVMax = 8;

class MeshBuilder {
public:
    explicit MeshBuilder(const Weathering& weathering) : weathering_(weathering) {}

    std::uint32_t vertex(const glm::dvec3& p, const glm::dvec3& n, Surface surface,
                         double seam = 0.0) {
        positions_.push_back(glm::vec3(p));
        normals_.push_back(glm::vec3(glm::normalize(n)));
        colours_.push_back(weathering_.colour(p, n, surface, seam));
        return std::uint32_t(positions_.size() - 1);
    }

    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        indices_.insert(indices_.end(), {a, b, c});
    }

    // A flat quad; corners counter-clockwise seen from the side its normal points to.
    void quad(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d,
              Surface surface) {
        const glm::dvec3 n = glm::cross(c - a, d - b);
        if (glm::length(n) < 1e-12) return;
        const std::uint32_t ia = vertex(a, n, surface), ib = vertex(b, n, surface),
                            ic = vertex(c, n, surface), id = vertex(d, n, surface);
        triangle(ia, ib, ic);
        triangle(ia, ic, id);
    }

    // A box of half extents `half` in the placement's frame; every face flat and outward.
    void box(const Placement& at, const glm::dvec3& half, Surface surface = Surface::Outside) {
        auto corner = [&](int sx, int sy, int sz) {
            return at.point({sx * half.x, sy * half.y, sz * half.z});
        };
        quad(corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1), corner(1, -1, 1), surface);
        quad(corner(-1, -1, 1), corner(-1, 1, 1), corner(-1, 1, -1), corner(-1, -1, -1), surface);
        quad(corner(-1, 1, -1), corner(-1, 1, 1), corner(1, 1, 1), corner(1, 1, -1), surface);
        quad(corner(-1, -1, 1), corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1), surface);
        quad(corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1), surface);
        quad(corner(1, -1, -1), corner(-1, -1, -1), corner(-1, 1, -1), corner(1, 1, -1), surface);
    }

    // A box spanning from `from` to `to` (its local x), with cross-section 2*halfUp x 2*halfSide;
    // `upHint` fixes the roll.
    void beam(const glm::dvec3& from, const glm::dvec3& to, double halfUp, double halfSide,
              const glm::dvec3& upHint, Surface surface = Surface::Outside) {
        const glm::dvec3 along = to - from;
        const double length = glm::length(along);
        if (length < 1e-9) return;
        const glm::dvec3 x = along / length;
        glm::dvec3 z = glm::cross(x, upHint);
        if (glm::length(z) < 1e-9) {
            z = glm::cross(x, std::fabs(x.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0));
        }
        z = glm::normalize(z);
        const glm::dvec3 y = glm::cross(z, x);
        box({0.5 * (from + to), glm::dmat3(x, y, z)}, {0.5 * length, halfUp, halfSide}, surface);
    }

    // A capped cylinder along the placement's local y, centred on its origin.
    void cylinder(const Placement& at, double radius, double height, int sides,
                  Surface surface = Surface::Outside) {
        const double h = 0.5 * height;
        for (int i = 0; i < sides; ++i) {
            const double a0 = glm::two_pi<double>() * i / sides;
            const double a1 = glm::two_pi<double>() * (i + 1) / sides;
            const glm::dvec3 r0{radius * std::cos(a0), 0.0, -radius * std::sin(a0)};
            const glm::dvec3 r1{radius * std::cos(a1), 0.0, -radius * std::sin(a1)};
            const glm::dvec3 up{0.0, h, 0.0};
            quad(at.point(r0 - up), at.point(r1 - up), at.point(r1 + up), at.point(r0 + up),
                 surface);
            // Caps as fans of flat triangles.
            const glm::dvec3 top = at.point(up), bottom = at.point(-up);
            const glm::dvec3 nTop = at.axes * glm::dvec3(0, 1, 0);
            std::uint32_t t0 = vertex(top, nTop, surface),
                          t1 = vertex(at.point(r0 + up), nTop, surface),
                          t2 = vertex(at.point(r1 + up), nTop, surface);
            triangle(t0, t1, t2);
            std::uint32_t b0 = vertex(bottom, -nTop, surface),
                          b1 = vertex(at.point(r1 - up), -nTop, surface),
                          b2 = vertex(at.point(r0 - up), -nTop, surface);
            triangle(b0, b1, b2);
        }
    }

    // A curved plate panel: `surfaceAt(u, v)` for u, v in [0, 1] gives the outside surface and
    // its outward normal direction is cross(dP/du, dP/dv) (or the opposite when `flip`).
    // Vertices are shared inside the panel (smooth dents) and not with neighbours (seams show).
    // The inside face is the same sheet moved in by the plate thickness. `keep(u, v)` drops
    // cells where plating is missing.
    void panel(const std::function<glm::dvec3(double, double)>& surfaceAt, int cellsU, int cellsV,
               bool flip, Surface outside, Surface inside,
               const std::function<bool(double, double)>& keep, int openEdges = 0) {
        const int nu = cellsU + 1, nv = cellsV + 1;
        std::vector<glm::dvec3> points(std::size_t(nu) * nv);
        for (int j = 0; j < nv; ++j) {
            for (int i = 0; i < nu; ++i) {
                points[std::size_t(j) * nu + i] = surfaceAt(double(i) / cellsU, double(j) / cellsV);
            }
        }
        auto at = [&](int i, int j) { return points[std::size_t(j) * nu + i]; };
        std::vector<glm::dvec3> normals(points.size());
        for (int j = 0; j < nv; ++j) {
            for (int i = 0; i < nu; ++i) {
                const glm::dvec3 du = at(std::min(i + 1, cellsU), j) - at(std::max(i - 1, 0), j);
                const glm::dvec3 dv = at(i, std::min(j + 1, cellsV)) - at(i, std::max(j - 1, 0));
                glm::dvec3 n = glm::cross(du, dv);
                if (flip) n = -n;
                normals[std::size_t(j) * nu + i] =
                    glm::length(n) > 1e-12 ? glm::normalize(n) : glm::dvec3(0, 1, 0);
            }
        }
        auto cellKept = [&](int i, int j) {
            if (i < 0 || i >= cellsU || j < 0 || j >= cellsV) {
                // Beyond the panel: a neighbouring panel, unless this edge is open; `keep`
                // extrapolates, so a torn neighbour is seen as missing.
                const bool open = (i < 0 && (openEdges & kOpenUMin)) ||
                                  (i >= cellsU && (openEdges & kOpenUMax)) ||
                                  (j < 0 && (openEdges & kOpenVMin)) ||
                                  (j >= cellsV && (openEdges & kOpenVMax));
                if (open) return false;
            }
            return keep((i + 0.5) / cellsU, (j + 0.5) / cellsV);
        };
        std::vector<char> kept(std::size_t(cellsU) * cellsV);
        for (int j = 0; j < cellsV; ++j) {
            for (int i = 0; i < cellsU; ++i) kept[std::size_t(j) * cellsU + i] = cellKept(i, j);
        }
        auto isKept = [&](int i, int j) { return kept[std::size_t(j) * cellsU + i] != 0; };

        for (int side = 0; side < 2; ++side) {
            const bool inner = side == 1;
            const double offset = inner ? -kPlateThickness : 0.0;
            constexpr std::uint32_t kNone = ~0u;
            std::vector<std::uint32_t> ids(points.size(), kNone);
            // Vertices only for grid points that a kept cell uses.
            auto id = [&](int i, int j) {
                const std::size_t k = std::size_t(j) * nu + i;
                if (ids[k] == kNone) {
                    const double seam =
                        (i == 0 || i == cellsU || j == 0 || j == cellsV) ? 1.0 : 0.0;
                    const glm::dvec3 n = inner ? -normals[k] : normals[k];
                    ids[k] =
                        vertex(points[k] + offset * normals[k], n, inner ? inside : outside, seam);
                }
                return ids[k];
            };
            for (int j = 0; j < cellsV; ++j) {
                for (int i = 0; i < cellsU; ++i) {
                    if (!isKept(i, j)) continue;
                    const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1),
                                        d = id(i, j + 1);
                    if (flip != inner) {
                        triangle(a, c, b);
                        triangle(a, d, c);
                    } else {
                        triangle(a, b, c);
                        triangle(a, c, d);
                    }
                }
            }
        }

        // The plate's cut edge wherever a kept cell borders a missing one, so torn plating
        // shows its thickness instead of a view between the two faces.
        auto edgeStrip = [&](int i0, int j0, int i1, int j1, const glm::dvec3& cellCentre) {
            const std::size_t k0 = std::size_t(j0) * nu + i0, k1 = std::size_t(j1) * nu + i1;
            const glm::dvec3 a = points[k0], b = points[k1];
            const glm::dvec3 c = b - kPlateThickness * normals[k1];
            const glm::dvec3 d = a - kPlateThickness * normals[k0];
            quadFacing(a, b, c, d, 0.5 * (a + b) - cellCentre, outside);
        };
        for (int j = 0; j < cellsV; ++j) {
            for (int i = 0; i < cellsU; ++i) {
                if (!isKept(i, j)) continue;
                const glm::dvec3 centre =
                    0.25 *
                    (points[std::size_t(j) * nu + i] + points[std::size_t(j) * nu + i + 1] +
                     points[std::size_t(j + 1) * nu + i] + points[std::size_t(j + 1) * nu + i + 1]);
                auto neighbourKept = [&](int ni, int nj) {
                    if (ni >= 0 && ni < cellsU && nj >= 0 && nj < cellsV) return isKept(ni, nj);
                    return cellKept(ni, nj);
                };
                if (!neighbourKept(i - 1, j)) edgeStrip(i, j, i, j + 1, centre);
                if (!neighbourKept(i + 1, j)) edgeStrip(i + 1, j, i + 1, j + 1, centre);
                if (!neighbourKept(i, j - 1)) edgeStrip(i, j, i + 1, j, centre);
                if (!neighbourKept(i, j + 1)) edgeStrip(i, j + 1, i + 1, j + 1, centre);
            }
        }
    }

    // A flat quad whose normal points to the `outward` side, whatever the corner order.
    void quadFacing(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                    const glm::dvec3& d, const glm::dvec3& outward, Surface surface) {
        if (glm::dot(glm::cross(c - a, d - b), outward) >= 0.0) {
            quad(a, b, c, d, surface);
        } else {
            quad(d, c, b, a, surface);
        }
    }

    const std::vector<glm::vec3>& positions() const { return positions_; }
    const std::vector<glm::vec3>& normals() const { return normals_; }
    const std::vector<glm::vec3>& colours() const { return colours_; }
    const std::vector<std::uint32_t>& indices() const { return indices_; }

private:
    const Weathering& weathering_;
    std::vector<glm::vec3> positions_;
    std::vector<glm::vec3> normals_;
    std::vector<glm::vec3> colours_;
    std::vector<std::uint32_t> indices_;
};

// Writes the mesh as one binary glTF (wreck_glb.cpp); false when the file cannot be written.
bool writeGlb(const MeshBuilder& mesh, std::uint64_t seed, const std::string& file);

}  // namespace wreckgen
