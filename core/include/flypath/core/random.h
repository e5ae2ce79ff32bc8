#pragma once
// The planner's random numbers. std:: distributions are not used because their outputs differ
// between standard libraries; this generator and its mappings are fully specified here, so a
// plan depends on the seed and settings only.
#include <cstddef>
#include <cstdint>

namespace flypath {

// SplitMix64 (Steele, Lea, Flood 2014). Each independent use of randomness gets its own stream,
// addressed by (seed, stream), like pbrt's samplers: the numbers an expansion draws never depend
// on how many numbers some other expansion drew.
class Rng {
public:
    explicit Rng(std::uint64_t seed, std::uint64_t stream = 0)
        : state_(mix(seed ^ mix(stream * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull))) {}

    std::uint64_t nextU64() {
        state_ += 0x9E3779B97F4A7C15ull;
        return mix(state_);
    }
    // Uniform in [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }
    // Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
    // Uniform in {0, ..., count - 1}; count must be > 0.
    std::size_t index(std::size_t count) {
        const auto i = static_cast<std::size_t>(uniform01() * static_cast<double>(count));
        return i < count ? i : count - 1;
    }

    static std::uint64_t mix(std::uint64_t z) {
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }

private:
    std::uint64_t state_;
};

}  // namespace flypath
