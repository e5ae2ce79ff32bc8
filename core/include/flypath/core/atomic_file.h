#pragma once
// Files are written under a temporary name in the destination folder and renamed when
// complete, so an interrupted write never leaves a truncated file under the final name.
// Temporary names carry the writer's host and process id, so processes on many machines can
// share one folder (docs/scale_out.md "Splitting a render over many machines").
#include <filesystem>
#include <optional>
#include <string>

#include "flypath/core/expected.h"

namespace flypath {

// A temporary sibling of `target` that keeps its extension (writers pick the format by it) and
// names its writer: "dir/.frame_00001.png.tmp-HOST-PID.png". Unique per process and host
// (several writers in one process write different targets).
std::filesystem::path temporarySibling(const std::filesystem::path& target);

// The writer a temporary name records: host (as in temporaryHostTag()) and process id.
struct TemporaryOwner {
    std::string host;
    long pid = 0;
};
// The owner of a name temporarySibling made; nullopt for any other name.
std::optional<TemporaryOwner> temporaryOwner(const std::string& fileName);
// This machine's tag in temporary names: the host name (characters other than letters, digits,
// '.' and '_' replaced by '_') and the PID namespace, so containers that share a host name but
// not their process ids never judge each other's processes.
const std::string& temporaryHostTag();
// True only when the owner provably no longer runs: it is on this host (same tag) and no
// process has its id. Owners on other hosts are never judged dead.
bool temporaryOwnerIsDead(const TemporaryOwner& owner);

// Checks that the folder of `target` exists and is writable; the error names the path.
Status checkWritableFolder(const std::filesystem::path& target);

// Moves the finished temporary file onto the target; on failure removes it and reports why the
// move failed (the rename's errno, not the removal's).
Status commitTemporary(const std::filesystem::path& temporary, const std::filesystem::path& target);

// Writes bytes to `target` through a temporary file.
Status writeFileAtomically(const std::filesystem::path& target, const std::string& bytes);

// Writes bytes to `target` through a temporary file only if `target` does not exist, atomically
// even between processes on a shared folder (link(2) never replaces a file). Returns false, and
// writes nothing, when `target` already exists.
Expected<bool> createFileAtomically(const std::filesystem::path& target, const std::string& bytes);

}  // namespace flypath
