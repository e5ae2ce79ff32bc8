#pragma once
// Rendering the fly-through along a planned path, as `render` and `run` share it.
#include <filesystem>
#include <string>

#include "flypath/assets/path_file.h"
#include "flypath/pipeline/playback.h"
#include "flypath/renderer/render_scene.h"

namespace flypath::cli {

// Size, rate, duration and samples of the frames: the scene's render settings.
using FrameSettings = RenderSettings;

// Frame f's image at time f / fps.
void renderFrame(RenderScene& scene, const CameraPose& pose, long frame,
                 const FrameSettings& settings, ImageBuffers& out);

struct FrameRange {
    long begin = 0;
    long end = 0;  // exclusive
};

// Renders frames [range) into folder as frame_NNNNN.png|exr, skipping complete frames already
// there; each file is written under a temporary name and renamed when complete.
void renderFrameFiles(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                      FrameRange range, const std::filesystem::path& folder,
                      const std::string& format, bool quiet);

// Renders every frame straight into an MP4 (no frame files).
void renderVideo(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                 const std::filesystem::path& video, bool quiet);

std::string frameFileName(long frame, const std::string& format);

}  // namespace flypath::cli
