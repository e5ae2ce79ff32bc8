#pragma once
// The manifest of a folder of rendered frames, flypath-frames.json (docs/scale_out.md "Splitting a
// render over many machines"): every setting that changes pixels. Every frame carries the
// manifest's id in its header, so frames rendered with other settings are recognised and never
// mixed in.
#include <filesystem>
#include <optional>
#include <string>

#include "flypath/assets/image_io.h"
#include "flypath/core/expected.h"

namespace flypath {

inline constexpr const char* kFrameManifestName = "flypath-frames.json";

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
    std::string isa;  // the Embree kernels (docs/scale_out.md "Mixed CPUs")
};

std::string frameManifestToJson(const FrameManifest& manifest);
// Fails (Error::badInput) naming `name` and the field.
Expected<FrameManifest> frameManifestFromJson(const std::string& text, const std::string& name);
// The folder's manifest; nullopt when it has none, an error when it is unreadable or broken.
Expected<std::optional<FrameManifest>> readFrameManifest(const std::filesystem::path& folder);
// Writes the folder's manifest unless it has one: of many renders starting together exactly one
// writes it (true); the others get false and read the winner's.
Expected<bool> createFrameManifest(const std::filesystem::path& folder,
                                   const FrameManifest& manifest);

// A short hash of everything the manifest records; every frame carries it.
std::string frameManifestId(const FrameManifest& manifest);
// The text attributes a frame of this manifest carries: its id and ISA.
ImageText frameText(const FrameManifest& manifest);
// The ISA a frame's header records, "none" when it records none.
std::string frameIsa(const ImageHeader& header);
// Whether a frame's header carries every attribute of `text`.
bool frameCarries(const ImageHeader& header, const ImageText& text);
// A frame file that is there and carries `text` (a frame of the folder's manifest).
bool frameIsComplete(const std::filesystem::path& file, const ImageText& text);

// Frame f's file in the folder: "frame_00042.png".
std::string frameFileName(long frame, const std::string& format);
// The same names as a printf pattern ("frame_%05d.png"), for ffmpeg's image sequences.
std::string frameFilePattern(const std::string& format);

}  // namespace flypath
