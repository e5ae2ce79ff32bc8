#pragma once
// Rendering the fly-through along a planned path, as `render` and `run` share it.
#include <filesystem>
#include <string>

#include "flypath/assets/image_io.h"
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

// Renders the listed frames into folder as frame_NNNNN.png|exr, each carrying `text` in its
// header, skipping the frames already there with the same text; each file is written under a
// temporary name and renamed when complete.
void renderFrameFiles(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                      const std::vector<long>& frames, const std::filesystem::path& folder,
                      const std::string& format, const ImageText& text, bool quiet);

// Renders every frame straight into an MP4 (no frame files).
void renderVideo(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                 const std::filesystem::path& video, bool quiet);

}  // namespace flypath::cli
