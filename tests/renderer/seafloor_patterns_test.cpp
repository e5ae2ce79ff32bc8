// The seafloor's patterns: filtered over a footprint they are its average, and a packet of
// points gets what each point gets alone.
#include "seafloor_patterns.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flypath/assets/scene_file.h"
#include "support/render_support.h"

namespace flypath {
namespace {

// The caustics, the sand's colour and its ripples over a footprint W wide are, within a few
// percent, the mean of point samples over the W x W square: much closer to it than the one
// point at the centre.
TEST(SeafloorPatterns, FilteredPatternsAreTheAverageOfTheirFootprint) {
    const SceneSettings settings = testing::builtInSceneSettings();
    const SeafloorPatterns patterns(settings.underwater, settings.seed, 1.0);
    const glm::dvec3 up{0.0, 1.0, 0.0};
    constexpr double kWidth = 6.0;  // two caustic cells, 20 sand grains, 2.7 ripple waves
    constexpr int kGrid = 48;
    double filteredError[3] = {0, 0, 0}, pointError[3] = {0, 0, 0};
    int points = 0;
    for (int i = 0; i < 40; ++i) {
        const double x = -50.0 + 2.37 * i, z = 30.0 - 1.91 * i, t = 0.3 * i;
        double mean[3] = {0, 0, 0};
        for (int a = 0; a < kGrid; ++a) {
            for (int b = 0; b < kGrid; ++b) {
                const double px = x + kWidth * ((a + 0.5) / kGrid - 0.5);
                const double pz = z + kWidth * ((b + 0.5) / kGrid - 0.5);
                const GroundMaterial sand = patterns.sand(px, pz, up);
                mean[0] += patterns.caustics(px, pz, t);
                mean[1] += sand.albedo.r;
                mean[2] += sand.normal.x;
            }
        }
        for (double& m : mean) m /= double(kGrid) * kGrid;
        const GroundMaterial point = patterns.sand(x, z, up);
        const GroundMaterial filtered =
            patterns.sand(x, z, up, {kWidth, 0.0, 0.0}, {0.0, 0.0, kWidth}, kWidth);
        const double pointValues[3] = {patterns.caustics(x, z, t), point.albedo.r, point.normal.x};
        const double filteredValues[3] = {patterns.caustics(x, z, t, kWidth), filtered.albedo.r,
                                          filtered.normal.x};
        for (int k = 0; k < 3; ++k) {
            filteredError[k] += std::abs(filteredValues[k] - mean[k]);
            pointError[k] += std::abs(pointValues[k] - mean[k]);
        }
        ++points;
    }
    for (int k = 0; k < 3; ++k) {
        SCOPED_TRACE(k == 0 ? "caustics" : k == 1 ? "sand colour" : "ripple normal");
        EXPECT_LT(filteredError[k], 0.5 * pointError[k]);
    }
    // Mean absolute errors: caustic light is about 1 on average, the sand's red about 0.45,
    // the ripples tilt the normal by up to 0.2.
    EXPECT_LT(filteredError[0] / points, 0.05);
    EXPECT_LT(filteredError[1] / points, 0.01);
    EXPECT_LT(filteredError[2] / points, 0.02);
    // A footprint of 0 is the point sample.
    EXPECT_EQ(patterns.caustics(3.0, 4.0, 1.0, 0.0), patterns.caustics(3.0, 4.0, 1.0));
    EXPECT_EQ(patterns.sand(3.0, 4.0, up, {}, {}, 0.0).normal, patterns.sand(3.0, 4.0, up).normal);
}

// A packet's seafloor hits shaded together give each lane what it gets alone, whichever
// lanes share the packet and however many there are.
TEST(SeafloorPatterns, PacketSandAndCausticsAreThePointPatterns) {
    auto settings = loadSceneFile(testing::builtInScene());
    ASSERT_TRUE(settings.ok()) << settings.error().message;
    const SeafloorPatterns patterns(settings->underwater, settings->seed, 1.0);
    std::vector<GroundPoint> queries;
    for (int i = 0; i < 24; ++i) {
        GroundPoint q;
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
            GroundMaterial together[SeafloorPatterns::kLanes];
            patterns.sand(&queries[first], count, together);
            double x[8], z[8], footprint[8], light[8];
            for (int k = 0; k < count; ++k) {
                x[k] = queries[first + k].x;
                z[k] = queries[first + k].z;
                footprint[k] = queries[first + k].footprint;
            }
            patterns.caustics(x, z, 2.5, footprint, count, light);
            for (int k = 0; k < count; ++k) {
                const GroundPoint& q = queries[first + k];
                const GroundMaterial alone =
                    patterns.sand(q.x, q.z, q.normal, q.stepX, q.stepY, q.footprint);
                EXPECT_EQ(together[k].albedo, alone.albedo);
                EXPECT_EQ(together[k].normal, alone.normal);
                EXPECT_EQ(light[k], patterns.caustics(q.x, q.z, 2.5, q.footprint));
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
