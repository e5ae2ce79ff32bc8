#include "support/test_support.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <glm/gtc/constants.hpp>
#include <sstream>
#include <stdexcept>

#include "flypath/assets/scene_file.h"
#include "support/child_process.h"

namespace flypath::testing {

namespace {
std::string uniqueName() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "t";
    for (char& c : name) {
        if (c == '/') c = '_';
    }
    return name + "." + std::to_string(::getpid()) + "." + std::to_string(counter++);
}
}  // namespace

TempDir::TempDir() {
    path_ = std::filesystem::path(FLYPATH_TEST_TMP) / uniqueName();
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
}

std::string readFile(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    return buffer.str();
}

void writeText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary) << text;
}

CommandResult runProgram(const std::string& program, const std::vector<std::string>& args) {
    TempDir scratch;
    const auto outFile = scratch / "stdout";
    const auto errFile = scratch / "stderr";

    CommandResult result;
    ChildProcess child(program, args, outFile, errFile);
    if (!child.started()) {
        result.err = "could not start " + program;
        return result;
    }
    result.exitCode = child.wait().value_or(-1);
    result.out = readFile(outFile);
    result.err = readFile(errFile);
    return result;
}

long exitedProcessId() {
    ChildProcess child("/bin/true", {}, "/dev/null", "/dev/null");
    child.wait();
    return long(child.pid());
}

CommandResult runFlypath(const std::vector<std::string>& args) {
    return runProgram(FLYPATH_BINARY, args);
}

std::filesystem::path builtInScene() {
    return std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "shipwreck" / "scene.json";
}

TriangleMesh uvSphereMesh(int rings, int segments,
                          const std::function<void(TriangleMesh&, const SpherePoint&)>& vertex) {
    TriangleMesh mesh;
    for (int i = 0; i <= rings; ++i) {
        const double theta = glm::pi<double>() * i / rings;
        for (int j = 0; j <= segments; ++j) {
            const double phi = glm::two_pi<double>() * j / segments;
            const glm::dvec3 unit{std::sin(theta) * std::cos(phi), std::cos(theta),
                                  std::sin(theta) * std::sin(phi)};
            vertex(mesh, {i, j, theta, phi, unit});
        }
    }
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            const auto a = unsigned(i * (segments + 1) + j), b = a + 1,
                       c = a + unsigned(segments + 1), d = c + 1;
            mesh.triangles.push_back({a, b, c});
            mesh.triangles.push_back({b, d, c});
        }
    }
    return mesh;
}

Model boxModel() {
    const glm::vec3 lo{-2.0f, 0.0f, -2.0f};
    const glm::vec3 hi{2.0f, 3.0f, 2.0f};
    TriangleMesh mesh;
    auto face = [&](glm::vec3 normal, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d) {
        const auto base = static_cast<unsigned>(mesh.positions.size());
        for (const glm::vec3& p : {a, b, c, d}) {
            mesh.positions.push_back(p);
            mesh.normals.push_back(normal);
        }
        mesh.triangles.push_back({base, base + 1, base + 2});
        mesh.triangles.push_back({base, base + 2, base + 3});
    };
    // Counter-clockwise seen from outside.
    face({1, 0, 0}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {hi.x, lo.y, hi.z});
    face({-1, 0, 0}, {lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z},
         {lo.x, hi.y, lo.z});
    face({0, 1, 0}, {lo.x, hi.y, lo.z}, {lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z});
    face({0, -1, 0}, {lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, lo.y, hi.z},
         {lo.x, lo.y, hi.z});
    face({0, 0, 1}, {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z});
    face({0, 0, -1}, {lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z},
         {hi.x, lo.y, lo.z});
    Model model;
    model.meshes.push_back(std::move(mesh));
    return model;
}

SceneSettings studioBoxSettings() {
    SceneSettings settings;
    settings.environment = EnvironmentType::Studio;
    settings.orbit.centre = {0.0, 1.5, 0.0};
    settings.orbit.centreGiven = true;
    settings.orbit.radiusMin = 8.0;
    settings.orbit.radiusMax = 12.0;
    settings.orbit.zScale = 1.0;
    settings.orbit.minClearance = 1.0;
    settings.camera.fovDeg = 50.0;
    settings.evaluation.width = 160;
    settings.evaluation.height = 120;
    return settings;
}

namespace {

struct Ellipsoid {
    glm::dvec3 centre;
    glm::dvec3 radii;
    glm::dvec3 colour;   // linear
    double lumps = 0.0;  // relative bumpiness of the surface
};

// A UV sphere stretched to each ellipsoid, bumped by a few sines (a scan is never smooth),
// coloured with soft bands; positions times `scale`.
Model ellipsoidsModel(const std::vector<Ellipsoid>& parts, double scale) {
    constexpr int kRings = 20, kSegments = 32;
    Model model;
    for (const Ellipsoid& part : parts) {
        // Bumped by a few sines, coloured with soft bands.
        TriangleMesh mesh =
            uvSphereMesh(kRings, kSegments, [&](TriangleMesh& m, const SpherePoint& at) {
                const double bump = 1.0 + part.lumps * (std::sin(5.0 * at.phi + 2.0 * at.theta) *
                                                        std::sin(3.0 * at.theta));
                const glm::dvec3 p = part.centre + part.radii * at.unit * bump;
                m.positions.push_back(glm::vec3(p * scale));
                m.normals.push_back(glm::vec3(glm::normalize(at.unit / part.radii)));
                const double band = 0.8 + 0.2 * std::sin(9.0 * at.theta + 4.0 * at.phi);
                m.colors.push_back(glm::vec4(glm::vec3(part.colour * band), 1.0f));
            });
        model.meshes.push_back(std::move(mesh));
    }
    return model;
}

}  // namespace

Model bunnyLikeModel(double scale) {
    const glm::dvec3 fur{0.42, 0.36, 0.30};
    return ellipsoidsModel({{{0.0, 0.55, 0.0}, {0.75, 0.55, 0.55}, fur, 0.06},
                            {{0.62, 1.05, 0.0}, {0.36, 0.33, 0.32}, fur * 1.1, 0.04},
                            {{0.55, 1.55, 0.13}, {0.09, 0.36, 0.12}, fur * 0.9, 0.02},
                            {{0.5, 1.52, -0.14}, {0.09, 0.34, 0.12}, fur * 0.9, 0.02},
                            {{-0.78, 0.55, 0.0}, {0.16, 0.16, 0.16}, {0.6, 0.58, 0.55}, 0.0}},
                           scale);
}

Model duckLikeModel(double scale) {
    const glm::dvec3 yellow{0.80, 0.62, 0.05};
    return ellipsoidsModel({{{0.0, 0.62, 0.0}, {0.52, 0.62, 0.40}, yellow, 0.03},
                            {{0.15, 1.58, 0.0}, {0.36, 0.40, 0.34}, yellow, 0.02},
                            {{0.55, 1.52, 0.0}, {0.25, 0.07, 0.13}, {0.75, 0.25, 0.04}, 0.0}},
                           scale);
}

Model wideHullModel(double scale) {
    const glm::dvec3 rust{0.45, 0.25, 0.15};
    return ellipsoidsModel({{{0.0, 0.35, 0.0}, {2.5, 0.35, 0.5}, rust, 0.02},
                            {{-1.0, 0.75, 0.0}, {0.5, 0.2, 0.35}, {0.5, 0.5, 0.45}, 0.0}},
                           scale);
}

SceneSettings modelSceneSettings(const std::string& environment) {
    return sceneForModel("generated.glb", *parseEnum<EnvironmentType>(environment));
}

}  // namespace flypath::testing
