// The studio look: the subject on a flat grey floor under a grey sky of a gentle gradient, lit
// by a key light of a small angular size (a soft shadow) and by the sky, which the subject and
// the floor occlude (a few hemisphere rays a sample), so that a scan without texture reads as a
// shape (docs/rendering.md "The studio").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <glm/gtc/constants.hpp>

#include "embree_scene.h"
#include "environment.h"
#include "flypath/core/tone_mapping.h"
#include "procedural.h"

namespace flypath {

namespace {

// The floor is one flat quad this many reference radii from the origin to each side.
constexpr double kStudioExtentInRadii = 60.0;
// The most sky-occlusion rays a sample traces, and salts for the two random streams.
constexpr int kMaxOcclusionRays = 16;
constexpr std::uint64_t kKeySalt = 0x6B6579ull;
constexpr std::uint64_t kSkySalt = 0x736B79ull;

// A sample's random stream from its primary ray's direction: a function of the pixel and the
// sample's index alone, so the image is the same on any number of threads.
std::uint64_t sampleSeed(const glm::dvec3& direction, std::uint64_t salt) {
    const glm::vec3 d(direction);
    std::uint32_t bits[3];
    std::memcpy(bits, &d, sizeof bits);
    return procedural::hash(salt, bits[0], bits[1], bits[2]);
}

// Two unit vectors that make (a, b, n) an orthonormal basis.
void basis(const glm::dvec3& n, glm::dvec3& a, glm::dvec3& b) {
    a = glm::normalize(std::abs(n.x) > 0.9 ? glm::cross(n, glm::dvec3(0, 1, 0))
                                           : glm::cross(n, glm::dvec3(1, 0, 0)));
    b = glm::cross(n, a);
}

// The key light's highlight on a surface of unit irradiance from `light`, seen from `view`
// (both unit, away from the surface): a GGX lobe of the hit's roughness with Schlick's
// Fresnel, its reflectance at normal incidence 0.04 for a dielectric and the base colour for a
// metal, weighed by its gloss so that a surface of roughness 1 (glTF's default) has none. In
// two parts: the light reflected as it is, and what the base colour (texture and all)
// multiplies, which joins the diffuse gain so that a deferred texture tints it too
// (docs/rendering.md "Materials").
struct Highlight {
    double white = 0.0;
    double tinted = 0.0;
};
Highlight highlight(const SurfaceHit& hit, const glm::dvec3& n, const glm::dvec3& view,
                    const glm::dvec3& light) {
    const double ndl = glm::dot(n, light), ndv = glm::dot(n, view);
    if (ndl <= 0.0 || ndv <= 0.0) return {};
    const glm::dvec3 half = glm::normalize(light + view);
    const double ndh = std::max(0.0, glm::dot(n, half));
    const double vdh = std::max(0.0, glm::dot(view, half));
    // Below this roughness the lobe would be narrower than the key light's disc.
    const double roughness = std::max(double(hit.roughness), 0.08);
    const double a2 = roughness * roughness * roughness * roughness;
    const double lobe = ndh * ndh * (a2 - 1.0) + 1.0;
    const double distribution = a2 / (glm::pi<double>() * lobe * lobe);
    const double visibility = 0.5 / (ndl * std::sqrt(ndv * ndv * (1.0 - a2) + a2) +
                                     ndv * std::sqrt(ndl * ndl * (1.0 - a2) + a2));
    const double strength = double(hit.gloss) * distribution * visibility * ndl;
    // F = F0 + (1 - F0) s with F0 = 0.04 (1 - metallic) + base * metallic.
    const double schlick = std::pow(1.0 - vdh, 5.0), metallic = double(hit.metallic);
    return {strength * (0.04 * (1.0 - metallic) * (1.0 - schlick) + schlick),
            strength * metallic * (1.0 - schlick)};
}

class StudioEnvironment final : public Environment {
public:
    StudioEnvironment(const SceneSettings& settings, double scale)
        : Environment(scale,
                      sunDirection(settings.studio.sunElevationDeg, settings.studio.sunAzimuthDeg)),
          studio_(settings.studio),
          occlusionRays_(std::clamp(settings.studio.occlusionRays, 0, kMaxOcclusionRays)),
          occlusionReach_(float(settings.studio.occlusionDistance * scale)),
          toneMapping_(settings.render.toneMapping) {
        const double extent = kStudioExtentInRadii * kReferenceRadius * scale_;
        ground_.originX = -extent;
        ground_.originZ = -extent;
        ground_.spacing = 2.0 * extent;
        ground_.countX = ground_.countZ = 2;
        ground_.heights.assign(4, 0.0f);
        basis(sun_, sunA_, sunB_);
    }

