#include "flypath/core/mesh.h"

#include <cmath>

#include "flypath/core/texel.h"
#include "flypath/core/texture_wrap.h"

namespace flypath {

glm::vec4 Texture::texel(std::size_t index) const { return decodeTexel(&rgba[4 * index]); }

glm::vec4 Texture::sample(glm::vec2 uv) const {
    if (width <= 0 || height <= 0 ||
        rgba.size() < static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4) {
        return glm::vec4(1.0f);
    }
    // Texel centres sit at (i + 0.5) / size, so subtract half a texel before splitting the
    // coordinate into a texel index and a blend weight.
    const double x = wrapUnit(uv.x) * width - 0.5;
    const double y = wrapUnit(uv.y) * height - 0.5;
    const double x0 = std::floor(x);
    const double y0 = std::floor(y);
    const float fx = static_cast<float>(x - x0);
    const float fy = static_cast<float>(y - y0);
    const int left = wrapIndex(static_cast<long long>(x0), width);
    const int right = wrapIndex(static_cast<long long>(x0) + 1, width);
    const int top = wrapIndex(static_cast<long long>(y0), height);
    const int bottom = wrapIndex(static_cast<long long>(y0) + 1, height);
    auto texel = [&](int column, int row) {
        return decodeTexel(&rgba[(static_cast<std::size_t>(row) * width + column) * 4]);
    };
    const glm::vec4 upper = glm::mix(texel(left, top), texel(right, top), fx);
    const glm::vec4 lower = glm::mix(texel(left, bottom), texel(right, bottom), fx);
    return glm::mix(upper, lower, fy);
}

Bounds Model::bounds() const {
    Bounds bounds;
    for (const TriangleMesh& mesh : meshes) {
        for (const glm::vec3& p : mesh.positions) bounds.extend(p);
    }
    return bounds;
}

std::size_t Model::triangleCount() const {
    std::size_t count = 0;
    for (const TriangleMesh& mesh : meshes) count += mesh.triangles.size();
    return count;
}

std::size_t Model::pointCount() const {
    std::size_t count = 0;
    for (const TriangleMesh& mesh : meshes) count += mesh.pointRadii.size();
    return count;
}

}  // namespace flypath
