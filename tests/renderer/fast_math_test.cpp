// The eight-lane libm stand-ins of the shading path against libm.
#include "fast_math.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flypath {
namespace {

TEST(FastMath, EightLaneCosineLogAndFloor) {
    using namespace fastmath;
    double cosError = 0.0, logError = 0.0;
    for (int i = 1; i < 20000; ++i) {
        const f8 x = splat(float(i) * 0.0917f) * f8{1, -1, 0.5f, -0.25f, 2, -3, 0.01f, 4};
        const f8 c = fastmath::cos(x);
        const f8 positive =
            splat(float(i) * 0.0137f) * f8{1, 0.5f, 0.01f, 1e-3f, 2, 3, 1e-4f, 1e3f};
        const f8 l = fastmath::log2(positive);
        for (int k = 0; k < 8; ++k) {
            cosError = std::max(cosError, std::abs(double(c[k]) - std::cos(double(x[k]))));
            logError = std::max(logError, std::abs(double(l[k]) - std::log2(double(positive[k]))));
        }
    }
    EXPECT_LT(cosError, 5e-7);  // |x| up to 7300 rad, float arguments
    EXPECT_LT(logError, 2e-6);
    const i8 floors = floorToInt(f8{-1.5f, -0.5f, 0.5f, 1.5f, -2.0f, 2.0f, -0.0f, 3.999f});
    const int expected[8] = {-2, -1, 0, 1, -2, 2, 0, 3};
    for (int k = 0; k < 8; ++k) EXPECT_EQ(floors[k], expected[k]) << k;
    // Exact at the quadrant points.
    const f8 quadrants = fastmath::cos(f8{0.0f, float(M_PI / 2), float(M_PI), float(3 * M_PI / 2),
                                          float(-M_PI), 0.0f, 0.0f, 0.0f});
    const float cosines[5] = {1.0f, 0.0f, -1.0f, 0.0f, -1.0f};
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(quadrants[k], cosines[k], 1e-7f) << k;
}

TEST(FastMath, ExponentialMatchesLibmToSinglePrecision) {
    using namespace fastmath;
    double worst = 0.0;
    for (int i = 0; i <= 100000; ++i) {
        const float x = -80.0f + float(i) * 0.0016f;  // [-80, 80]
        const f8 args{x, 0.5f * x, -0.1f * x, 0.0f, -x, 0.01f * x, 0.9f * x, -0.7f * x};
        const f8 out = fastmath::exp(args);
        for (int k = 0; k < 8; ++k) {
            const double reference = std::exp(double(args[k]));
            worst = std::max(worst, std::abs(out[k] - reference) / reference);
        }
        EXPECT_EQ(out[3], 1.0f);
    }
    EXPECT_LT(worst, 5e-6);
    // Beyond the float range it is clamped: tiny or large, never a NaN or an infinity.
    const f8 edges = fastmath::exp(f8{-1000.0f, -200.0f, 1000.0f, 88.0f, 0, 0, 0, 0});
    EXPECT_LT(edges[0], 1e-37f);
    EXPECT_LT(edges[1], 1e-37f);
    EXPECT_TRUE(std::isfinite(edges[2]));
    EXPECT_TRUE(std::isfinite(edges[3]));
}

}  // namespace
}  // namespace flypath
