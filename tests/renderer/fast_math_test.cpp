// The eight-lane libm stand-ins of the shading path against libm, and the eight-lane seafloor
// patterns against the same patterns asked for one point at a time.
#include "fast_math.h"

#include <gtest/gtest.h>

#include <cmath>

#include "environment.h"
#include "flypath/assets/scene_file.h"
#include "support/render_support.h"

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

// A packet's seafloor hits shaded together give each lane what it gets alone, whichever
// lanes share the packet and however many there are.
TEST(FastMath, PacketSandAndCausticsAreThePointPatterns) {
    auto settings = loadSceneFile(testing::builtInScene());
    ASSERT_TRUE(settings.ok()) << settings.error().message;
    Environment env(*settings, 1.0);
    std::vector<Environment::SandQuery> queries;
    for (int i = 0; i < 24; ++i) {
        Environment::SandQuery q;
        q.x = -90.0 + 7.3 * i;
        q.z = 40.0 - 5.1 * i;
        q.normal = glm::normalize(glm::dvec3(0.05 * (i % 3), 1.0, -0.03 * (i % 5)));
        q.stepX = glm::dvec3(0.004 * i, 0.001 * i, -0.002 * i);  // a point, then up to ~0.1
        q.stepY = glm::dvec3(-0.01 * i, 0.0, 0.03 * i);          // and up to ~0.7
        q.footprint = 0.011 * i;                                 // of up to four mip levels
        queries.push_back(q);
    }
    for (int count : {1, 3, 8}) {
        for (std::size_t first = 0; first + count <= queries.size(); first += count) {
            Environment::Sand together[Environment::kLanes];
            env.sand(&queries[first], count, together);
            double x[8], z[8], footprint[8], light[8];
            for (int k = 0; k < count; ++k) {
                x[k] = queries[first + k].x;
                z[k] = queries[first + k].z;
                footprint[k] = queries[first + k].footprint;
            }
            env.caustics(x, z, 2.5, footprint, count, light);
            for (int k = 0; k < count; ++k) {
                const Environment::SandQuery& q = queries[first + k];
                const Environment::Sand alone =
                    env.sand(q.x, q.z, q.normal, q.stepX, q.stepY, q.footprint);
                EXPECT_EQ(together[k].albedo, alone.albedo);
                EXPECT_EQ(together[k].normal, alone.normal);
                EXPECT_EQ(light[k], env.caustics(q.x, q.z, 2.5, q.footprint));
                // Unit length for a point, shorter by what the filter took out.
                if (first + k == 0) {
                    EXPECT_NEAR(glm::length(alone.normal), 1.0, 1e-6);
                }
                EXPECT_LE(glm::length(alone.normal), 1.0 + 1e-6);
                EXPECT_GT(glm::length(alone.normal), 0.9);
                EXPECT_GT(alone.albedo.r, 0.3);
                EXPECT_LT(alone.albedo.r, 0.6);
            }
        }
    }
}

}  // namespace
}  // namespace flypath
