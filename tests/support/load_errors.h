#pragma once
// The message of a model load that must fail, checked to be a bad-input error (exit 2).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "flypath/assets/gltf_loader.h"
#include "flypath/assets/model_loader.h"

namespace flypath::testing {

inline std::string errorOf(const Expected<Model>& model) {
    if (model) return "(loaded without error)";
    EXPECT_EQ(model.error().kind, Error::Kind::BadInput);
    return model.error().message;
}

// loadModel's message for `file`, whatever its format.
inline std::string modelLoadError(const std::filesystem::path& file,
                                  const GltfLoadOptions& options = {}) {
    return errorOf(loadModel(file, options));
}

// loadGltf's message for `file`.
inline std::string gltfLoadError(const std::filesystem::path& file,
                                 const GltfLoadOptions& options = {}) {
    return errorOf(loadGltf(file, options));
}

}  // namespace flypath::testing
