// Cut-out and partly covering materials on Embree: a MASK quad with a checker alpha stops
// intersection and shadow rays on its covered texels only, and a BLEND one stops its share of
// rays, the same rays each time.
#include "alpha_coverage.h"

#include <gtest/gtest.h>

#include "embree_handles.h"
#include "embree_scene.h"
#include "support/embree_mesh.h"
#include "support/test_meshes.h"

namespace flypath {
namespace {

// A 4 x 4 quad at z = 0 over x, y in [0, 4], uv = (x, y) / 4, under a material of `mode`.
Model quadModel(AlphaMode mode, float factorAlpha) {
    Model model;
    model.meshes.push_back(testing::texturedQuad({{{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}}},
                                                 {0, 0, 1}, {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}, 0));
    model.textures.push_back(testing::alphaChecker(2, 200, 0, 0));
    Material material;
    material.alphaMode = mode;
    material.baseColorFactor.a = factorAlpha;
    material.baseColorTexture = mode == AlphaMode::Mask ? 0 : -1;
    model.materials.push_back(material);
    return model;
}

// The model's one mesh on Embree with its coverage's filters.
class CoveredScene {
public:
    explicit CoveredScene(const Model& model)
        : model_(model),
          coverage_(AlphaCoverage::of(model_, model_.meshes[0])),
          device_(rtcNewDevice("verbose=0")),
          scene_(rtcNewScene(device_.get())) {
        const TriangleMesh& mesh = model_.meshes[0];
        RTCGeometry g = testing::newTriangleGeometry(device_.get(), mesh);
        if (coverage_) setAlphaFilter(g, *coverage_);
        rtcCommitGeometry(g);
        rtcAttachGeometry(scene_.get(), g);
        rtcReleaseGeometry(g);
        rtcCommitScene(scene_.get());
    }

    bool coverageKnown() const { return coverage_.has_value(); }

    // Whether a ray from `origin` along `direction` hits the quad (rtcIntersect1).
    bool hits(const glm::vec3& origin, const glm::vec3& direction) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rh{};
        rh.ray.org_x = origin.x;
        rh.ray.org_y = origin.y;
        rh.ray.org_z = origin.z;
        rh.ray.dir_x = direction.x;
        rh.ray.dir_y = direction.y;
        rh.ray.dir_z = direction.z;
        rh.ray.tfar = 100.0f;
        rh.ray.mask = 0xFFFFFFFFu;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_.get(), &context, &rh);
        return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }

    // The same eight rays as shadow rays (rtcOccluded8): whether each is blocked.
    std::array<bool, kPacket> blocked(const OcclusionRays& rays) const {
        const std::array<bool, kPacket> open = ShadowRays(scene_.get(), 1e-3f).unblocked(rays);
        std::array<bool, kPacket> out{};
        for (int lane = 0; lane < kPacket; ++lane)
            out[std::size_t(lane)] = !open[std::size_t(lane)];
        return out;
    }

private:
    Model model_;
    std::optional<AlphaCoverage> coverage_;
    embree::Device device_;
    embree::Scene scene_;
};

TEST(AlphaCoverage, AMaskQuadStopsRaysOnItsCoveredTexelsOnly) {
    const CoveredScene scene(quadModel(AlphaMode::Mask, 1.0f));
    ASSERT_TRUE(scene.coverageKnown());
    OcclusionRays rays;
    for (int lane = 0; lane < kPacket; ++lane) {
        // Each texel's centre twice (a 2 x 2 texture spans the quad in 2 x 2 squares).
        const int texel = lane % 4;
        const glm::vec3 at(1.0f + 2.0f * float(texel % 2), 1.0f + 2.0f * float(texel / 2), 5.0f);
        const glm::vec3 down(0.0f, lane < 4 ? 0.0f : 0.05f, -1.0f);
        rays.valid[lane] = -1;
        rays.origin[std::size_t(lane)] = at;
        rays.direction[std::size_t(lane)] = glm::normalize(down);
        rays.tfar[std::size_t(lane)] = 100.0f;
    }
    const std::array<bool, kPacket> blocked = scene.blocked(rays);
    for (int lane = 0; lane < kPacket; ++lane) {
        SCOPED_TRACE(lane);
        const int texel = lane % 4;
        const bool covered = (texel % 2 + texel / 2) % 2 == 0;
        EXPECT_EQ(blocked[std::size_t(lane)], covered);
        EXPECT_EQ(scene.hits(rays.origin[std::size_t(lane)], rays.direction[std::size_t(lane)]),
                  covered);
    }
}

TEST(AlphaCoverage, ABlendQuadStopsItsShareOfRaysTheSameEachTime) {
    const CoveredScene scene(quadModel(AlphaMode::Blend, 0.3f));
    ASSERT_TRUE(scene.coverageKnown());
    int stopped = 0, agreed = 0;
    constexpr int kRays = 4000;
    for (int i = 0; i < kRays; ++i) {
        const glm::vec3 origin(0.5f + 3.0f * float(i % 63) / 63.0f,
                               0.5f + 3.0f * float(i / 63) / 64.0f, 5.0f);
        const glm::vec3 direction = glm::normalize(glm::vec3(0.01f * float(i % 7), 0.0f, -1.0f));
        const bool first = scene.hits(origin, direction);
        stopped += first ? 1 : 0;
        agreed += scene.hits(origin, direction) == first ? 1 : 0;
    }
    EXPECT_NEAR(double(stopped) / kRays, 0.3, 0.03);
    EXPECT_EQ(agreed, kRays);
    // Fully covering, it needs no filter; opaque, neither.
    EXPECT_FALSE(CoveredScene(quadModel(AlphaMode::Blend, 1.0f)).coverageKnown());
    EXPECT_FALSE(CoveredScene(quadModel(AlphaMode::Opaque, 0.3f)).coverageKnown());
}

}  // namespace
}  // namespace flypath
