// The underwater look of the built-in scene: seeded placement, framing of the wreck, and
// animation that changes only what moves; emission fogged as the lit colour is.
#include "environment_underwater.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flypath/renderer/render_scene.h"
#include "support/render_support.h"

namespace flypath {
namespace {

Bounds wreckBounds() {
    Bounds b;
    b.extend(glm::vec3(-12.0f, -1.0f, -7.0f));
    b.extend(glm::vec3(12.0f, 4.0f, 7.0f));
    return b;
}

TEST(UnderwaterEnvironment, PlacementIsIdenticalForTheSameSeedAndDiffersForAnother) {
    SceneSettings settings = testing::builtInSceneSettings();
    UnderwaterEnvironment a(settings, 1.0), b(settings, 1.0);
    a.populate(wreckBounds());
    b.populate(wreckBounds());
    EXPECT_EQ(a.ground().heights, b.ground().heights);
    EXPECT_EQ(a.rocks().positions, b.rocks().positions);
    ASSERT_EQ(a.seaweed().size(), b.seaweed().size());
    for (std::size_t i = 0; i < a.seaweed().size(); ++i) {
        EXPECT_EQ(a.seaweed()[i].root, b.seaweed()[i].root);
    }
    settings.seed += 1;
    UnderwaterEnvironment c(settings, 1.0);
    c.populate(wreckBounds());
    EXPECT_NE(a.ground().heights, c.ground().heights);
    EXPECT_NE(a.rocks().positions, c.rocks().positions);
    EXPECT_NE(a.seaweed().front().root, c.seaweed().front().root);
}

TEST(UnderwaterEnvironment, HeightfieldInterpolatesItsOwnTriangles) {
    UnderwaterEnvironment environment(testing::builtInSceneSettings(), 1.0);
    const Heightfield& ground = environment.ground();
    // At grid vertices the height is the stored one; between them it is linear on a triangle.
    const int i = ground.countX / 2, j = ground.countZ / 2;
    const double x = ground.originX + i * ground.spacing, z = ground.originZ + j * ground.spacing;
    EXPECT_NEAR(ground.heightAt(x, z), ground.vertex(i, j), 1e-5);
    const double mid = ground.heightAt(x + 0.5 * ground.spacing, z + 0.5 * ground.spacing);
    EXPECT_NEAR(mid, 0.5 * (ground.vertex(i, j) + ground.vertex(i + 1, j + 1)), 1e-5);
}

TEST(UnderwaterEnvironment, SeaweedSwaysAndBubblesRiseWithTime) {
    UnderwaterEnvironment environment(testing::builtInSceneSettings(), 1.0);
    environment.populate(wreckBounds());
    std::vector<glm::vec4> weed0, weed1, bubbles0, bubbles1;
    environment.seaweedVertices(0.0, weed0);
    environment.seaweedVertices(1.0, weed1);
    environment.bubbleSpheres(0.0, bubbles0);
    environment.bubbleSpheres(0.25, bubbles1);
    ASSERT_FALSE(weed0.empty());
    ASSERT_FALSE(bubbles0.empty());
    // Roots stay anchored; tips move.
    const std::size_t perStrand = UnderwaterEnvironment::kSeaweedSegments + 1;
    EXPECT_EQ(weed0[0], weed1[0]);
    EXPECT_NE(weed0[perStrand - 1], weed1[perStrand - 1]);
    int rose = 0;
    for (std::size_t i = 0; i < bubbles0.size(); ++i) rose += bubbles1[i].y > bubbles0[i].y;
    EXPECT_GT(rose, int(bubbles0.size()) * 3 / 4);  // the rest wrapped back to the source
}

// The traced seaweed and bubble meshes wrap the curves and spheres they stand for, and keep
// their topology from one t to the next (re-posing rewrites vertices only).
TEST(UnderwaterEnvironment, SeaweedTubesAndBubbleSpheresFollowTheirCurvesAtEveryTime) {
    UnderwaterEnvironment environment(testing::builtInSceneSettings(), 1.0);
    environment.populate(wreckBounds());
    for (double t : {0.0, 1.7}) {
        std::vector<glm::vec4> centre, spheres;
        environment.seaweedVertices(t, centre);
        environment.bubbleSpheres(t, spheres);
        TriangleMesh weed, bubbles;
        environment.seaweedMesh(t, weed);
        environment.bubbleMesh(t, bubbles);

        constexpr int rings = UnderwaterEnvironment::kSeaweedSegments + 1;
        constexpr int sides = UnderwaterEnvironment::kSeaweedSides;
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

// A black cube's emission E reaches the camera as E times the water's transmittance over the
// view (the lit colour's): each channel implies the same distance through its fog and absorption.
TEST(UnderwaterEmission, IsFoggedAsTheLitColourIs) {
    const glm::vec3 emission(0.3f, 0.3f, 0.3f);
    ImageBuffers views[2];
    UnderwaterSettings water;
    SceneSettings settings = testing::modelSceneSettings("underwater");
    settings.render.toneMapping = ToneMapping::None;
    for (int k = 0; k < 2; ++k) {
        Model model;
        Material material;
        material.baseColorFactor = {0.0f, 0.0f, 0.0f, 1.0f};
        material.emissiveFactor = k == 1 ? emission : glm::vec3(0.0f);
        model.materials.push_back(material);
        model.meshes.push_back(testing::uvSphere({0.0, 5.0, 0.0}, 5.0, 24, 48));
        model.meshes.back().material = 0;
        Expected<RenderScene> scene = RenderScene::fromModel(std::move(model), settings);
        ASSERT_TRUE(scene) << scene.error().message;
        const SceneSettings& s = scene->settings();
        water = s.underwater;
        const DistanceRange distances = distanceRange(s.orbit);
        const CameraConfig config{30.0, 0.5 * (distances.min + distances.max),
                                  0.5 * (s.camera.heightMin + s.camera.heightMax), 10.0};
        RenderOptions options;
        options.width = 160;
        options.height = 90;
        scene->render(poseFromConfig(config, s.orbit, s.camera.fovDeg), options, views[k]);
    }
    std::vector<double> mismatch;
    for (std::size_t p = 0; p < views[0].pixelCount(); ++p) {
        if (views[0].id[p] != kIdSubject || views[1].id[p] != kIdSubject) continue;
        double implied[3];
        for (int c = 0; c < 3; ++c) {
            const double added =
                views[1].color[4 * p + std::size_t(c)] - views[0].color[4 * p + std::size_t(c)];
            ASSERT_GT(added, 0.0);
            ASSERT_LT(added, emission[c]);
            implied[c] = -std::log(added / emission[c]) / (water.fogDensity + water.absorption[c]);
        }
        mismatch.push_back(std::abs(implied[0] - implied[2]) / implied[2]);
    }
    ASSERT_GT(mismatch.size(), 100u);
    std::sort(mismatch.begin(), mismatch.end());
    EXPECT_LT(mismatch[mismatch.size() / 2], 1e-3) << "red and blue fogged over one distance";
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
