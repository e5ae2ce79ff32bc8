#include "polygon_triangulation.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>

namespace flypath::polygon {
namespace {

void fan(std::size_t n, std::size_t start, std::vector<glm::uvec3>& out) {
    for (std::size_t k = 1; k + 1 < n; ++k) {
        out.emplace_back(unsigned(start), unsigned((start + k) % n), unsigned((start + k + 1) % n));
    }
}

// The quad's corner where its angle exceeds 180 degrees (the fan starts there), else 0.
std::size_t concaveCorner(const glm::vec3* c) {
    for (std::size_t i = 0; i < 4; ++i) {
        const glm::dvec3 v(c[i]);
        const glm::dvec3 left = glm::dvec3(c[(i + 3) % 4]) - v,
                         diagonal = glm::dvec3(c[(i + 2) % 4]) - v,
                         right = glm::dvec3(c[(i + 1) % 4]) - v;
        const double l = glm::length(left), d = glm::length(diagonal), r = glm::length(right);
        if (!(l > 0.0 && d > 0.0 && r > 0.0)) continue;
        const double angle = std::acos(std::clamp(glm::dot(left, diagonal) / (l * d), -1.0, 1.0)) +
                             std::acos(std::clamp(glm::dot(right, diagonal) / (r * d), -1.0, 1.0));
        if (angle > glm::pi<double>()) return i;
    }
    return 0;
}

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool inside(const glm::dvec2& p, const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return cross2(a, b, p) >= 0.0 && cross2(b, c, p) >= 0.0 && cross2(c, a, p) >= 0.0;
}

}  // namespace

void triangulate(const glm::vec3* corners, std::size_t n, std::vector<glm::uvec3>& out) {
    if (n < 3) return;
    if (n == 3) {
        out.emplace_back(0u, 1u, 2u);
        return;
    }
    if (n == 4) {
        fan(4, concaveCorner(corners), out);
        return;
    }
    // Ear clipping costs up to n^3: a polygon larger than this (a CAD cap, or a file made to
    // stall the loader) is fanned.
    constexpr std::size_t kMostClipped = 256;
    if (n > kMostClipped) {
        fan(n, 0, out);
        return;
    }
    // Newell's normal; the polygon is projected along its largest axis, counter-clockwise.
    glm::dvec3 normal(0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dvec3 a(corners[i]), b(corners[(i + 1) % n]);
        normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x),
                             (a.x - b.x) * (a.y + b.y));
    }
    const glm::dvec3 size = glm::abs(normal);
    const int drop = size.x >= size.y && size.x >= size.z ? 0 : (size.y >= size.z ? 1 : 2);
    if (!(size[drop] > 0.0)) {
        fan(n, 0, out);  // degenerate: no plane to clip in
        return;
    }
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    const double flip = normal[drop] > 0.0 ? 1.0 : -1.0;
    std::vector<glm::dvec2> points(n);
    for (std::size_t i = 0; i < n; ++i) points[i] = {corners[i][u], flip * corners[i][v]};
    std::vector<unsigned> left(n);
    for (std::size_t i = 0; i < n; ++i) left[i] = unsigned(i);
    while (left.size() > 3) {
        const std::size_t m = left.size();
        bool clipped = false;
        for (std::size_t i = 0; i < m && !clipped; ++i) {
            const unsigned a = left[(i + m - 1) % m], b = left[i], c = left[(i + 1) % m];
            if (cross2(points[a], points[b], points[c]) <= 0.0) continue;  // reflex or flat
            bool empty = true;
            for (std::size_t k = 0; k < m && empty; ++k) {
                const unsigned p = left[k];
                // A keyhole's bridge repeats corners: a copy of the ear's own is no obstacle.
                const glm::dvec2& q = points[p];
                if (q == points[a] || q == points[b] || q == points[c]) continue;
                empty = !inside(q, points[a], points[b], points[c]);
            }
            if (!empty) continue;
            out.emplace_back(a, b, c);
            left.erase(left.begin() + std::ptrdiff_t(i));
            clipped = true;
        }
        if (!clipped) break;  // self-intersecting: the rest as a fan
    }
    for (std::size_t k = 1; k + 1 < left.size(); ++k)
        out.emplace_back(left[0], left[k], left[k + 1]);
}

}  // namespace flypath::polygon
