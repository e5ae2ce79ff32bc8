#pragma once
// Reading back the glTF files flypath writes (the camera animation), with tinygltf as any other
// glTF consumer would, for the tests that check them.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace flypath::testing {

// The file as tinygltf loads it (.glb binary, else JSON); a failure fails the test.
inline tinygltf::Model loadWrittenGltf(const std::filesystem::path& file) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string error, warning;
    const bool ok = file.extension() == ".glb"
                        ? loader.LoadBinaryFromFile(&model, &error, &warning, file.string())
                        : loader.LoadASCIIFromFile(&model, &error, &warning, file.string());
    EXPECT_TRUE(ok) << file << ": " << error;
    return model;
}

// The values of a float accessor, tightly packed or strided.
inline std::vector<float> accessorFloats(const tinygltf::Model& model, int index) {
    const tinygltf::Accessor& accessor = model.accessors.at(std::size_t(index));
    EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const tinygltf::BufferView& view = model.bufferViews.at(std::size_t(accessor.bufferView));
    const tinygltf::Buffer& buffer = model.buffers.at(std::size_t(view.buffer));
    const std::size_t components = std::size_t(tinygltf::GetNumComponentsInType(accessor.type));
    const std::size_t stride = view.byteStride ? view.byteStride : components * sizeof(float);
    std::vector<float> values(accessor.count * components);
    for (std::size_t i = 0; i < accessor.count; ++i) {
        std::memcpy(&values[i * components],
                    buffer.data.data() + view.byteOffset + accessor.byteOffset + i * stride,
                    components * sizeof(float));
    }
    return values;
}

}  // namespace flypath::testing