    void populate(const Bounds&) override {}
    std::vector<GeneratedMesh> solids() const override { return {}; }
    std::vector<ObjectId> animatedIds() const override { return {}; }
    void poseAnimated(std::size_t, double, TriangleMesh&) const override {}
    void countElements(SceneStats&) const override {}
    double sink(double) const override { return 0.0; }

    // The horizon's grey at and below the horizon, the sky's towards the zenith.
    glm::dvec3 background(const glm::dvec3& direction) const override {
        const double t = std::clamp(direction.y, 0.0, 1.0);
        return glm::mix(studio_.horizonColor, studio_.skyColor, std::sqrt(t));
    }

    void groundMaterials(const GroundPoint* points, int count, GroundMaterial* out) const override {
        for (int i = 0; i < count; ++i) out[i] = {studio_.groundColor, points[i].normal};
    }

    void shade(const ShadingPacket& packet, const ShadowRays& shadows, PacketColours& colours,
               PacketColours* gains) const override {
        std::array<glm::dvec3, kPacket> normals;
        for (int lane = 0; lane < kPacket; ++lane) {
            const SurfaceHit& hit = packet.hits[std::size_t(lane)];
            // Thin plates are seen from both sides: light the side that faces the viewer.
            normals[std::size_t(lane)] = glm::dot(hit.normal, packet.directions[lane]) > 0.0
                                             ? -hit.shadingNormal
                                             : hit.shadingNormal;
        }
        const std::array<double, kPacket> key = keyVisibility(packet, normals, shadows);
        const std::array<double, kPacket> sky = skyVisibility(packet, normals, shadows);
        for (int lane = 0; lane < kPacket; ++lane) {
            if (!packet.valid[lane]) continue;
            const std::size_t l = std::size_t(lane);
            const SurfaceHit& hit = packet.hits[l];
            glm::dvec3 gain(0.0);
            if (!hit.hit) {
                colours[l] = background(packet.directions[lane]);
            } else if (hit.unlit) {
                // Its colour as it is on the screen: the light the tone mapper turns into it.
                colours[l] =
                    glm::dvec3(inverseToneMap(toneMapping_, glm::vec3(hit.albedo))) + hit.emission;
            } else {
                // The sky's light: white from above, from below the floor's colour (the light
                // it throws back), by the share of the sky the point sees.
                const glm::dvec3& n = normals[l];
                const glm::dvec3 skyLight =
                    studio_.ambient * sky[l] *
                    glm::mix(studio_.groundColor, glm::dvec3(1.0), 0.5 + 0.5 * n.y);
                const double direct =
                    studio_.sunIntensity * std::max(0.0, glm::dot(n, sun_)) * key[l];
                gain = skyLight + glm::dvec3(direct);
                colours[l] = hit.emission;
                if (hit.gloss > 0.0f && key[l] > 0.0) {
                    const Highlight h = highlight(hit, n, -packet.directions[lane], sun_);
                    const double light = studio_.sunIntensity * key[l];
                    gain += light * h.tinted;
                    colours[l] += light * h.white;
                }
                colours[l] += hit.albedo * gain;
            }
            if (gains) (*gains)[l] = gain;
        }
    }

private:
    // The key light's visibility, one ray a sample towards a point of its disc: the samples of
    // a pixel average to a soft shadow's penumbra.
    std::array<double, kPacket> keyVisibility(const ShadingPacket& packet,
                                              const std::array<glm::dvec3, kPacket>& normals,
                                              const ShadowRays& shadows) const {
        OcclusionRays rays;
        const double radius = std::tan(glm::radians(studio_.sunRadiusDeg));
        for (int lane = 0; lane < kPacket; ++lane) {
            const std::size_t l = std::size_t(lane);
            const SurfaceHit& hit = packet.hits[l];
            if (!packet.valid[lane] || !hit.hit || hit.unlit || glm::dot(normals[l], sun_) <= 0.0)
                continue;
            procedural::Random random(sampleSeed(packet.directions[lane], kKeySalt));
            const double r = radius * std::sqrt(random.uniform());
            const double phi = glm::two_pi<double>() * random.uniform();
            const glm::dvec3 towards =
                glm::normalize(sun_ + r * (std::cos(phi) * sunA_ + std::sin(phi) * sunB_));
            rays.valid[lane] = -1;
            rays.origin[l] = glm::vec3(hit.position);
            rays.direction[l] = glm::vec3(towards);
            rays.tfar[l] = kInfinity;
        }
        const std::array<bool, kPacket> open = shadows.unblocked(rays);
        std::array<double, kPacket> visibility{};
        for (int lane = 0; lane < kPacket; ++lane) {
            visibility[std::size_t(lane)] =
                !rays.valid[lane] || open[std::size_t(lane)] ? 1.0 : 0.0;
        }
        return visibility;
    }

