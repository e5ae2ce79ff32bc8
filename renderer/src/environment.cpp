#include "environment.h"

#include <algorithm>
#include <cmath>

namespace flypath {

// Each look's factory, in the look's own file.
std::unique_ptr<Environment> makeUnderwaterEnvironment(const SceneSettings& settings, double scale);
std::unique_ptr<Environment> makeStudioEnvironment(const SceneSettings& settings, double scale);

namespace {

using MakeEnvironment = std::unique_ptr<Environment> (*)(const SceneSettings&, double);
struct Look {
    EnvironmentType type;
    MakeEnvironment make;
};
// Every look, by the name the scene's "environment" gives (settings.h's EnvironmentType).
constexpr Look kLooks[] = {
    {EnvironmentType::Underwater, makeUnderwaterEnvironment},
    {EnvironmentType::Studio, makeStudioEnvironment},
};

}  // namespace

std::unique_ptr<Environment> makeEnvironment(const SceneSettings& settings, double scale) {
    for (const Look& look : kLooks) {
        if (look.type == settings.environment) return look.make(settings, scale);
    }
    return kLooks[0].make(settings, scale);  // settings.h's default, for an unlisted type
}

glm::dvec3 sunDirection(double elevationDeg, double azimuthDeg) {
    const double el = glm::radians(elevationDeg), az = glm::radians(azimuthDeg);
    return {std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az)};
}

void computeVertexNormals(TriangleMesh& mesh, std::size_t firstVertex, std::size_t firstTriangle) {
    mesh.normals.resize(mesh.positions.size(), glm::vec3(0.0f));
    for (std::size_t i = firstTriangle; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                       mesh.positions[t.z] - mesh.positions[t.x]);
        mesh.normals[t.x] += n;
        mesh.normals[t.y] += n;
        mesh.normals[t.z] += n;
    }
    for (std::size_t i = firstVertex; i < mesh.normals.size(); ++i) {
        const float len = glm::length(mesh.normals[i]);
        mesh.normals[i] = len > 0.0f ? mesh.normals[i] / len : glm::vec3(0, 1, 0);
    }
}

double Heightfield::heightAt(double x, double z) const {
    const double gx = std::clamp((x - originX) / spacing, 0.0, double(countX - 1) - 1e-9);
    const double gz = std::clamp((z - originZ) / spacing, 0.0, double(countZ - 1) - 1e-9);
    const int i = int(gx), j = int(gz);
    const double u = gx - i, w = gz - j;
    const double h00 = vertex(i, j), h10 = vertex(i + 1, j), h01 = vertex(i, j + 1),
                 h11 = vertex(i + 1, j + 1);
    // The same diagonal split as mesh(): (00, 11, 10) and (00, 01, 11).
    if (u >= w) return h00 + u * (h10 - h00) + w * (h11 - h10);
    return h00 + w * (h01 - h00) + u * (h11 - h01);
}

TriangleMesh Heightfield::mesh() const {
    TriangleMesh mesh;
    mesh.positions.reserve(heights.size());
    for (int j = 0; j < countZ; ++j) {
        for (int i = 0; i < countX; ++i) {
            mesh.positions.push_back(
                {float(originX + i * spacing), vertex(i, j), float(originZ + j * spacing)});
        }
    }
    for (int j = 0; j + 1 < countZ; ++j) {
        for (int i = 0; i + 1 < countX; ++i) {
            const unsigned v00 = unsigned(j * countX + i), v10 = v00 + 1,
                           v01 = v00 + unsigned(countX), v11 = v01 + 1;
            // Counter-clockwise seen from above (+y), so the normals point up.
            mesh.triangles.push_back({v00, v11, v10});
            mesh.triangles.push_back({v00, v01, v11});
        }
    }
    computeVertexNormals(mesh, 0, 0);
    return mesh;
}

}  // namespace flypath
