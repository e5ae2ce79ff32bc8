#pragma once
// The message of a model load that must fail, checked to be a bad-input error (exit 2), and the
// model of a load that must succeed with one warning.
#include <gtest/gtest.h>

#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "flypath/assets/gltf_loader.h"
#include "flypath/assets/model_loader.h"

namespace flypath::testing {

inline std::string errorOf(const Expected<Model>& model) {
    if (model) return "(loaded without error)";
    EXPECT_EQ(model.error().kind, Error::Kind::BadInput);
    return model.error().message;
}

// That `message` is about `file` (it starts with its name) and mentions each of `parts`.
inline void expectErrorMentions(const std::string& message, const std::filesystem::path& file,
                                std::initializer_list<std::string> parts) {
    EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0u) << message;
    for (const std::string& part : parts) {
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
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

// loadGltf's model for `file`, which must load with exactly one warning, naming each of
// `mentions`; nullopt (and a test failure) otherwise.
inline std::optional<Model> gltfWithOneWarning(const std::filesystem::path& file,
                                               const std::vector<std::string>& mentions) {
    Expected<Model> model = loadGltf(file);
    EXPECT_TRUE(model) << (model ? "" : model.error().message);
    if (!model) return std::nullopt;
    EXPECT_EQ(model->warnings.size(), 1u);
    if (model->warnings.size() != 1) return std::nullopt;
    for (const std::string& mention : mentions) {
        EXPECT_NE(model->warnings[0].find(mention), std::string::npos) << model->warnings[0];
    }
    return std::move(model).value();
}

}  // namespace flypath::testing
