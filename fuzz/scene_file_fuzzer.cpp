// libFuzzer target: the scene JSON reader (loadSceneFile) on one file, next to a real model so
// that inputs naming "wreck.glb" get past the model check into the rest of the schema.
#include <cstdint>

#include "flypath/renderer/scene_settings.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const bool modelLinked = [] {
        std::error_code ec;
        std::filesystem::create_symlink(
            std::filesystem::path(FLYPATH_SOURCE_SCENES_DIR) / "shipwreck" / "wreck.glb",
            flypath::fuzzing::scratchFolder() / "wreck.glb", ec);
        return true;
    }();
    (void)modelLinked;
    const auto file = flypath::fuzzing::writeInput("scene.json", data, size);
    (void)flypath::loadSceneFile(file);
    return 0;
}
