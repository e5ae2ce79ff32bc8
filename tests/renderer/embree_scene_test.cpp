// The shadow rays a look traces: a hit sees the sun unless something is in the way, from the
// side of its surface the viewer sees.
#include "embree_scene.h"

#include <gtest/gtest.h>

#include "embree_handles.h"
#include "support/embree_mesh.h"

namespace flypath {
namespace {

// An Embree scene of triangles, or of none.
class TestScene {
public:
    explicit TestScene(const TriangleMesh& mesh)
        : device_(rtcNewDevice("verbose=0")), scene_(rtcNewScene(device_.get())) {
        if (!mesh.triangles.empty()) {
            RTCGeometry g = testing::newTriangleGeometry(device_.get(), mesh);
            rtcCommitGeometry(g);
            rtcAttachGeometry(scene_.get(), g);
            rtcReleaseGeometry(g);
        }
        rtcCommitScene(scene_.get());
    }
    ShadowRays shadows() const { return ShadowRays(scene_.get(), 1e-3f); }

private:
    embree::Device device_;
    embree::Scene scene_;
};

// A square roof at height 5 over x, z in [-10, 0].
TriangleMesh roof() {
    TriangleMesh mesh;
    mesh.positions = {{-10, 5, -10}, {0, 5, -10}, {0, 5, 0}, {-10, 5, 0}};
    mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    return mesh;
}

TEST(ShadowRays, HitsSeeTheSunUnlessSomethingIsInTheWay) {
    // Lanes 0-3 lie under the roof, 4-7 beside it, on the ground seen from above; odd lanes
    // face away from the sun (seen from below a plate), lane 7 missed.
    PacketHits hits;
    PacketColours directions;
    alignas(32) int valid[kPacket];
    for (int lane = 0; lane < kPacket; ++lane) {
        valid[lane] = -1;
        SurfaceHit& h = hits[lane];
        h.hit = lane != 7;
        h.position = glm::dvec3(lane < 4 ? -5.0 : 5.0, 0.0, -5.0 + 0.5 * lane);
        h.normal = h.shadingNormal = glm::dvec3(0.0, 1.0, 0.0);
        directions[lane] = glm::normalize(glm::dvec3(0.2, lane % 2 == 1 ? 1.0 : -1.0, 0.1));
    }
    const ShadingPacket packet{hits, directions, valid, 0.0};
    const glm::dvec3 sun{0.0, 1.0, 0.0};
    const TestScene open(TriangleMesh{}), covered(roof());
    const std::array<double, kPacket> inOpen = open.shadows().sunVisibility(packet, sun);
    const std::array<double, kPacket> underRoof = covered.shadows().sunVisibility(packet, sun);
    for (int lane = 0; lane < kPacket; ++lane) {
        SCOPED_TRACE(lane);
        EXPECT_EQ(inOpen[std::size_t(lane)], 1.0);
        const bool shadowed = lane < 4 && lane % 2 == 0;
        EXPECT_EQ(underRoof[std::size_t(lane)], shadowed ? 0.0 : 1.0);
    }
}

}  // namespace
}  // namespace flypath
