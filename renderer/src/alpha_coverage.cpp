#include "alpha_coverage.h"

#include <cstdint>
#include <cstring>

#include "procedural.h"

namespace flypath {

namespace {

constexpr std::uint64_t kBlendSalt = 0x626c656e64ull;

std::int64_t bitsOf(float value) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    return std::int64_t(bits);
}

void alphaFilter(const RTCFilterFunctionNArguments* args) {
    const auto& coverage = *static_cast<const AlphaCoverage*>(args->geometryUserPtr);
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        const float origin[3] = {RTCRayN_org_x(args->ray, n, i), RTCRayN_org_y(args->ray, n, i),
                                 RTCRayN_org_z(args->ray, n, i)};
        const float direction[3] = {RTCRayN_dir_x(args->ray, n, i), RTCRayN_dir_y(args->ray, n, i),
                                    RTCRayN_dir_z(args->ray, n, i)};
        if (!coverage.stops(RTCHitN_primID(args->hit, n, i), RTCHitN_u(args->hit, n, i),
                            RTCHitN_v(args->hit, n, i), origin, direction)) {
            args->valid[i] = 0;
        }
    }
}

}  // namespace

std::optional<AlphaCoverage> AlphaCoverage::of(const Model& model, const TriangleMesh& mesh) {
    if (mesh.material < 0 || std::size_t(mesh.material) >= model.materials.size()) {
        return std::nullopt;
    }
    const Material& material = model.materials[std::size_t(mesh.material)];
    if (material.alphaMode == AlphaMode::Opaque) return std::nullopt;
    AlphaCoverage coverage;
    coverage.mesh = &mesh;
    coverage.factor = material.baseColorFactor.a;
    coverage.mode = material.alphaMode;
    coverage.cutoff = material.alphaCutoff;
    if (material.baseColorTexture >= 0 &&
        std::size_t(material.baseColorTexture) < model.textures.size() && !mesh.uvs.empty()) {
        const Texture& texture = model.textures[std::size_t(material.baseColorTexture)];
        if (texture.width > 0 && texture.height > 0) coverage.texture = &texture;
    }
    // A BLEND material that covers fully everywhere stops every ray: no filter to run.
    if (coverage.mode == AlphaMode::Blend && coverage.factor >= 1.0f && !coverage.texture) {
        return std::nullopt;
    }
    return coverage;
}

float AlphaCoverage::alpha(unsigned prim, float u, float v) const {
    if (!texture) return factor;
    const glm::uvec3 tri = mesh->triangles[prim];
    const glm::vec2 uv =
        (1.0f - u - v) * mesh->uvs[tri.x] + u * mesh->uvs[tri.y] + v * mesh->uvs[tri.z];
    return factor * texture->sample(uv).a;
}

bool AlphaCoverage::stops(unsigned prim, float u, float v, const float origin[3],
                          const float direction[3]) const {
    const float a = alpha(prim, u, v);
    if (mode == AlphaMode::Mask) return a >= cutoff;
    if (a >= 1.0f) return true;
    if (!(a > 0.0f)) return false;
    const std::uint64_t ray = procedural::hash(
        procedural::hash(kBlendSalt, bitsOf(origin[0]), bitsOf(origin[1]), bitsOf(origin[2])),
        bitsOf(direction[0]), bitsOf(direction[1]), bitsOf(direction[2]));
    return procedural::unit(procedural::hash(ray, std::int64_t(prim))) < double(a);
}

void setAlphaFilter(RTCGeometry g, const AlphaCoverage& coverage) {
    rtcSetGeometryUserData(g, const_cast<AlphaCoverage*>(&coverage));
    rtcSetGeometryIntersectFilterFunction(g, alphaFilter);
    rtcSetGeometryOccludedFilterFunction(g, alphaFilter);
}

}  // namespace flypath
