#include "flypath/core/image.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace flypath {

std::uint8_t linearToSrgb8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    const float srgb =
        linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
    return std::uint8_t(std::lround(srgb * 255.0f));
}

namespace {

// thresholds[k - 1] is the smallest float whose linearToSrgb8 is k (k = 1..255), found by
// bisection over the float values of (0, 1), whose bit patterns are ordered as they are: an
// 8-bit value is then the number of thresholds at or below the float, the exact result of
// linearToSrgb8 without a pow a channel.
struct SrgbThresholds {
    std::array<float, 255> thresholds{};
    SrgbThresholds() {
        for (int k = 1; k <= 255; ++k) {
            std::uint32_t low = 0,
                          high = std::bit_cast<std::uint32_t>(1.0f);  // f(low) < k <= f(high)
            while (high - low > 1) {
                const std::uint32_t middle = low + (high - low) / 2;
                if (linearToSrgb8(std::bit_cast<float>(middle)) >= k) {
                    high = middle;
                } else {
                    low = middle;
                }
            }
            thresholds[std::size_t(k - 1)] = std::bit_cast<float>(high);
        }
        fillBuckets();
    }
    // The value at the start of each bucket of floats that share their top bits (exponent and
    // 9 bits of mantissa), from kFirstBucket (below which every float maps to 0) to 1.0: a
    // bucket is narrower than the steps, so at most one threshold falls inside one (the
    // constructor checks; `steps` is the most) and a lookup is the bucket's start and one
    // comparison, without a branch.
    static constexpr int kBucketShift = 23 - 9;
    static constexpr std::uint32_t kFirstBucket = 0x38000000u >> kBucketShift;  // 2^-15
    static constexpr std::uint32_t kEndBucket = 0x3F800000u >> kBucketShift;    // 1.0
    std::array<std::uint8_t, kEndBucket - kFirstBucket> buckets{};
    // thresholds with a 256th entry above every value below 1.
    std::array<float, 256> above{};
    int steps = 0;
    void fillBuckets() {
        std::copy(thresholds.begin(), thresholds.end(), above.begin());
        above[255] = 2.0f;
        for (std::uint32_t b = kFirstBucket; b < kEndBucket; ++b) {
            const float start = std::bit_cast<float>(b << kBucketShift);
            const float end = std::bit_cast<float>(((b + 1) << kBucketShift) - 1);
            const auto first = std::upper_bound(thresholds.begin(), thresholds.end(), start);
            const auto last = std::upper_bound(thresholds.begin(), thresholds.end(), end);
            buckets[b - kFirstBucket] = std::uint8_t(first - thresholds.begin());
            steps = std::max(steps, int(last - first));
        }
    }
    std::uint8_t operator()(float linear) const {
        if (!(linear > 0.0f)) return 0;  // also NaN
        if (linear >= 1.0f) return 255;
        const std::uint32_t bucket = std::bit_cast<std::uint32_t>(linear) >> kBucketShift;
        if (bucket < kFirstBucket) return 0;
        unsigned value = buckets[bucket - kFirstBucket];
        value += unsigned(linear >= above[value]);
        if (steps > 1) {  // not with these buckets; kept so a change of kBucketShift stays exact
            while (value < 255 && linear >= thresholds[value]) ++value;
        }
        return std::uint8_t(value);
    }
};

const SrgbThresholds& srgbThresholds() {
    static const SrgbThresholds table;
    return table;
}

}  // namespace

std::uint8_t linearToSrgb8Fast(float linear) { return srgbThresholds()(linear); }

std::vector<std::uint8_t> toRgb8(const ImageBuffers& image) {
    std::vector<std::uint8_t> rgb;
    toRgb8(image, rgb);
    return rgb;
}

void toRgb8(const ImageBuffers& image, std::vector<std::uint8_t>& rgb) {
    rgb.assign(image.pixelCount() * 3, 0);
    if (image.color.size() != image.pixelCount() * 4) return;
    toRgb8Rows(image, 0, image.height, rgb.data());
}

void toRgb8Rows(const ImageBuffers& image, int y0, int y1, std::uint8_t* rgb) {
    const SrgbThresholds& srgb = srgbThresholds();
    const std::size_t end = std::size_t(y1) * std::size_t(image.width);
    for (std::size_t i = std::size_t(y0) * std::size_t(image.width); i < end; ++i) {
        for (int c = 0; c < 3; ++c) *rgb++ = srgb(image.color[4 * i + c]);
    }
}

double psnr8(const ImageBuffers& a, const ImageBuffers& b) {
    std::vector<std::uint8_t> x, y;
    toRgb8(a, x);
    toRgb8(b, y);
    if (x.size() != y.size() || x.empty()) return 0.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double d = double(x[i]) - double(y[i]);
        sum += d * d;
    }
    if (sum == 0.0) return std::numeric_limits<double>::infinity();
    return 10.0 * std::log10(255.0 * 255.0 / (sum / double(x.size())));
}

}  // namespace flypath
