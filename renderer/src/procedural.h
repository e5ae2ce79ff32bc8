#pragma once
// Deterministic pseudo-random numbers and noise for procedural scenes. Everything is derived
// from integer hashes of a seed and a position or index, never from a thread id or std::
// distributions (whose output differs between standard libraries).
#include <cmath>
#include <cstdint>
#include <glm/glm.hpp>

namespace flypath::procedural {

inline std::uint64_t mix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

inline std::uint64_t hash(std::uint64_t seed, std::int64_t a, std::int64_t b = 0,
                          std::int64_t c = 0) {
    std::uint64_t h = mix64(seed);
    h = mix64(h ^ std::uint64_t(a));
    h = mix64(h ^ std::uint64_t(b) * 0x632BE59BD9B4E019ull);
    return mix64(h ^ std::uint64_t(c) * 0x85157AF5ull);
}

// Uniform in [0, 1).
inline double unit(std::uint64_t h) { return double(h >> 11) * (1.0 / 9007199254740992.0); }

// A small sequential generator (splitmix64) for generation loops.
class Random {
public:
    explicit Random(std::uint64_t seed) : state_(seed) {}
    std::uint64_t next() {
        state_ += 0x9E3779B97F4A7C15ull;
        return mix64(state_);
    }
    double uniform() { return unit(next()); }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

private:
    std::uint64_t state_;
};

inline double smooth(double t) { return t * t * (3.0 - 2.0 * t); }

// Value noise in [-1, 1] on a unit lattice.
inline double valueNoise2(std::uint64_t seed, double x, double y) {
    const double fx = std::floor(x), fy = std::floor(y);
    const auto ix = std::int64_t(fx), iy = std::int64_t(fy);
    const double tx = smooth(x - fx), ty = smooth(y - fy);
    auto v = [&](std::int64_t i, std::int64_t j) { return 2.0 * unit(hash(seed, i, j)) - 1.0; };
    const double a = v(ix, iy), b = v(ix + 1, iy), c = v(ix, iy + 1), d = v(ix + 1, iy + 1);
    return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

inline double valueNoise3(std::uint64_t seed, const glm::dvec3& p) {
    const glm::dvec3 f = glm::floor(p);
    const auto ix = std::int64_t(f.x), iy = std::int64_t(f.y), iz = std::int64_t(f.z);
    const glm::dvec3 t{smooth(p.x - f.x), smooth(p.y - f.y), smooth(p.z - f.z)};
    auto v = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        return 2.0 * unit(hash(seed, i, j, k)) - 1.0;
    };
    auto lerp = [](double a, double b, double s) { return a + (b - a) * s; };
    const double x00 = lerp(v(ix, iy, iz), v(ix + 1, iy, iz), t.x);
    const double x10 = lerp(v(ix, iy + 1, iz), v(ix + 1, iy + 1, iz), t.x);
    const double x01 = lerp(v(ix, iy, iz + 1), v(ix + 1, iy, iz + 1), t.x);
    const double x11 = lerp(v(ix, iy + 1, iz + 1), v(ix + 1, iy + 1, iz + 1), t.x);
    return lerp(lerp(x00, x10, t.y), lerp(x01, x11, t.y), t.z);
}

// Fractal sum of octaves, roughly in [-1, 1].
inline double fbm2(std::uint64_t seed, double x, double y, int octaves) {
    double sum = 0.0, amplitude = 0.5, norm = 0.0;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * valueNoise2(seed + std::uint64_t(o) * 7919, x, y);
        norm += amplitude;
        x *= 2.03;
        y *= 2.03;
        amplitude *= 0.5;
    }
    return sum / norm;
}

inline double fbm3(std::uint64_t seed, glm::dvec3 p, int octaves) {
    double sum = 0.0, amplitude = 0.5, norm = 0.0;
    for (int o = 0; o < octaves; ++o) {
        sum += amplitude * valueNoise3(seed + std::uint64_t(o) * 7919, p);
        norm += amplitude;
        p *= 2.03;
        amplitude *= 0.5;
    }
    return sum / norm;
}

}  // namespace flypath::procedural
