#pragma once
// A folder of rendered frames that many processes fill together (docs/scale_out.md "Splitting a
// render over many machines"): the first render writes its manifest, every later render and
// `encode` check against it, and each frame file is judged by the manifest id in its header.
#include <filesystem>
#include <string>
#include <vector>

#include "flypath/assets/frame_manifest.h"
#include "flypath/core/expected.h"

namespace flypath {

struct FrameFolderClaim {
    FrameManifest manifest;      // the folder's
    bool wroteManifest = false;  // this claim created it
};

// The settings a render into `folder` uses: `wanted` for a folder without a manifest (of many
// renders starting together exactly one writes it), else the manifest, which `wanted` must match
// (one bad-input error names every difference, or an ISA this CPU cannot run). An empty
// `wanted.isa` takes the folder's, or for a new folder the widest this CPU runs.
Expected<FrameFolderClaim> claimFrameFolder(const std::filesystem::path& folder,
                                            const FrameManifest& wanted);

// Temporary files of writers that provably died (on this host, no such process), or with
// `everything` all of them (the caller says no render of the folder runs). Temporaries of live
// writers and of other hosts are kept.
struct TemporarySweep {
    long removed = 0;
    long kept = 0;
};
TemporarySweep sweepTemporaries(const std::filesystem::path& folder, bool everything);

// The frames of a manifest that are not there, and those there that are not of its settings
// (another size, id or ISA), with the ISAs those record other than the manifest's.
struct FrameCensus {
    std::vector<long> missing;
    std::vector<long> foreign;
    std::vector<std::string> foreignIsas;
};
// Fails when a frame's header cannot be read.
Expected<FrameCensus> takeFrameCensus(const std::filesystem::path& folder,
                                      const FrameManifest& manifest);

}  // namespace flypath
