// The underwater environment of the built-in scene: seeded placement, framing of the wreck,
// animation that changes only what moves, and procedural patterns filtered over a footprint.
#include "environment.h"

#include <gtest/gtest.h>

#include <cmath>

#include "flypath/assets/scene_file.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "support/render_support.h"

namespace flypath {
namespace {

SceneSettings builtInSettings() {
    auto settings = loadSceneFile(testing::builtInScene());
    EXPECT_TRUE(settings.ok()) << (settings.ok() ? "" : settings.error().message);
    return settings.value();
}

Bounds wreckBounds() {
    Bounds b;
    b.extend(glm::vec3(-12.0f, -1.0f, -7.0f));
    b.extend(glm::vec3(12.0f, 4.0f, 7.0f));
    return b;
}

// The caustics, the sand's colour and its ripples over a footprint W wide are, within a few
// percent, the mean of point samples over the W x W square: much closer to it than the one
// point at the centre, which is what a pixel of one sample saw before they were filtered.
TEST(Environment, FilteredPatternsAreTheAverageOfTheirFootprint) {
    SceneSettings settings = builtInSettings();
    Environment env(settings, 1.0);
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
                const Environment::Sand sand = env.sand(px, pz, up);
                mean[0] += env.caustics(px, pz, t);
                mean[1] += sand.albedo.r;
                mean[2] += sand.normal.x;
            }
        }
        for (double& m : mean) m /= double(kGrid) * kGrid;
        const Environment::Sand point = env.sand(x, z, up);
        const Environment::Sand filtered =
            env.sand(x, z, up, {kWidth, 0.0, 0.0}, {0.0, 0.0, kWidth}, kWidth);
        const double pointValues[3] = {env.caustics(x, z, t), point.albedo.r, point.normal.x};
        const double filteredValues[3] = {env.caustics(x, z, t, kWidth), filtered.albedo.r,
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
    EXPECT_EQ(env.caustics(3.0, 4.0, 1.0, 0.0), env.caustics(3.0, 4.0, 1.0));
    EXPECT_EQ(env.sand(3.0, 4.0, up, {}, {}, 0.0).normal, env.sand(3.0, 4.0, up).normal);
}

TEST(Environment, PlacementIsIdenticalForTheSameSeedAndDiffersForAnother) {
    SceneSettings settings = builtInSettings();
    Environment a(settings, 1.0), b(settings, 1.0);
    a.populate(wreckBounds());
    b.populate(wreckBounds());
    EXPECT_EQ(a.ground().heights, b.ground().heights);
    EXPECT_EQ(a.rocks().positions, b.rocks().positions);
    ASSERT_EQ(a.seaweed().size(), b.seaweed().size());
    for (std::size_t i = 0; i < a.seaweed().size(); ++i) {
        EXPECT_EQ(a.seaweed()[i].root, b.seaweed()[i].root);
    }
    settings.seed += 1;
    Environment c(settings, 1.0);
    c.populate(wreckBounds());
    EXPECT_NE(a.ground().heights, c.ground().heights);
    EXPECT_NE(a.rocks().positions, c.rocks().positions);
    EXPECT_NE(a.seaweed().front().root, c.seaweed().front().root);
}

TEST(Environment, HeightfieldInterpolatesItsOwnTriangles) {
    Environment environment(builtInSettings(), 1.0);
    const Heightfield& ground = environment.ground();
    // At grid vertices the height is the stored one; between them it is linear on a triangle.
    const int i = ground.countX / 2, j = ground.countZ / 2;
    const double x = ground.originX + i * ground.spacing, z = ground.originZ + j * ground.spacing;
    EXPECT_NEAR(ground.heightAt(x, z), ground.vertex(i, j), 1e-5);
    const double mid = ground.heightAt(x + 0.5 * ground.spacing, z + 0.5 * ground.spacing);
    EXPECT_NEAR(mid, 0.5 * (ground.vertex(i, j) + ground.vertex(i + 1, j + 1)), 1e-5);
}

TEST(Environment, SeaweedSwaysAndBubblesRiseWithTime) {
    Environment environment(builtInSettings(), 1.0);
    environment.populate(wreckBounds());
    std::vector<glm::vec4> weed0, weed1, bubbles0, bubbles1;
    environment.seaweedVertices(0.0, weed0);
    environment.seaweedVertices(1.0, weed1);
    environment.bubbleSpheres(0.0, bubbles0);
    environment.bubbleSpheres(0.25, bubbles1);
    ASSERT_FALSE(weed0.empty());
    ASSERT_FALSE(bubbles0.empty());
    // Roots stay anchored; tips move.
    const std::size_t perStrand = Environment::kSeaweedSegments + 1;
    EXPECT_EQ(weed0[0], weed1[0]);
    EXPECT_NE(weed0[perStrand - 1], weed1[perStrand - 1]);
    int rose = 0;
    for (std::size_t i = 0; i < bubbles0.size(); ++i) rose += bubbles1[i].y > bubbles0[i].y;
    EXPECT_GT(rose, int(bubbles0.size()) * 3 / 4);  // the rest wrapped back to the source
}

// The traced seaweed and bubble meshes wrap the curves and spheres they stand for, and keep
// their topology from one t to the next (re-posing rewrites vertices only).
TEST(Environment, SeaweedTubesAndBubbleSpheresFollowTheirCurvesAtEveryTime) {
    Environment environment(builtInSettings(), 1.0);
    environment.populate(wreckBounds());
    for (double t : {0.0, 1.7}) {
        std::vector<glm::vec4> centre, spheres;
        environment.seaweedVertices(t, centre);
        environment.bubbleSpheres(t, spheres);
        TriangleMesh weed, bubbles;
        environment.seaweedMesh(t, weed);
        environment.bubbleMesh(t, bubbles);

        constexpr int rings = Environment::kSeaweedSegments + 1;
        constexpr int sides = Environment::kSeaweedSides;
        const std::size_t strands = environment.seaweed().size();
        ASSERT_EQ(weed.positions.size(), strands * (rings * sides + 1));
        ASSERT_EQ(weed.triangles.size(), strands * (2 * (rings - 1) + 1) * sides);
        for (std::size_t s = 0; s < strands; ++s) {
            for (int i = 0; i < rings; ++i) {
                const glm::vec4 c = centre[s * rings + i];
                for (int k = 0; k < sides; ++k) {
                    const std::size_t v = s * (rings * sides + 1) + i * sides + k;
                    // On the tube's circle, with the radial direction as normal.
                    EXPECT_NEAR(glm::length(weed.positions[v] - glm::vec3(c)), c.w, 1e-5);
                    EXPECT_NEAR(glm::length(weed.normals[v]), 1.0, 1e-5);
                    EXPECT_NEAR(glm::dot(weed.normals[v], weed.positions[v] - glm::vec3(c)), c.w,
                                1e-5);
                }
            }
        }
        for (const glm::uvec3& tri : weed.triangles) {
            ASSERT_LT(std::max({tri.x, tri.y, tri.z}), weed.positions.size());
        }

        ASSERT_FALSE(spheres.empty());
        const std::size_t perBubble = bubbles.positions.size() / spheres.size();
        ASSERT_EQ(bubbles.positions.size(), spheres.size() * perBubble);
        EXPECT_EQ(perBubble, 42u);  // an icosahedron subdivided once
        for (std::size_t b = 0; b < spheres.size(); ++b) {
            for (std::size_t v = 0; v < perBubble; ++v) {
                EXPECT_NEAR(
                    glm::length(bubbles.positions[b * perBubble + v] - glm::vec3(spheres[b])),
                    spheres[b].w, 1e-5);
            }
        }
    }
    // Same topology at any t: the renderer re-poses the Embree buffers in place.
    TriangleMesh a, b;
    environment.seaweedMesh(0.0, a);
    environment.seaweedMesh(3.0, b);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.colors, b.colors);
    EXPECT_NE(a.positions, b.positions);
    TriangleMesh posedInPlace = a;
    environment.seaweedMesh(3.0, posedInPlace);
    EXPECT_EQ(posedInPlace.positions, b.positions);
}

