#include "bench_support.h"

#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "flypath/assets/scene_file.h"
#include "flypath/pipeline/scene_loader.h"

namespace flypath {

double processCpuSeconds() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
           1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// The built-in scene, built once for every benchmark that needs it; null (with the reason in
// `error`) when it cannot be loaded.
const RenderScene* builtInScene(std::string& error) {
    static std::string loadError;
    static const std::unique_ptr<RenderScene> scene = []() -> std::unique_ptr<RenderScene> {
        // FLYPATH_BENCH_SCENE measures another scene file with the same benchmarks.
        const char* override = std::getenv("FLYPATH_BENCH_SCENE");
        const Expected<std::filesystem::path> path =
            override ? Expected<std::filesystem::path>(std::filesystem::path(override))
                     : builtInScenePath();
        if (!path) {
            loadError = path.error().message;
            return nullptr;
        }
        Expected<SceneSettings> settings = loadSceneFile(*path);
        if (!settings) {
            loadError = settings.error().message;
            return nullptr;
        }
        settings->evaluation.width = 320;
        settings->evaluation.height = 240;
        Expected<RenderScene> built = loadRenderScene(std::move(settings).value());
        if (!built) {
            loadError = built.error().message;
            return nullptr;
        }
        return std::make_unique<RenderScene>(std::move(built).value());
    }();
    error = loadError;
    return scene.get();
}

// Viewpoints spread over the orbit and the initial height and pitch ranges, as the planner's
// root candidates and children are: a fixed, well-mixed sequence, so every run measures the
// same work.
std::vector<CameraConfig> sampleViewpoints(const SceneSettings& settings, int count) {
    const OrbitSettings& orbit = settings.orbit;
    const DistanceRange distances = distanceRange(orbit);
    const CameraSettings& camera = settings.camera;
    std::vector<CameraConfig> configs;
    for (int i = 0; i < count; ++i) {
        const double a = std::fmod(i * 0.618033988749895, 1.0);
        const double b = std::fmod(i * 0.754877666246693, 1.0);
        const double c = std::fmod(i * 0.569840290998053, 1.0);
        configs.push_back({orbit.arcDeg * i / count,
                           distances.min + a * (distances.max - distances.min),
                           camera.heightMin + b * (camera.heightMax - camera.heightMin),
                           camera.pitchMinDeg + c * (camera.pitchMaxDeg - camera.pitchMinDeg)});
    }
    return configs;
}

const RenderScene* builtInSceneOrSkip(benchmark::State& state) {
    std::string error;
    const RenderScene* scene = builtInScene(error);
    if (!scene) state.SkipWithError(("built-in scene: " + error).c_str());
    return scene;
}

}  // namespace flypath
