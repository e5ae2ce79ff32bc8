#pragma once
// Helpers shared by the test suites: temporary folders, running the flypath binary.
#include <filesystem>
#include <functional>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "flypath/core/mesh.h"
#include "flypath/core/settings.h"

namespace flypath::testing {

// A fresh, empty folder under the build tree, unique per test; removed on destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }
    std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
    std::filesystem::path path_;
};

struct CommandResult {
    int exitCode = -1;
    std::string out;  // stdout
    std::string err;  // stderr
};

// Runs build/flypath with the arguments (no shell), capturing stdout and stderr.
CommandResult runFlypath(const std::vector<std::string>& args);
// Runs any program with arguments (no shell).
CommandResult runProgram(const std::string& program, const std::vector<std::string>& args);
// The id of a process that has exited (and been reaped): no process has it now.
long exitedProcessId();

std::string readFile(const std::filesystem::path& file);
void writeText(const std::filesystem::path& file, const std::string& text);
std::filesystem::path builtInScene();  // scenes/shipwreck/scene.json in the source tree

// A UV sphere's point: ring i of `rings` (theta = pi i / rings from the +y pole), segment j of
// `segments` (phi = 2 pi j / segments), and the unit direction there.
struct SpherePoint {
    int ring, segment;
    double theta, phi;
    glm::dvec3 unit;
};
// A UV sphere of `rings` x `segments` quads: `vertex` adds each of its (rings + 1) x
// (segments + 1) points to the mesh, ring by ring; the faces are counter-clockwise seen from
// outside.
TriangleMesh uvSphereMesh(int rings, int segments,
                          const std::function<void(TriangleMesh&, const SpherePoint&)>& vertex);

// A 4 x 3 x 4 box standing on the ground at the origin, flat-shaded, faces counter-clockwise
// seen from outside: a closed subject whose views have known answers.
Model boxModel();
// A studio scene for boxModel(): orbit radius 8-12 around its centre, 160x120 evaluations.
SceneSettings studioBoxSettings();

// Models generated for the framing and scale tests, each a few closed ellipsoids with vertex
// colours, in the model's own units times `scale` (resting on y = 0):
// a bunny-like scan (a lumpy body, head, ears; about 1.7 wide, 1.9 tall, 1.1 deep),
// a duck-like figure taller than wide (about 1.2 wide, 2.0 tall, 0.8 deep),
// and a long, low hull (about 5 long, 0.9 tall, 1 wide).
Model bunnyLikeModel(double scale = 1.0);
Model duckLikeModel(double scale = 1.0);
Model wideHullModel(double scale = 1.0);
// The scene `flypath --model` makes for a model (placed on the ground, orbit fitted to it).
SceneSettings modelSceneSettings(const std::string& environment = "underwater");

}  // namespace flypath::testing
