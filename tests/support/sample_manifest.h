#pragma once
// A frame folder's manifest for the tests of the manifest and of the folder: four 16x8 PNG frames.
#include <string>

#include "flypath/assets/frame_manifest.h"

namespace flypath::testing {

inline FrameManifest sampleManifest() {
    return {.frames = 4,
            .width = 16,
            .height = 8,
            .spp = 1,
            .sampling = "centred-adaptive",
            .format = "png",
            .fps = 4.0,
            .seconds = 1.0,
            .pathSha256 = std::string(64, 'b'),
            .flypathVersion = "9.9.9",
            .isa = "sse2"};
}

}  // namespace flypath::testing
