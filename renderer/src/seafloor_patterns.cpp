#include "seafloor_patterns.h"

#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/constants.hpp>

#include "procedural.h"

namespace flypath {

namespace {
// Salts that give each pattern its own random stream from the one scene seed.
constexpr std::uint64_t kSandSalt = 0x73616E64ull;
constexpr std::uint64_t kCausticSalt = 0x636175737469ull;
constexpr int kCausticTileSize = 256;  // tile sizes must be powers of two
constexpr int kCausticCellsPerTile = 6;
constexpr int kSandTileSize = 256;
constexpr double kSandTileWorldSize = 64.0;  // scene units per sand tile (times scale)
constexpr double kRippleAngle = 0.4;         // radians from +x: the ripples run across it
}  // namespace

void SeafloorPatterns::Tile::build(int tileSize, std::vector<glm::vec2> texels) {
    size = tileSize;
    std::vector<std::vector<glm::vec2>> levels;
    levels.push_back(std::move(texels));
    // Each level averages 2x2 texels of the one below: an exact box filter, periodic as the
    // tile is.
    for (int side = tileSize / 2; side >= 1; side /= 2) {
        const std::vector<glm::vec2>& below = levels.back();
        const int from = side * 2;
        std::vector<glm::vec2> level(std::size_t(side) * side);
        for (int y = 0; y < side; ++y) {
            for (int x = 0; x < side; ++x) {
                const std::size_t a = std::size_t(2 * y) * from + 2 * x, b = a + from;
                level[std::size_t(y) * side + x] =
                    0.25f * ((below[a] + below[a + 1]) + (below[b] + below[b + 1]));
            }
        }
        levels.push_back(std::move(level));
    }
    padded.clear();
    for (std::size_t l = 0; l < levels.size(); ++l) {
        const int side = tileSize >> l, stride = side + 1;
        std::vector<glm::vec2> rows(std::size_t(stride) * stride);
        for (int y = 0; y < stride; ++y) {
            for (int x = 0; x < stride; ++x) {
                rows[std::size_t(y) * stride + x] =
                    levels[l][std::size_t(y % side) * side + std::size_t(x % side)];
            }
        }
        padded.push_back(std::move(rows));
    }
}

FLYPATH_INLINE_LANES void SeafloorPatterns::Tile::bilinear(fastmath::i8 level, fastmath::f8 u,
                                                           fastmath::f8 v, fastmath::f8& outX,
                                                           fastmath::f8& outY) const {
    using namespace fastmath;
    // Sizes are powers of two, so wrapping is a mask.
    const i8 side = splati(size) >> level;
    const f8 sideF = toFloat(side);
    const f8 x = u * sideF - splat(0.5f), y = v * sideF - splat(0.5f);
    const i8 ix = floorToInt(x), iy = floorToInt(y);
    const f8 tx = x - toFloat(ix), ty = y - toFloat(iy);
    const i8 mask = side - 1;
    // Texel (x0, y0) and its right neighbour, and the two below them, in the padded level.
    const i8 stride = side + 1;
    alignas(32) std::int32_t first[kLanes], rowStep[kLanes], levelOf[kLanes];
    const i8 index = (iy & mask) * stride + (ix & mask);
    std::memcpy(first, &index, sizeof first);
    std::memcpy(rowStep, &stride, sizeof rowStep);
    std::memcpy(levelOf, &level, sizeof levelOf);
    __m128 corners[8][2];  // [4 row + component][lane group]
    __m128 rows[2][kLanes];
    for (int lane = 0; lane < kLanes; ++lane) {
        const float* top =
            reinterpret_cast<const float*>(padded[std::size_t(levelOf[lane])].data() + first[lane]);
        rows[0][lane] = _mm_loadu_ps(top);
        rows[1][lane] = _mm_loadu_ps(top + 2 * rowStep[lane]);
    }
    // Lanes to components: after the transpose, corners[4 r + k][g] holds component k
    // (c0.x, c0.y, c1.x, c1.y) of row r for lanes 4 g .. 4 g + 3.
    for (int r = 0; r < 2; ++r) {
        for (int g = 0; g < 2; ++g) {
            __m128 a = rows[r][4 * g], b = rows[r][4 * g + 1], c = rows[r][4 * g + 2],
                   d = rows[r][4 * g + 3];
            _MM_TRANSPOSE4_PS(a, b, c, d);
            corners[4 * r + 0][g] = a;
            corners[4 * r + 1][g] = b;
            corners[4 * r + 2][g] = c;
            corners[4 * r + 3][g] = d;
        }
    }
    const auto component = [&](int k) FLYPATH_INLINE_LAMBDA {
        f8 lanes;
        std::memcpy(&lanes, corners[k], sizeof lanes);
        return lanes;
    };
    const auto lerp = [](f8 a, f8 b, f8 t) FLYPATH_INLINE_LAMBDA { return a + (b - a) * t; };
    outX = lerp(lerp(component(0), component(2), tx), lerp(component(4), component(6), tx), ty);
    outY = lerp(lerp(component(1), component(3), tx), lerp(component(5), component(7), tx), ty);
}

FLYPATH_INLINE_LANES void SeafloorPatterns::Tile::sample(fastmath::f8 u, fastmath::f8 v,
                                                         fastmath::f8 lod, fastmath::f8& outX,
                                                         fastmath::f8& outY) const {
    using namespace fastmath;
    const int top = int(padded.size()) - 1;
    // Level 0 up to one texel (NaN included), trilinear between the two levels around lod
    // above it, the coarsest level beyond.
    lod = min(max(lod, splat(0.0f)), splat(float(top)));
    const i8 lower = __builtin_convertvector(lod, i8);
    const f8 t = lod - toFloat(lower);
    bilinear(lower, u, v, outX, outY);
    bool blend = false;
    for (int lane = 0; lane < kLanes; ++lane) blend |= t[lane] > 0.0f;
    if (!blend) return;
    const i8 upper = lower - (lower < splati(top));  // true is -1; the top level stays
    f8 x, y;
    bilinear(upper, u, v, x, y);
    outX += (x - outX) * t;
    outY += (y - outY) * t;
}

SeafloorPatterns::SeafloorPatterns(const UnderwaterSettings& water, std::uint64_t seed,
                                   double scale)
    : water_(water), seed_(seed), scale_(scale) {
    bakeTiles();
}

void SeafloorPatterns::bakeTiles() {
    // Caustics: bright thin lines along the edges of a periodic Voronoi diagram (F2 - F1 small).
    std::vector<glm::vec2> caustic(std::size_t(kCausticTileSize) * kCausticTileSize);
    const int cells = kCausticCellsPerTile;
    std::vector<glm::dvec2> points(std::size_t(cells) * cells);
    for (int j = 0; j < cells; ++j) {
        for (int i = 0; i < cells; ++i) {
            const std::uint64_t h = procedural::hash(seed_ ^ kCausticSalt, i, j);
            points[std::size_t(j) * cells + i] = {
                i + 0.15 + 0.7 * procedural::unit(h),
                j + 0.15 + 0.7 * procedural::unit(procedural::mix64(h))};
        }
    }
    for (int y = 0; y < kCausticTileSize; ++y) {
        for (int x = 0; x < kCausticTileSize; ++x) {
            const glm::dvec2 p{(x + 0.5) * cells / kCausticTileSize,
                               (y + 0.5) * cells / kCausticTileSize};
            double f1 = 1e9, f2 = 1e9;
            const int ci = int(p.x), cj = int(p.y);
            for (int dj = -1; dj <= 1; ++dj) {
                for (int di = -1; di <= 1; ++di) {
                    const int i = ci + di, j = cj + dj;
                    const int wi = (i + cells) % cells, wj = (j + cells) % cells;
                    const glm::dvec2 q =
                        points[std::size_t(wj) * cells + wi] + glm::dvec2(i - wi, j - wj);
                    const double d = glm::length(p - q);
                    if (d < f1) {
                        f2 = f1;
                        f1 = d;
                    } else if (d < f2) {
                        f2 = d;
                    }
                }
            }
            const double edge = f2 - f1;
            // The line's brightness and its square root: the caustics multiply the roots of
            // two layers, and the mean of a product of independent layers is the product of
            // their means, so both filter as averages.
            const double value = std::exp(-edge * edge * 60.0);
            caustic[std::size_t(y) * kCausticTileSize + x] =
                glm::vec2(float(value), float(std::sqrt(value)));
        }
    }
    causticTile_.build(kCausticTileSize, std::move(caustic));
    // Sand: soft patches, periodic so the tile repeats without a seam.
    std::vector<glm::vec2> sand(std::size_t(kSandTileSize) * kSandTileSize);
    const std::uint64_t sandSeed = seed_ ^ kSandSalt;
    for (int y = 0; y < kSandTileSize; ++y) {
        for (int x = 0; x < kSandTileSize; ++x) {
            const double u = double(x) / kSandTileSize, v = double(y) / kSandTileSize;
            // Blend of the noise and its wrapped copies makes it periodic.
            auto n = [&](double a, double b) {
                return procedural::fbm2(sandSeed, a * 16, b * 16, 3);
            };
            const double value = (1 - u) * (1 - v) * n(u, v) + u * (1 - v) * n(u - 1, v) +
                                 (1 - u) * v * n(u, v - 1) + u * v * n(u - 1, v - 1);
            sand[std::size_t(y) * kSandTileSize + x].x = float(value);
        }
    }
    constexpr int half = kSandTileSize / 2;
    for (int y = 0; y < kSandTileSize; ++y) {
        for (int x = 0; x < kSandTileSize; ++x) {
            const int sx = (x + half) % kSandTileSize, sy = (y + half) % kSandTileSize;
            sand[std::size_t(y) * kSandTileSize + x].y =
                sand[std::size_t(sy) * kSandTileSize + sx].x;
        }
    }
    sandTile_.build(kSandTileSize, std::move(sand));
    rippleCos_ = std::cos(kRippleAngle);
    rippleSin_ = std::sin(kRippleAngle);
}

double SeafloorPatterns::caustics(double x, double z, double t, double footprint) const {
    double out = 0.0;
    caustics(&x, &z, t, &footprint, 1, &out);
    return out;
}

GroundMaterial SeafloorPatterns::sand(double x, double z, const glm::dvec3& normal,
                                      const glm::dvec3& stepX, const glm::dvec3& stepY,
                                      double footprint) const {
    const GroundPoint query{x, z, normal, stepX, stepY, footprint};
    GroundMaterial out;
    sand(&query, 1, &out);
    return out;
}

namespace {
// A footprint of `texels` level-0 texels as a level of detail (0 up to one texel).
FLYPATH_INLINE_LANES fastmath::f8 levelOfDetail(fastmath::f8 texels) {
    using namespace fastmath;
    return select(texels > splat(1.0f), fastmath::log2(texels), splat(0.0f));
}
}  // namespace

FLYPATH_SIMD_CLONES void SeafloorPatterns::caustics(const double* x, const double* z, double t,
                                                    const double* footprint, int count,
                                                    double* out) const {
    using namespace fastmath;
    alignas(32) float xs[kLanes] = {}, zs[kLanes] = {}, fs[kLanes] = {};
    for (int lane = 0; lane < count; ++lane) {
        xs[lane] = float(x[lane]);
        zs[lane] = float(z[lane]);
        fs[lane] = float(footprint[lane]);
    }
    const f8 X = load8(xs), Z = load8(zs);
    const double scale = water_.causticsScale * scale_ * kCausticCellsPerTile;
    const float inverse = float(1.0 / scale), across = float(1.0 / (1.37 * scale));
    const double speed = water_.causticsSpeed * 0.05;
    // The second layer is 1.37 times larger: its footprint is log2(1.37) levels finer.
    const f8 lod = levelOfDetail(load8(fs) * splat(inverse * kCausticTileSize));
    constexpr float kLog2Of137 = 0.45417589f;
    // Two layers drifting across each other: their product flickers like real caustics.
    f8 ax, ay, bx, by;
    causticTile_.sample(X * splat(inverse) + splat(float(speed * t)),
                        Z * splat(inverse) + splat(float(0.6 * speed * t)), lod, ax, ay);
    causticTile_.sample(Z * splat(-across) + splat(float(0.8 * speed * t)),
                        X * splat(across) - splat(float(speed * t)), lod - splat(kLog2Of137), bx,
                        by);
    const f8 network = ay * by + splat(0.25f) * (ax + bx);
    const f8 light = splat(1.0f) +
                     splat(float(water_.causticsStrength)) * (splat(1.6f) * network - splat(0.45f));
    for (int lane = 0; lane < count; ++lane) out[lane] = double(light[lane]);
}

// Grains: one hash per small cell, of mean 0, faded under a footprint of many cells by about the
// share of it one cell covers (the weight that minimises one cell's expected error against the
// footprint's average).
FLYPATH_INLINE_LANES fastmath::f8 SeafloorPatterns::grainTerm(fastmath::f8 X, fastmath::f8 Z,
                                                              fastmath::f8 footprint,
                                                              int count) const {
    using namespace fastmath;
    const float inverseCell = float(1.0 / (0.3 * scale_));
    const f8 cells = footprint * splat(inverseCell);
    const f8 grain = splat(1.0f) / (splat(1.0f) + cells * cells);
    const i8 cellX = floorToInt(X * splat(inverseCell)), cellZ = floorToInt(Z * splat(inverseCell));
    alignas(32) float speckles[kLanes] = {};
    for (int lane = 0; lane < count; ++lane) {
        speckles[lane] = float(
            procedural::unit(procedural::hash(seed_ ^ kSandSalt, cellX[lane], cellZ[lane])) - 0.5);
    }
    return splat(0.08f) * grain * load8(speckles);
}

FLYPATH_SIMD_CLONES void SeafloorPatterns::sand(const GroundPoint* queries, int count,
                                                GroundMaterial* out) const {
    using namespace fastmath;
    alignas(32) float q[10][kLanes] = {};
    for (int lane = 0; lane < count; ++lane) {
        const GroundPoint& s = queries[lane];
        const double values[10] = {s.x,       s.z,       s.normal.x, s.normal.y, s.normal.z,
                                   s.stepX.x, s.stepX.z, s.stepY.x,  s.stepY.z,  s.footprint};
        for (int k = 0; k < 10; ++k) q[k][lane] = float(values[k]);
    }
    const f8 X = load8(q[0]), Z = load8(q[1]);
    const f8 nx = load8(q[2]), ny = load8(q[3]), nz = load8(q[4]);
    const f8 footprint = load8(q[9]);

    const float inverseWorld = float(1.0 / (kSandTileWorldSize * scale_));
    f8 patchX, patchY;
    sandTile_.sample(X * splat(inverseWorld), Z * splat(inverseWorld),
                     levelOfDetail(footprint * splat(inverseWorld * kSandTileSize)), patchX,
                     patchY);
    const f8 mixing = min(
        max(splat(0.55f) + splat(0.6f) * patchX + grainTerm(X, Z, footprint, count), splat(0.0f)),
        splat(1.0f));
    constexpr float light[3] = {0.56f, 0.50f, 0.39f}, dark[3] = {0.36f, 0.33f, 0.27f};
    f8 albedo[3];
    for (int c = 0; c < 3; ++c) albedo[c] = splat(dark[c]) + splat(light[c] - dark[c]) * mixing;

    const float k = float(glm::two_pi<double>() / (water_.rippleWavelength * scale_));
    const f8 rc = splat(float(rippleCos_)), rs = splat(float(rippleSin_));
    // Ripples run across the current; the large sand patches bend their crests a little.
    const f8 phase = splat(k) * (X * rc + Z * rs) + splat(3.0f) * patchY;
    // Asymmetric ripples (steep lee side) read as sand rather than a sine wave: the slope
    // goes as c (1 + c / 2) = c + 1/4 + cos(2 phase) / 4 with c = cos(phase).
    const f8 c = fastmath::cos(phase);
    // Averaged over the footprint's parallelogram (the phase grows by 2 halfA and 2 halfB along
    // its sides), a wave cos(phase) keeps sinc(halfA) sinc(halfB) of itself; g1 is a rational
    // stand-in that agrees with it to second order and has no lobes to alias (the second
    // harmonic has four times the variance). Clamped where the wave is long gone, so that the
    // squares below stay finite.
    const auto half = [&](f8 x, f8 z) FLYPATH_INLINE_LAMBDA {
        return min(max(splat(0.5f * k) * (rc * x + rs * z), splat(-4096.0f)), splat(4096.0f));
    };
    const f8 halfA = half(load8(q[5]), load8(q[6])), halfB = half(load8(q[7]), load8(q[8]));
    const f8 q6 = (halfA * halfA + halfB * halfB) * splat(1.0f / 6.0f);
    const f8 g1 = splat(1.0f) / (splat(1.0f) + q6 * (splat(1.0f) + splat(0.5f) * q6));
    const f8 g1sq = g1 * g1;
    const f8 g2 = g1sq * g1sq;
    const f8 cos2 = splat(2.0f) * c * c - splat(1.0f);
    const f8 shape = g1 * c + splat(0.25f) + splat(0.25f) * g2 * cos2;
    const float amplitude = float(water_.rippleAmplitude * scale_) * k;  // the largest slope
    const f8 slope = splat(amplitude) * shape;
    // The slopes the filter took out vary over the footprint by about (their variance, the
    // second harmonic's averaged over its phase) amplitude^2 ((1 - g1^2 + cos2 (g2 - g1^2)) / 2
    // + (1 - g2^2) / 32). Lighting goes as n.l / |n| with n = (n0 - slope w), so on average as
    // n.l / sqrt(|n|^2 + variance): the filtered normal is divided by that length.
    const f8 variance = splat(amplitude * amplitude) *
                        (splat(0.5f) * (splat(1.0f) - g1 * g1 + cos2 * (g2 - g1 * g1)) +
                         splat(1.0f / 32.0f) * (splat(1.0f) - g2 * g2));
    const f8 bx = nx - slope * rc, by = ny, bz = nz - slope * rs;
    const f8 inverseLength =
        splat(1.0f) / fastmath::sqrt(bx * bx + by * by + bz * bz + max(variance, splat(0.0f)));
    for (int lane = 0; lane < count; ++lane) {
        out[lane].albedo = {albedo[0][lane], albedo[1][lane], albedo[2][lane]};
        out[lane].normal = {bx[lane] * inverseLength[lane], by[lane] * inverseLength[lane],
                            bz[lane] * inverseLength[lane]};
    }
}

}  // namespace flypath
