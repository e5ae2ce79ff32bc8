#pragma once
// Encoding a folder of frames into an MP4, as `encode` and `render --video` share it.
#include <filesystem>

namespace flypath::cli {

// Encodes every frame of the folder into an MP4. Fails with exit 1 naming the missing frames
// (it never renders them) and exit 2 when the folder has no manifest, holds EXR frames, or
// holds frames of other settings or ISA than its manifest.
void encodeFrameFolder(const std::filesystem::path& folder, const std::filesystem::path& video,
                       bool quiet);

}  // namespace flypath::cli
