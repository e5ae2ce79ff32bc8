#include "surfaces.h"

#include <array>

namespace flypath {

void SurfaceReader::surface(const View& v, const RTCRayHit8& rh, int lane,
                            const SurfaceQuery& query, SurfaceHit& s) const {
    // Every field a reader may look at is written here: `s` is reused from lane to lane, and
    // not zeroed for every sample.
    s.ground = false;
    s.unlit = false;
    s.emission = glm::dvec3(0.0);
    s.gloss = 0.0f;
    s.texture = nullptr;
    const unsigned geomId = rh.hit.geomID[lane];
    const GeometryInfo* found = scene_.geometryOf(rh.hit.instID[0][lane], geomId);
    if (geomId == RTC_INVALID_GEOMETRY_ID || !found) {
        s.hit = false;
        s.distance = kInfinity;
        s.id = kIdNothing;
        s.subject = 0;
        return;
    }
    const GeometryInfo& info = *found;
    s.hit = true;
    s.distance = rh.ray.tfar[lane];
    s.id = info.id;
    s.subject = info.id == kIdSubject ? std::uint8_t(info.mesh->subject + 1) : std::uint8_t(0);
    const glm::dvec3 origin{rh.ray.org_x[lane], rh.ray.org_y[lane], rh.ray.org_z[lane]};
    const TrianglePoint at{rh.hit.primID[lane],
                           rh.hit.u[lane],
                           rh.hit.v[lane],
                           {rh.ray.dir_x[lane], rh.ray.dir_y[lane], rh.ray.dir_z[lane]}};
    s.position = origin + double(s.distance) * at.direction;

    const TriangleMesh& mesh = *info.mesh;
    if (mesh.isPointCloud()) {
        pointSurface(info, at, query, s);
        return;
    }
    const glm::uvec3 tri = mesh.triangles[at.prim];
    // The corners are read only where there are no normals: on a model larger than the caches
    // each array read is a miss of its own.
    glm::dvec3 n;
    if (mesh.normals.empty()) {
        const glm::vec3 p0 = mesh.positions[tri.x], p1 = mesh.positions[tri.y],
                        p2 = mesh.positions[tri.z];
        n = glm::dvec3(glm::cross(p1 - p0, p2 - p0));
    } else {
        const float w = 1.0f - at.u - at.v;
        n = glm::dvec3(w * mesh.normals[tri.x] + at.u * mesh.normals[tri.y] +
                       at.v * mesh.normals[tri.z]);
    }
    const double len = glm::length(n);
    s.normal = len > 0.0 ? n * (1.0 / len) : glm::dvec3(0.0, 1.0, 0.0);
    s.shadingNormal = s.normal;
    if (!query.material) return;

    // The ray's width at the hit, across the ray; surfaces() widens it by the slant.
    s.footprint = double(s.distance) * query.spread;
    s.slant = float(std::max(std::abs(glm::dot(s.normal, at.direction)), 1e-3));
    if (info.id == kIdSeafloor) {
        s.ground = true;  // surfaces() asks the look for the packet's ground at once
        return;
    }
    s.albedo = albedo(v, info, at, query, s);
}

void SurfaceReader::pointSurface(const GeometryInfo& info, const TrianglePoint& at,
                                 const SurfaceQuery& query, SurfaceHit& s) const {
    // A disc is flat: its point's normal and colour hold over all of it. It is two-sided, its
    // normal the side the ray meets: an estimated normal's sign is a guess (point_cloud.h), and
    // a closed surface seen from outside faces the camera where it is seen.
    const TriangleMesh& mesh = *info.mesh;
    s.normal = glm::dvec3(mesh.normals[at.prim]);
    if (glm::dot(s.normal, at.direction) > 0.0) s.normal = -s.normal;
    s.shadingNormal = s.normal;
    if (!query.material) return;
    s.footprint = double(s.distance) * query.spread;
    s.slant = float(std::max(std::abs(glm::dot(s.normal, at.direction)), 1e-3));
    const glm::dvec4 color =
        mesh.colors.empty() ? glm::dvec4(1.0) : glm::dvec4(mesh.colors[at.prim]);
    if (info.material < 0 || info.material >= int(materials_.size())) {
        s.albedo = mesh.colors.empty() && info.id == kIdSubject ? glm::dvec3(kBareSubjectAlbedo)
                                                                : glm::dvec3(color);
        return;
    }
    const Material& material = materials_[info.material];
    s.unlit = material.unlit;
    s.albedo = glm::dvec3(color * glm::dvec4(material.baseColorFactor));
}

glm::dvec3 SurfaceReader::albedo(const View& v, const GeometryInfo& info, const TrianglePoint& at,
                                 const SurfaceQuery& query, SurfaceHit& s) const {
    const TriangleMesh& mesh = *info.mesh;
    const glm::uvec3 tri = mesh.triangles[at.prim];
    const float u = at.u, w = 1.0f - at.u - at.v;
    glm::dvec4 color{1.0};
    if (!mesh.colors.empty()) {
        color =
            glm::dvec4(w * mesh.colors[tri.x] + u * mesh.colors[tri.y] + at.v * mesh.colors[tri.z]);
    }
    if (info.material < 0 || info.material >= int(materials_.size())) {
        // A subject with neither colours nor a material (a raw scan) is a light grey, so that
        // its lit faces stay below white.
        if (mesh.colors.empty() && info.id == kIdSubject) return glm::dvec3(kBareSubjectAlbedo);
        return glm::dvec3(color);
    }
    const Material& material = materials_[info.material];
    s.unlit = material.unlit;
    s.emission = glm::dvec3(material.emissiveFactor);
    s.gloss = 1.0f - material.roughnessFactor;
    s.roughness = material.roughnessFactor;
    s.metallic = material.metallicFactor;
    color *= glm::dvec4(material.baseColorFactor);
    const auto textureAt = [&](int index) {
        return index >= 0 && index < int(mips_.size()) && !mesh.uvs.empty()
                   ? &mips_[std::size_t(index)]
                   : nullptr;
    };
    const MipTexture* base = textureAt(material.baseColorTexture);
    const MipTexture* emissive =
        s.emission == glm::dvec3(0.0) ? nullptr : textureAt(material.emissiveTexture);
    if (!base && !emissive) return glm::dvec3(color);
    const glm::vec3 p0 = mesh.positions[tri.x], p1 = mesh.positions[tri.y],
                    p2 = mesh.positions[tri.z];
    const glm::vec2 t0 = mesh.uvs[tri.x], t1 = mesh.uvs[tri.y], t2 = mesh.uvs[tri.z];
    // The footprint's sides on the triangle's plane, as barycentric steps along its edges
    // (least squares: the sides lie in the plane), then in uv.
    const glm::dvec3 e1 = glm::dvec3(p1 - p0), e2 = glm::dvec3(p2 - p0);
    const glm::dvec3 plane = glm::cross(e1, e2);
    const double planeLength = glm::length(plane);
    const auto [sideX, sideY] =
        footprintSides(v, query.deferTexture ? v.pixelAngle : query.spread, at.direction,
                       planeLength > 0.0 ? plane / planeLength : s.normal, s.distance);
    const double g11 = glm::dot(e1, e1), g12 = glm::dot(e1, e2), g22 = glm::dot(e2, e2);
    const double det = g11 * g22 - g12 * g12;
    const glm::vec2 uv = w * t0 + u * t1 + at.v * t2;
    glm::vec2 uvX{0.0f}, uvY{0.0f};
    if (det > 0.0) {
        const glm::dvec2 d1 = t1 - t0, d2 = t2 - t0;
        const auto barycentric = [&](const glm::dvec3& side) {
            const double r1 = glm::dot(e1, side), r2 = glm::dot(e2, side);
            return glm::dvec2((g22 * r1 - g12 * r2) / det, (g11 * r2 - g12 * r1) / det);
        };
        const glm::dvec2 bx = barycentric(sideX), by = barycentric(sideY);
        uvX = glm::vec2(bx.x * d1 + bx.y * d2);
        uvY = glm::vec2(by.x * d1 + by.y * d2);
    }
    const bool finite = std::isfinite(uvX.x) && std::isfinite(uvX.y) && std::isfinite(uvY.x) &&
                        std::isfinite(uvY.y);
    if (emissive) s.emission *= glm::dvec3(emissive->sample(uv, uvX, uvY));
    if (!base) return glm::dvec3(color);
    const MipTexture& texture = *base;
    // An unlit surface's texture is read at once: its look maps the whole colour back through the
    // tone mapper, which a texture applied afterwards would miss.
    if (query.deferTexture && det > 0.0 && finite && !material.unlit) {
        s.texture = &texture;
        s.mesh = &mesh;
        s.uv = uv;
        s.uvX = uvX;
        s.uvY = uvY;
        return glm::dvec3(color);
    }
    return glm::dvec3(color * glm::dvec4(texture.sample(uv, uvX, uvY)));
}

// The footprint on the surface: wider by 1 / sqrt(|n.d|) at a slant.
__attribute__((always_inline)) inline void SurfaceReader::widenFootprints(const int* valid,
                                                                          PacketHits& hits) const {
    using namespace fastmath;
    alignas(32) float across[kPacket], slant[kPacket];
    for (int lane = 0; lane < kPacket; ++lane) {
        const bool used = valid[lane] && hits[lane].hit;
        across[lane] = used ? float(hits[lane].footprint) : 0.0f;
        slant[lane] = used ? hits[lane].slant : 1.0f;
    }
    const f8 footprint = load8(across) / fastmath::sqrt(load8(slant));
    for (int lane = 0; lane < kPacket; ++lane) {
        if (valid[lane] && hits[lane].hit) hits[lane].footprint = double(footprint[lane]);
    }
}

__attribute__((always_inline)) inline void SurfaceReader::groundMaterials(
    const View& v, const RTCRayHit8& rh, const int* valid, double spread, PacketHits& hits) const {
    std::array<GroundPoint, kPacket> points;
    std::array<int, kPacket> lanes{};
    int count = 0;
    for (int lane = 0; lane < kPacket; ++lane) {
        if (!valid[lane]) continue;
        SurfaceHit& hit = hits[lane];
        if (!hit.ground) continue;
        const glm::dvec3 d{rh.ray.dir_x[lane], rh.ray.dir_y[lane], rh.ray.dir_z[lane]};
        const auto [sideX, sideY] = footprintSides(v, spread, d, hit.normal, hit.distance);
        points[std::size_t(count)] = {hit.position.x, hit.position.z, hit.normal,
                                      sideX,          sideY,          hit.footprint};
        lanes[std::size_t(count++)] = lane;
    }
    if (count == 0) return;
    std::array<GroundMaterial, kPacket> materials;
    environment_.groundMaterials(points.data(), count, materials.data());
    for (int i = 0; i < count; ++i) {
        SurfaceHit& hit = hits[std::size_t(lanes[std::size_t(i)])];
        hit.albedo = materials[std::size_t(i)].albedo;
        hit.shadingNormal = materials[std::size_t(i)].normal;
        hit.ground = false;
    }
}

FLYPATH_SIMD_CLONES void SurfaceReader::surfaces(const View& v, const RTCRayHit8& rh,
                                                 const int* valid, const SurfaceQuery& query,
                                                 PacketHits& hits) const {
    for (int lane = 0; lane < kPacket; ++lane) {
        if (valid[lane]) surface(v, rh, lane, query, hits[lane]);
    }
    if (!query.material) return;
    widenFootprints(valid, hits);
    groundMaterials(v, rh, valid, query.spread, hits);
}

}  // namespace flypath
