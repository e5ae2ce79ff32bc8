#include "closed_model.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <glm/gtc/constants.hpp>
#include <vector>

namespace flypath {

namespace {

// The coarse surface: a torus (ring radius 10, tube radius 3.5) with bumps, its axis tilted.
glm::dvec3 surfacePoint(double u, double v) {
    const double tau = glm::two_pi<double>();
    const double a = tau * u, b = tau * v;
    const double bump =
        1.0 + 0.18 * std::sin(5.0 * a) * std::cos(3.0 * b) + 0.06 * std::sin(17.0 * a + 2.0 * b);
    const double tube = 3.5 * bump;
    const glm::dvec3 p{(10.0 + tube * std::cos(b)) * std::cos(a), tube * std::sin(b),
                       (10.0 + tube * std::cos(b)) * std::sin(a)};
    // Tilted 30 degrees about x, so no view sees a plain ring.
    const double c = std::cos(0.5236), s = std::sin(0.5236);
    return {p.x, c * p.y - s * p.z, s * p.y + c * p.z};
}

}  // namespace

Model closedModel(int subdivisions, int quadsU, int quadsV) {
    const int k = 1 << subdivisions;
    // Coarse vertices and normals (periodic in both directions).
    std::vector<glm::dvec3> coarse(std::size_t(quadsU) * quadsV);
    std::vector<glm::dvec3> coarseNormal(coarse.size());
    auto at = [&](int i, int j) {
        return std::size_t((i + quadsU) % quadsU) * quadsV + std::size_t((j + quadsV) % quadsV);
    };
    for (int i = 0; i < quadsU; ++i) {
        for (int j = 0; j < quadsV; ++j) {
            coarse[at(i, j)] = surfacePoint(double(i) / quadsU, double(j) / quadsV);
        }
    }
    for (int i = 0; i < quadsU; ++i) {
        for (int j = 0; j < quadsV; ++j) {
            const glm::dvec3 du = coarse[at(i + 1, j)] - coarse[at(i - 1, j)];
            const glm::dvec3 dv = coarse[at(i, j + 1)] - coarse[at(i, j - 1)];
            // d/du x d/dv points into the tube for this parametrization: flip it outward.
            coarseNormal[at(i, j)] = -glm::normalize(glm::cross(du, dv));
        }
    }
    // Fine vertex (a, b) lies in coarse quad (a / k, b / k) at (s, t); the quad's triangles
    // are (00, 10, 11) and (00, 11, 01), so the fine grid with the same diagonals refines them
    // exactly, as midpoint subdivision does.
    const int fineU = quadsU * k, fineV = quadsV * k;
    TriangleMesh mesh;
    mesh.positions.resize(std::size_t(fineU) * fineV);
    mesh.normals.resize(mesh.positions.size());
    for (int a = 0; a < fineU; ++a) {
        const int i = a / k;
        const double s = double(a % k) / k;
        for (int b = 0; b < fineV; ++b) {
            const int j = b / k;
            const double t = double(b % k) / k;
            const auto blend = [&](const std::vector<glm::dvec3>& f) {
                const glm::dvec3 p00 = f[at(i, j)], p10 = f[at(i + 1, j)], p01 = f[at(i, j + 1)],
                                 p11 = f[at(i + 1, j + 1)];
                return s >= t ? p00 + s * (p10 - p00) + t * (p11 - p10)
                              : p00 + t * (p01 - p00) + s * (p11 - p01);
            };
            const std::size_t v = std::size_t(a) * fineV + b;
            mesh.positions[v] = glm::vec3(blend(coarse));
            mesh.normals[v] = glm::vec3(glm::normalize(blend(coarseNormal)));
        }
    }
    mesh.triangles.reserve(2 * mesh.positions.size());
    for (int a = 0; a < fineU; ++a) {
        for (int b = 0; b < fineV; ++b) {
            const auto index = [&](int x, int y) {
                return std::uint32_t(std::size_t(x % fineU) * fineV + std::size_t(y % fineV));
            };
            const std::uint32_t v00 = index(a, b), v10 = index(a + 1, b), v01 = index(a, b + 1),
                                v11 = index(a + 1, b + 1);
            // Counter-clockwise seen from outside.
            mesh.triangles.emplace_back(v00, v11, v10);
            mesh.triangles.emplace_back(v00, v01, v11);
        }
    }
    Model model;
    model.meshes.push_back(std::move(mesh));
    return model;
}

bool writeGlb(const Model& model, const std::filesystem::path& file, std::string& error) {
    std::string accessors, views, meshes, nodes;
    std::uint64_t offset = 0;
    int accessor = 0;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        const TriangleMesh& mesh = model.meshes[m];
        Bounds bounds;
        for (const glm::vec3& p : mesh.positions) bounds.extend(p);
        const std::uint64_t vertexBytes = mesh.positions.size() * 12;
        const std::uint64_t indexBytes = mesh.triangles.size() * 12;
        const auto view = [&](std::uint64_t bytes) {
            if (!views.empty()) views += ',';
            views += "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                     ",\"byteLength\":" + std::to_string(bytes) + "}";
            offset += bytes;
        };
        const auto number = [](float f) {
            char text[32];
            std::snprintf(text, sizeof text, "%.9g", double(f));
            return std::string(text);
        };
        const int view0 = accessor;
        view(vertexBytes);
        view(vertexBytes);
        view(indexBytes);
        const std::string count = std::to_string(mesh.positions.size());
        if (!accessors.empty()) accessors += ',';
        accessors += "{\"bufferView\":" + std::to_string(view0) +
                     ",\"componentType\":5126,\"count\":" + count + ",\"type\":\"VEC3\",\"min\":[" +
                     number(bounds.min.x) + "," + number(bounds.min.y) + "," +
                     number(bounds.min.z) + "],\"max\":[" + number(bounds.max.x) + "," +
                     number(bounds.max.y) + "," + number(bounds.max.z) + "]}";
        accessors += ",{\"bufferView\":" + std::to_string(view0 + 1) +
                     ",\"componentType\":5126,\"count\":" + count + ",\"type\":\"VEC3\"}";
        accessors +=
            ",{\"bufferView\":" + std::to_string(view0 + 2) +
            ",\"componentType\":5125,\"count\":" + std::to_string(3 * mesh.triangles.size()) +
            ",\"type\":\"SCALAR\"}";
        if (!meshes.empty()) meshes += ',';
        meshes += "{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(view0) +
                  ",\"NORMAL\":" + std::to_string(view0 + 1) +
                  "},\"indices\":" + std::to_string(view0 + 2) + "}]}";
        if (!nodes.empty()) nodes += ',';
        nodes += "{\"mesh\":" + std::to_string(m) + "}";
        accessor += 3;
    }
    std::string sceneNodes;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        if (m) sceneNodes += ',';
        sceneNodes += std::to_string(m);
    }
    std::string json =
        "{\"asset\":{\"version\":\"2.0\",\"generator\":\"flypath closedModel\"},"
        "\"buffers\":[{\"byteLength\":" +
        std::to_string(offset) + "}],\"bufferViews\":[" + views + "],\"accessors\":[" + accessors +
        "],\"meshes\":[" + meshes + "],\"nodes\":[" + nodes + "],\"scenes\":[{\"nodes\":[" +
        sceneNodes + "]}],\"scene\":0}";
    while (json.size() % 4 != 0) json += ' ';

    std::ofstream out(file, std::ios::binary);
    if (!out) {
        error = file.string() + ": cannot be created";
        return false;
    }
    const auto word = [&](std::uint32_t value) {
        const unsigned char bytes[4] = {
            static_cast<unsigned char>(value), static_cast<unsigned char>(value >> 8),
            static_cast<unsigned char>(value >> 16), static_cast<unsigned char>(value >> 24)};
        out.write(reinterpret_cast<const char*>(bytes), 4);
    };
    const std::uint64_t total = 12 + 8 + json.size() + 8 + offset;
    word(0x46546C67u);
    word(2);
    word(std::uint32_t(total));
    word(std::uint32_t(json.size()));
    word(0x4E4F534Au);
    out.write(json.data(), std::streamsize(json.size()));
    word(std::uint32_t(offset));
    word(0x004E4942u);
    for (const TriangleMesh& mesh : model.meshes) {
        out.write(reinterpret_cast<const char*>(mesh.positions.data()),
                  std::streamsize(mesh.positions.size() * 12));
        out.write(reinterpret_cast<const char*>(mesh.normals.data()),
                  std::streamsize(mesh.normals.size() * 12));
        out.write(reinterpret_cast<const char*>(mesh.triangles.data()),
                  std::streamsize(mesh.triangles.size() * 12));
    }
    if (!out) {
        error = file.string() + ": could not be written";
        return false;
    }
    return true;
}

