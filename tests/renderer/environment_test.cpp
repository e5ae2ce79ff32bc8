// The environment looks behind their interface: the look the scene names, the geometry and
// placement each gives, and their shading's contract with the tile loop (the background for a
// miss, colour = albedo * gain + the rest).
#include "environment.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "embree_handles.h"
#include "embree_scene.h"
#include "environment_underwater.h"
#include "flypath/assets/scene_file.h"
#include "support/render_support.h"

namespace flypath {
namespace {

SceneSettings builtInSettings(EnvironmentType type) {
    auto settings = loadSceneFile(testing::builtInScene());
    EXPECT_TRUE(settings.ok()) << (settings.ok() ? "" : settings.error().message);
    SceneSettings s = settings.value();
    s.environment = type;
    return s;
}

Bounds wreckBounds() {
    Bounds b;
    b.extend(glm::vec3(-12.0f, -1.0f, -7.0f));
    b.extend(glm::vec3(12.0f, 4.0f, 7.0f));
    return b;
}

// An empty scene for the looks' shadow rays: nothing is in the way of the sun.
class EmptyScene {
public:
    EmptyScene() : device_(rtcNewDevice("verbose=0")), scene_(rtcNewScene(device_.get())) {
        rtcCommitScene(scene_.get());
    }
    ShadowRays shadows() const { return ShadowRays(scene_.get(), 1e-3f); }

private:
    embree::Device device_;
    embree::Scene scene_;
};

// A packet whose lanes alternate between misses and hits on an upward surface, the view
// directions fanning from below the horizon to above it.
struct TestPacket {
    PacketHits hits;
    PacketColours directions;
    alignas(32) int valid[kPacket];
    explicit TestPacket(const glm::dvec3& albedo) {
        for (int lane = 0; lane < kPacket; ++lane) {
            valid[lane] = -1;
            directions[lane] = glm::normalize(glm::dvec3(0.3, -0.8 + 0.22 * lane, 1.0));
            SurfaceHit& h = hits[lane];
            h.hit = lane % 2 == 1;
            if (!h.hit) continue;
            h.id = kIdRocks;
            h.distance = 5.0f + float(lane);
            h.position = glm::dvec3(1.0, 2.0, 3.0) + double(h.distance) * directions[lane];
            h.normal = h.shadingNormal = glm::dvec3(0.0, 1.0, 0.0);
            h.albedo = albedo;
        }
    }
    ShadingPacket packet() const { return {hits, directions, valid, 0.5}; }
};

TEST(Environment, TheSceneNamesItsLook) {
    const auto underwater = makeEnvironment(builtInSettings(EnvironmentType::Underwater), 1.0);
    const auto studio = makeEnvironment(builtInSettings(EnvironmentType::Studio), 1.0);
    ASSERT_NE(dynamic_cast<const UnderwaterEnvironment*>(underwater.get()), nullptr);
    EXPECT_EQ(dynamic_cast<const UnderwaterEnvironment*>(studio.get()), nullptr);
    // The two looks' suns, as their settings place them.
    EXPECT_NE(underwater->sun(), studio->sun());
    EXPECT_NEAR(glm::length(studio->sun()), 1.0, 1e-12);
}

TEST(Environment, StudioIsAFlatFloorAndTheSeafloorIsPopulated) {
    const auto studio = makeEnvironment(builtInSettings(EnvironmentType::Studio), 2.0);
    studio->populate(wreckBounds());
    const Heightfield& floor = studio->ground();
    EXPECT_TRUE(
        std::all_of(floor.heights.begin(), floor.heights.end(), [](float h) { return h == 0.0f; }));
    EXPECT_LT(floor.originX, -kReferenceRadius * 2.0 * 10.0);  // far beyond a scaled subject
    EXPECT_TRUE(studio->solids().empty());
    EXPECT_TRUE(studio->animatedIds().empty());
    EXPECT_EQ(studio->sink(wreckBounds().radius()), 0.0);

    const auto underwater = makeEnvironment(builtInSettings(EnvironmentType::Underwater), 1.0);
    underwater->populate(wreckBounds());
    const std::vector<GeneratedMesh> solids = underwater->solids();
    ASSERT_EQ(solids.size(), 1u);
    EXPECT_EQ(solids[0].id, kIdRocks);
    EXPECT_FALSE(solids[0].mesh->triangles.empty());
    EXPECT_EQ(underwater->animatedIds(), (std::vector<ObjectId>{kIdSeaweed, kIdBubbles}));
    for (std::size_t k = 0; k < 2; ++k) {
        TriangleMesh mesh;
        underwater->poseAnimated(k, 1.0, mesh);
        EXPECT_FALSE(mesh.triangles.empty()) << k;
    }
    EXPECT_GT(underwater->sink(wreckBounds().radius()), 0.0);
    SceneStats stats;
    underwater->countElements(stats);
    EXPECT_GT(stats.seaweedStrands, 0u);
    EXPECT_GT(stats.bubbles, 0u);
}

// Each look shades a miss as its background, and a hit as albedo * gain plus what does not
// depend on the albedo (the tile loop applies textures that way afterwards).
TEST(Environment, MissesAreTheBackgroundAndColourIsAlbedoTimesGain) {
    const EmptyScene scene;
    for (EnvironmentType type : {EnvironmentType::Underwater, EnvironmentType::Studio}) {
        SCOPED_TRACE(type == EnvironmentType::Studio ? "studio" : "underwater");
        const auto look = makeEnvironment(builtInSettings(type), 1.0);
        const TestPacket dark(glm::dvec3(0.1, 0.2, 0.3)), light(glm::dvec3(0.6, 0.5, 0.4));
        PacketColours darkColours{}, lightColours{}, gains{};
        look->shade(dark.packet(), scene.shadows(), darkColours, &gains);
        look->shade(light.packet(), scene.shadows(), lightColours, nullptr);
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!dark.hits[lane].hit) {
                const glm::dvec3 background = look->background(dark.directions[lane]);
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(darkColours[lane][c], background[c], 1e-5) << lane;
                    EXPECT_EQ(gains[lane][c], 0.0) << lane;
                }
                continue;
            }
            const glm::dvec3 expected =
                darkColours[lane] +
                (light.hits[lane].albedo - dark.hits[lane].albedo) * gains[lane];
            for (int c = 0; c < 3; ++c) {
                EXPECT_GT(gains[lane][c], 0.0) << lane;
                EXPECT_NEAR(lightColours[lane][c], expected[c], 1e-5) << lane;
            }
        }
    }
}

}  // namespace
}  // namespace flypath
