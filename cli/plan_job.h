#pragma once
// Planning as `plan` and `run` share it.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "flypath/assets/path_file.h"
#include "flypath/renderer/render_scene.h"

namespace flypath::cli {

struct PlanOptions {
    std::string criterion;  // empty: the scene's
    std::optional<std::uint64_t> seed;
    std::optional<int> nodes;
    std::optional<int> batch;
    int bestOf = 1;
};
void addPlanOptions(CLI::App& app, PlanOptions& options);

// Plans on the scene with progress on stderr; the file's timing is filled in.
PathFile planToFile(const RenderScene& scene, const SceneReference& reference,
                    const PlanOptions& options, int threads, bool quiet);
SceneReference referenceFor(const SceneSettings& settings);

}  // namespace flypath::cli
