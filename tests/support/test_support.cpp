#include "support/test_support.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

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

    std::vector<std::string> argvStorage;
    argvStorage.push_back(program);
    argvStorage.insert(argvStorage.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argvStorage) argv.push_back(a.data());
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    posix_spawn_file_actions_addopen(&actions, 2, errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                     0644);
    pid_t pid = 0;
    CommandResult result;
    if (posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ) != 0) {
        posix_spawn_file_actions_destroy(&actions);
        result.err = "could not start " + program;
        return result;
    }
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    waitpid(pid, &status, 0);
    result.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = readFile(outFile);
    result.err = readFile(errFile);
    return result;
}

CommandResult runFlypath(const std::vector<std::string>& args) {
    return runProgram(FLYPATH_BINARY, args);
}

std::filesystem::path builtInScene() {
    return std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "shipwreck" / "scene.json";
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

}  // namespace flypath::testing
