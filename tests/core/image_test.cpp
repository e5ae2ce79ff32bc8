// The 8-bit sRGB conversion: the table every image conversion uses gives exactly the bytes of
// the formula, and the PSNR of two buffers.
#include "flypath/core/image.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace flypath {
namespace {

TEST(Srgb8, TableIsTheFormulaAtEveryStepAndBetween) {
    // Around every 8-bit step (where a difference would show) and on a fine sweep of (0, 1).
    for (std::uint32_t bits = 0; bits <= std::bit_cast<std::uint32_t>(1.0f); bits += 997) {
        const float x = std::bit_cast<float>(bits);
        ASSERT_EQ(linearToSrgb8Fast(x), linearToSrgb8(x)) << x;
    }
    for (int k = 1; k <= 255; ++k) {
        // The formula's step from k - 1 to k, found by bisection on the float's bits.
        std::uint32_t low = 0, high = std::bit_cast<std::uint32_t>(1.0f);
        while (high - low > 1) {
            const std::uint32_t middle = low + (high - low) / 2;
            (linearToSrgb8(std::bit_cast<float>(middle)) >= k ? high : low) = middle;
        }
        for (std::uint32_t b = high - 64; b <= high + 64; ++b) {
            const float x = std::bit_cast<float>(b);
            ASSERT_EQ(linearToSrgb8Fast(x), linearToSrgb8(x)) << x;
        }
    }
    for (const float x : {-1.0f, 0.0f, 1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()}) {
        EXPECT_EQ(linearToSrgb8Fast(x), linearToSrgb8(x)) << x;
    }
}

TEST(Srgb8, PsnrOfBuffers) {
    ImageBuffers a;
    a.width = 4;
    a.height = 2;
    a.color.assign(a.pixelCount() * 4, 0.5f);
    ImageBuffers b = a;
    EXPECT_TRUE(std::isinf(psnr8(a, b)));
    // One channel of one pixel 0.5 -> 1.0: sRGB 188 -> 255, a difference of 67 in 24 values.
    b.color[0] = 1.0f;
    const int step = 255 - int(linearToSrgb8(0.5f));
    const double mse = double(step) * step / 24.0;
    EXPECT_NEAR(psnr8(a, b), 10.0 * std::log10(255.0 * 255.0 / mse), 1e-9);
}

}  // namespace
}  // namespace flypath