namespace {

bool finish(std::ofstream& out, const std::filesystem::path& file, std::string& error) {
    out.close();
    if (out) return true;
    error = file.string() + ": could not be written";
    return false;
}

}  // namespace

bool writePly(const Model& model, const std::filesystem::path& file, std::string& error) {
    std::size_t vertices = 0, faces = 0;
    for (const TriangleMesh& mesh : model.meshes) {
        vertices += mesh.positions.size();
        faces += mesh.triangles.size();
    }
    std::ofstream out(file, std::ios::binary);
    if (!out) {
        error = file.string() + ": cannot be created";
        return false;
    }
    out << "ply\nformat binary_little_endian 1.0\ncomment flypath closedModel\nelement vertex "
        << vertices
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
           "property float ny\nproperty float nz\nelement face "
        << faces << "\nproperty list uchar int vertex_indices\nend_header\n";
    std::vector<float> row;
    for (const TriangleMesh& mesh : model.meshes) {
        row.clear();
        for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
            for (int k = 0; k < 3; ++k) row.push_back(mesh.positions[i][k]);
            for (int k = 0; k < 3; ++k) row.push_back(mesh.normals[i][k]);
        }
        out.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size() * 4));
    }
    std::vector<char> face(13);
    face[0] = 3;
    std::uint32_t base = 0;
    for (const TriangleMesh& mesh : model.meshes) {
        for (const glm::uvec3& t : mesh.triangles) {
            const std::uint32_t corners[3] = {base + t.x, base + t.y, base + t.z};
            std::memcpy(face.data() + 1, corners, 12);
            out.write(face.data(), 13);
        }
        base += std::uint32_t(mesh.positions.size());
    }
    return finish(out, file, error);
}

bool writeObj(const Model& model, const std::filesystem::path& file, std::string& error) {
    std::ofstream out(file, std::ios::binary);
    if (!out) {
        error = file.string() + ": cannot be created";
        return false;
    }
    out << "# flypath closedModel\n";
    char line[160];
    std::size_t base = 1;
    for (const TriangleMesh& mesh : model.meshes) {
        for (const glm::vec3& p : mesh.positions) {
            out.write(line, std::snprintf(line, sizeof line, "v %.7g %.7g %.7g\n", double(p.x),
                                          double(p.y), double(p.z)));
        }
        for (const glm::vec3& n : mesh.normals) {
            out.write(line, std::snprintf(line, sizeof line, "vn %.5g %.5g %.5g\n", double(n.x),
                                          double(n.y), double(n.z)));
        }
        for (const glm::uvec3& t : mesh.triangles) {
            const std::size_t a = base + t.x, b = base + t.y, c = base + t.z;
            out.write(line, std::snprintf(line, sizeof line, "f %zu//%zu %zu//%zu %zu//%zu\n", a, a,
                                          b, b, c, c));
        }
        base += mesh.positions.size();
    }
    return finish(out, file, error);
}

}  // namespace flypath