    // The share of the sky a hit sees, from occlusionRays_ cosine-weighted rays up to
    // occlusionReach_ (a stratified set turned by the sample's own random angle). The floor
    // blocks rays that go below it, whether or not the shadow rays' scene holds it.
    std::array<double, kPacket> skyVisibility(const ShadingPacket& packet,
                                              const std::array<glm::dvec3, kPacket>& normals,
                                              const ShadowRays& shadows) const {
        std::array<double, kPacket> open{};
        open.fill(1.0);
        if (occlusionRays_ == 0) return open;
        std::array<glm::dvec3, kPacket> a, b;
        std::array<double, kPacket> turn{}, shift{};
        for (int lane = 0; lane < kPacket; ++lane) {
            const std::size_t l = std::size_t(lane);
            if (!packet.valid[lane] || !packet.hits[l].hit || packet.hits[l].unlit) continue;
            basis(normals[l], a[l], b[l]);
            procedural::Random random(sampleSeed(packet.directions[lane], kSkySalt));
            turn[l] = random.uniform();
            shift[l] = random.uniform();
            open[l] = 0.0;
        }
        const float floorY = ground_.heights[0];
        for (int k = 0; k < occlusionRays_; ++k) {
            OcclusionRays rays;
            for (int lane = 0; lane < kPacket; ++lane) {
                const std::size_t l = std::size_t(lane);
                const SurfaceHit& hit = packet.hits[l];
                if (!packet.valid[lane] || !hit.hit || hit.unlit) continue;
                const double u = (k + shift[l]) / occlusionRays_;
                const double phi = glm::two_pi<double>() * (turn[l] + k * 0.6180339887498949);
                const double r = std::sqrt(u);
                const glm::dvec3 d = r * std::cos(phi) * a[l] + r * std::sin(phi) * b[l] +
                                     std::sqrt(std::max(0.0, 1.0 - u)) * normals[l];
                const bool belowFloor =
                    d.y < 0.0 && (floorY - hit.position.y) / d.y < double(occlusionReach_);
                if (belowFloor && hit.id != kIdSeafloor) continue;
                rays.valid[lane] = -1;
                rays.origin[l] = glm::vec3(hit.position);
                rays.direction[l] = glm::vec3(d);
                rays.tfar[l] = occlusionReach_;
            }
            const std::array<bool, kPacket> through = shadows.unblocked(rays);
            for (int lane = 0; lane < kPacket; ++lane) {
                if (through[std::size_t(lane)]) open[std::size_t(lane)] += 1.0;
            }
        }
        for (int lane = 0; lane < kPacket; ++lane) {
            const SurfaceHit& hit = packet.hits[std::size_t(lane)];
            if (packet.valid[lane] && hit.hit && !hit.unlit)
                open[std::size_t(lane)] /= occlusionRays_;
        }
        return open;
    }

    StudioSettings studio_;
    int occlusionRays_;
    float occlusionReach_;
    ToneMapping toneMapping_;
    glm::dvec3 sunA_{1, 0, 0}, sunB_{0, 0, 1};  // across the key light's direction
};

}  // namespace

std::unique_ptr<Environment> makeStudioEnvironment(const SceneSettings& settings, double scale) {
    return std::make_unique<StudioEnvironment>(settings, scale);
}

}  // namespace flypath