class BuiltInUnderwaterScene : public testing::BuiltInSceneTest {
protected:
    // A width x height frame (one sample a pixel) from the camera `config` of the scene at time
    // t; then the scene is set back to time 0.
    static ImageBuffers renderAt(double t, const CameraConfig& config, int width, int height) {
        const SceneSettings& s = scene_->settings();
        RenderOptions options;
        options.width = width;
        options.height = height;
        options.spp = 1;
        ImageBuffers view;
        EXPECT_TRUE(scene_->setTime(t).ok());
        scene_->render(poseFromConfig(config, s.orbit, s.camera.fovDeg), options, view);
        EXPECT_TRUE(scene_->setTime(0.0).ok());
        return view;
    }
};

TEST_F(BuiltInUnderwaterScene, WreckCoversMoreThanTwoPercentFromEightAngles) {
    for (int k = 0; k < 8; ++k) {
        const ImageBuffers view = testing::unshadedView(
            *scene_, testing::midRangePose(scene_->settings(), 45.0 * k), 320, 240);
        long subject = 0;
        for (auto id : view.id) subject += id == kIdSubject;
        EXPECT_GT(double(subject) / double(view.pixelCount()), 0.02) << "angle " << 45 * k;
    }
}

TEST_F(BuiltInUnderwaterScene, AnimationChangesOnlySeaweedBubblesAndCausticLight) {
    const CameraConfig camera{60.0, 26.0, 7.0, 18.0};
    const ImageBuffers at0 = renderAt(0.0, camera, 160, 90), at1 = renderAt(1.0, camera, 160, 90);
    long changed = 0, movingChanged = 0;
    for (std::size_t i = 0; i < at0.pixelCount(); ++i) {
        const bool moving = at0.id[i] == kIdSeaweed || at0.id[i] == kIdBubbles ||
                            at1.id[i] == kIdSeaweed || at1.id[i] == kIdBubbles;
        if (!moving) {
            // Static surfaces keep their geometry; only their light (caustics, and shadows of
            // moving things) may change.
            EXPECT_EQ(at0.id[i], at1.id[i]);
            EXPECT_EQ(at0.depth[i], at1.depth[i]);
        }
        bool differs = false;
        for (int c = 0; c < 3; ++c) differs |= at0.color[4 * i + c] != at1.color[4 * i + c];
        changed += differs;
        movingChanged += differs && moving;
        // Open water with nothing moving in it looks the same at any time.
        if (at0.id[i] == kIdNothing && at1.id[i] == kIdNothing) {
            EXPECT_FALSE(differs);
        }
    }
    EXPECT_GT(changed, 0);
    EXPECT_GT(movingChanged, 0);
}

TEST_F(BuiltInUnderwaterScene, SameTimeAndSeedGiveTheSameImage) {
    const CameraConfig camera{150.0, 27.0, 8.0, 20.0};
    const ImageBuffers first = renderAt(2.5, camera, 96, 54),
                       second = renderAt(2.5, camera, 96, 54);
    EXPECT_EQ(first.color, second.color);
    EXPECT_EQ(first.id, second.id);
}

}  // namespace
}  // namespace flypath
