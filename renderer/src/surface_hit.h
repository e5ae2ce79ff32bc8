#pragma once
// A packet's surface hits, what the tile loop hands an environment look to shade.
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <limits>

#include "flypath/core/image.h"
#include "flypath/core/mesh.h"

namespace flypath {

class MipTexture;

// Rays travel in packets of eight, a 4x2 block of pixels: square blocks keep a packet's rays
// close together through the BVH.
constexpr int kPacket = 8;
constexpr int kPacketWidth = 4;
constexpr int kPacketHeight = 2;
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// A surface point ready to shade.
struct SurfaceHit {
    bool hit = false;
    float distance = kInfinity;
    ObjectId id = kIdNothing;
    std::uint8_t subject = 0;  // 1-based subject index on subject hits (the `subject` AOV)
    glm::dvec3 position{0.0};
    glm::dvec3 normal{0.0, 1.0, 0.0};         // surface normal (the AOV), world, not flipped
    glm::dvec3 shadingNormal{0.0, 1.0, 0.0};  // with ripples and other shading detail
    glm::dvec3 albedo{0.0};
    // The width of the ray's footprint on the surface, in scene units: what procedural
    // patterns are filtered over.
    double footprint = 0.0;
    float slant = 1.0f;   // |n.d|, at least 1e-3: the footprint widens by 1 / sqrt(slant)
    bool ground = false;  // albedo and shading normal still to come from the look's ground
    bool unlit = false;   // shown as its albedo, without light (Material::unlit)
    // Light the surface sends of its own (Material::emissive*), added after lighting.
    glm::dvec3 emission{0.0};
    // The key light's highlight: its strength (1 - roughness, 0 for none), roughness and metallic.
    float gloss = 0.0f;
    float roughness = 1.0f;
    float metallic = 0.0f;
    // A texture left unread (deferred), for the pixel to read once for all its samples on
    // this surface: `uv` where the sample hit, `uvX`/`uvY` the uv one pixel right / up moves.
    const MipTexture* texture = nullptr;
    const TriangleMesh* mesh = nullptr;
    glm::vec2 uv{0.0f}, uvX{0.0f}, uvY{0.0f};
};

using PacketHits = std::array<SurfaceHit, kPacket>;
using PacketColours = std::array<glm::dvec3, kPacket>;

// One packet for a look to shade: the lanes with valid[lane] != 0 hold a primary ray's hit.
struct ShadingPacket {
    const PacketHits& hits;
    const PacketColours& directions;  // the primary rays', unit length
    const int* valid;
    double time;  // of the animated elements, seconds
};

}  // namespace flypath
