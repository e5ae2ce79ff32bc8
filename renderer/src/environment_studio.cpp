// The studio look: the subject on a flat, plain ground under a sky gradient, lit by the sun
// and an ambient light between the ground's and the sky's colours.
#include <algorithm>
#include <cmath>

#include "embree_scene.h"
#include "environment.h"

namespace flypath {

namespace {

// The floor is one flat quad this many reference radii from the origin to each side.
constexpr double kStudioExtentInRadii = 60.0;

class StudioEnvironment final : public Environment {
public:
    StudioEnvironment(const SceneSettings& settings, double scale)
        : Environment(scale,
                      sunDirection(settings.studio.sunElevationDeg, settings.studio.sunAzimuthDeg)),
          studio_(settings.studio) {
        const double extent = kStudioExtentInRadii * kReferenceRadius * scale_;
        ground_.originX = -extent;
        ground_.originZ = -extent;
        ground_.spacing = 2.0 * extent;
        ground_.countX = ground_.countZ = 2;
        ground_.heights.assign(4, 0.0f);
    }

    void populate(const Bounds&) override {}
    std::vector<GeneratedMesh> solids() const override { return {}; }
    std::vector<ObjectId> animatedIds() const override { return {}; }
    void poseAnimated(std::size_t, double, TriangleMesh&) const override {}
    void countElements(SceneStats&) const override {}
    double sink(double) const override { return 0.0; }

    glm::dvec3 background(const glm::dvec3& direction) const override {
        const double t = std::clamp(direction.y, 0.0, 1.0);
        return glm::mix(glm::dvec3(0.92, 0.93, 0.95), studio_.skyColor, std::sqrt(t));
    }

    void groundMaterials(const GroundPoint* points, int count, GroundMaterial* out) const override {
        for (int i = 0; i < count; ++i) out[i] = {studio_.groundColor, points[i].normal};
    }

    void shade(const ShadingPacket& packet, const ShadowRays& shadows, PacketColours& colours,
               PacketColours* gains) const override {
        const std::array<double, kPacket> visibility = shadows.sunVisibility(packet, sun_);
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!packet.valid[lane]) continue;
            colours[lane] =
                shadeLane(packet.hits[lane], packet.directions[lane], visibility[std::size_t(lane)],
                          gains ? &(*gains)[lane] : nullptr);
        }
    }

private:
    // One lane's colour (`visibility`: 0 in the sun's shadow, else 1).
    glm::dvec3 shadeLane(const SurfaceHit& hit, const glm::dvec3& direction, double visibility,
                         glm::dvec3* gain) const {
        if (gain) *gain = glm::dvec3(0.0);
        if (!hit.hit) return background(direction);
        // Thin plates are seen from both sides: light the side that faces the viewer.
        const glm::dvec3 n =
            glm::dot(hit.normal, direction) > 0.0 ? -hit.shadingNormal : hit.shadingNormal;
        const glm::dvec3 ambient =
            studio_.ambient * glm::mix(studio_.groundColor, studio_.skyColor, 0.5 + 0.5 * n.y);
        const double direct = studio_.sunIntensity * std::max(0.0, glm::dot(n, sun_)) * visibility;
        if (gain) *gain = ambient + glm::dvec3(direct);
        return hit.albedo * (ambient + glm::dvec3(direct));
    }

    StudioSettings studio_;
};

}  // namespace

std::unique_ptr<Environment> makeStudioEnvironment(const SceneSettings& settings, double scale) {
    return std::make_unique<StudioEnvironment>(settings, scale);
}

}  // namespace flypath
