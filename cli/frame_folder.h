#pragma once
// A folder of rendered frames that many processes fill together (README "Splitting a render
// over many machines"). Its manifest, flypath-frames.json, written once by the first render,
// records every setting that changes pixels; every later render and `encode` checks against it,
// and every frame carries the manifest's id, so frames of different settings never mix.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "flypath/assets/image_io.h"

namespace flypath::cli {

inline constexpr const char* kManifestName = "flypath-frames.json";

struct FrameManifest {
    long frames = 0;
    int width = 0;
    int height = 0;
    int spp = 0;
    std::string sampling;  // the renderer's sample pattern
    std::string format;    // of the frames: "png" or "exr"
    double fps = 0.0;
    double seconds = 0.0;
    std::string pathSha256;  // of the path file's bytes
    std::string flypathVersion;
    std::string isa;  // the Embree kernels (README "Mixed CPUs")
};

std::string manifestToJson(const FrameManifest& manifest);
// Fails (exit 2) naming the file and the field.
FrameManifest manifestFromJson(const std::string& text, const std::string& name);
// A short hash of everything the manifest records; every frame carries it.
std::string manifestId(const FrameManifest& manifest);
// The text attributes a frame of this manifest carries: its id and ISA.
ImageText frameText(const FrameManifest& manifest);

// The folder's manifest, if it has one (a broken one fails, exit 2).
std::optional<FrameManifest> readManifest(const std::filesystem::path& folder);

// The settings a render into `folder` uses. A folder without a manifest gets `wanted` (written
// atomically: of many renders starting together, exactly one writes it and the others check
// against it). Otherwise `wanted` must match the manifest: every difference is named in one
// exit-2 error. With `isa` empty the folder's ISA is adopted when this CPU runs it.
FrameManifest claimFrameFolder(const std::filesystem::path& folder, FrameManifest wanted);

// Temporary files of writers that provably died (on this host, no such process), or with
// `everything` all of them (--clean: the caller says no render of the folder runs). Temporaries
// of live writers and of other hosts are kept.
struct TemporarySweep {
    long removed = 0;
    long kept = 0;
};
TemporarySweep sweepTemporaries(const std::filesystem::path& folder, bool everything);

// A frame file that is there and carries `text` (a frame of the folder's manifest).
bool frameIsComplete(const std::filesystem::path& file, const ImageText& text);

// "0-2, 7, 9-11" for sorted frame numbers.
std::string describeRanges(const std::vector<long>& frames);

// Encodes every frame of the folder into an MP4. Fails with exit 1 naming the missing frames
// (it never renders them) and exit 2 when the folder has no manifest, holds EXR frames, or
// holds frames of other settings or ISA than its manifest.
void encodeFrameFolder(const std::filesystem::path& folder, const std::filesystem::path& video,
                       bool quiet);

}  // namespace flypath::cli
