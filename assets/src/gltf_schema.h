#pragma once
// The glTF 2.0 JSON schema, checked on the document's own JSON before tinygltf parses it (tinygltf
// ignores most properties of the wrong type in silence). Everything flypath reads is checked for
// its type, required properties and index ranges, as the Khronos validator reports them
// (TYPE_MISMATCH, UNDEFINED_PROPERTY, INVALID_INDEX, VALUE_NOT_IN_RANGE). A problem in what the
// geometry depends on is an error; a problem flypath can go on without (a material, a texture,
// a name, an extension it ignores) is a warning naming the element, and that element is removed
// from the JSON so that what tinygltf then parses is what the warning says flypath uses.
// Private to the assets module.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "flypath/core/expected.h"

namespace flypath::gltf {

// The URI a malformed image is replaced with (tinygltf refuses a file with an image it cannot
// parse); the loader never opens it, and the materials skip it in silence (already warned).
inline constexpr const char* kUnusableImageUri = "flypath-unusable-image";

struct SchemaResult {
    bool modified = false;  // elements were removed: the JSON must be written again for tinygltf
};

Expected<SchemaResult> checkSchema(nlohmann::json& document, const std::string& fileLabel,
                                   std::vector<std::string>& warnings);

}  // namespace flypath::gltf
