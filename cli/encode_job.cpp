#include "encode_job.h"

#include <fmt/format.h>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "flypath/assets/frame_manifest.h"
#include "flypath/pipeline/frame_folder.h"
#include "interrupt.h"
#include "video.h"

namespace flypath::cli {

namespace {

// "0-2, 7, 9-11" for sorted frame numbers.
std::string describeRanges(const std::vector<long>& frames) {
    std::string out;
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        if (!out.empty()) out += ", ";
        out += std::to_string(frames[i]);
        if (j > i) out += "-" + std::to_string(frames[j]);
        i = j + 1;
    }
    return out;
}

FrameManifest encodableManifest(const std::filesystem::path& folder) {
    const std::filesystem::path file = folder / kFrameManifestName;
    const std::optional<FrameManifest> manifest = orFail(readFrameManifest(folder));
    if (!manifest) {
        std::error_code ec;
        fail(Error::badInput(std::filesystem::is_directory(folder, ec)
                                 ? file.string() + ": no frame manifest; encode takes a folder "
                                                   "that flypath render wrote"
                                 : folder.string() + ": no such folder"));
    }
    if (manifest->format != "png") {
        fail(Error::badInput(file.string() + ": the frames are " + manifest->format +
                             "; encode takes PNG frames (render --format png)"));
    }
    return *manifest;
}

}  // namespace

void encodeFrameFolder(const std::filesystem::path& folder, const std::filesystem::path& video,
                       bool quiet) {
    const FrameManifest manifest = encodableManifest(folder);
    checkOutputFile(video, {".mp4"});
    const FrameCensus census = orFail(takeFrameCensus(folder, manifest));
    if (!census.missing.empty()) {
        fail(Error::runtime(folder.string() + ": " + std::to_string(census.missing.size()) +
                            " of " + std::to_string(manifest.frames) +
                            " frames missing: " + describeRanges(census.missing) +
                            "; render them first (encode never renders)"));
    }
    if (!census.foreign.empty()) {
        const std::string isas =
            census.foreignIsas.empty()
                ? ""
                : fmt::format(" (ISA {}, the manifest's {}: ISAs never mix in one video)",
                              fmt::join(census.foreignIsas, ", "), manifest.isa);
        fail(Error::badInput(folder.string() + ": frames " + describeRanges(census.foreign) +
                             " were not rendered with the settings of " + kFrameManifestName +
                             isas + "; remove them and render them again"));
    }
    const Status encoded = encodePngSequence(video, (folder / frameFilePattern("png")).string(), 0,
                                             manifest.frames, manifest.fps);
    throwIfInterrupted("the frames are kept; the unfinished video was removed");
    orFail(encoded);
    if (!quiet) std::fprintf(stderr, "encode: %s\n", video.string().c_str());
}

}  // namespace flypath::cli
