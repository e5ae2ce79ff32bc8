// libFuzzer target: the path.json reader (pathFileFromJson); what it accepts must write back
// (pathFileToJson) to a file it accepts again.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "flypath/planner/path_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const flypath::Expected<flypath::PathFile> path = flypath::pathFileFromJson(text, "path.json");
    if (!path) return 0;
    if (!flypath::pathFileFromJson(flypath::pathFileToJson(*path), "rewritten.json")) std::abort();
    return 0;
}
