#pragma once
// H.264 (yuv420p) MP4 through the ffmpeg program, written to a temporary name and renamed
// when complete.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "flypath/core/expected.h"

namespace flypath::cli {

// Streams raw RGB frames into ffmpeg's stdin.
class VideoEncoder {
public:
    VideoEncoder() = default;
    VideoEncoder(const VideoEncoder&) = delete;
    VideoEncoder& operator=(const VideoEncoder&) = delete;
    ~VideoEncoder();  // abandons an unfinished video: kills ffmpeg, removes the temporary file

    Status open(const std::filesystem::path& file, int width, int height, double fps);
    Status write(const std::vector<std::uint8_t>& rgb);
    Status finish();

private:
    std::filesystem::path file_;
    std::filesystem::path temporary_;
    std::filesystem::path log_;
    int pid_ = -1;
    int pipe_ = -1;
    std::size_t frameBytes_ = 0;
};

// Encodes an existing numbered PNG sequence (pattern like "DIR/frame_%05d.png").
Status encodePngSequence(const std::filesystem::path& file, const std::string& pattern,
                         long firstFrame, long frames, double fps);

}  // namespace flypath::cli
