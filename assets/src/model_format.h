#pragma once
// What a model file is, from its first bytes before its name (docs/own_model.md "Formats"), and
// for the formats flypath does not read, the refusal that says how to convert them. Private to
// the assets module; model_loader.h is the public entry.
#include <filesystem>
#include <string>

#include "flypath/assets/model_loader.h"

namespace flypath {

// The format's name in messages ("STL", "COLLADA") and the extension Assimp is given for it.
const char* formatName(ModelFormat format);
const char* formatExtension(ModelFormat format);

// Why `file` (none of the formats flypath reads) is refused and how to convert it: "is a
// Blender file, which flypath does not read: ...". Without the file name in front.
std::string unreadableFormatReason(const std::filesystem::path& file);

}  // namespace flypath
