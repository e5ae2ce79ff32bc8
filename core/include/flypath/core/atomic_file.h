#pragma once
// Files are written under a temporary name in the destination folder and renamed when
// complete, so an interrupted write never leaves a truncated file under the final name.
#include <filesystem>
#include <string>

#include "flypath/core/expected.h"

namespace flypath {

// A temporary sibling of `target` that keeps its extension (writers pick the format by it):
// "dir/.frame_00001.png.tmp-1234.png".
std::filesystem::path temporarySibling(const std::filesystem::path& target);

// Checks that the folder of `target` exists and is writable; the error names the path.
Status checkWritableFolder(const std::filesystem::path& target);

// Moves the finished temporary file onto the target; on failure removes it.
Status commitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& target);

// Writes bytes to `target` through a temporary file.
Status writeFileAtomically(const std::filesystem::path& target, const std::string& bytes);

}  // namespace flypath
