#pragma once
// SHA-256 (FIPS 180-4), for recognising inputs by their contents.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "flypath/core/expected.h"

namespace flypath {

class Sha256 {
public:
    Sha256();
    void update(const void* data, std::size_t size);
    void update(const std::string& bytes) { update(bytes.data(), bytes.size()); }
    std::string hex();  // the digest as 64 lower-case hex digits; ends the hash

private:
    void block(const std::uint8_t* data);
    std::uint32_t state_[8];
    std::uint8_t buffer_[64];
    std::size_t buffered_ = 0;
    std::uint64_t length_ = 0;
};

std::string sha256Hex(const std::string& bytes);
// The hash of a file's contents; the error names the file.
Expected<std::string> sha256File(const std::filesystem::path& file);

}  // namespace flypath
