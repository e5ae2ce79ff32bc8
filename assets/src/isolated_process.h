#pragma once
// Runs a piece of work in a forked child process under CPU-time, wall-clock and memory limits
// and hands its bytes back through a pipe: what the model loader does with the importers
// flypath does not own (Assimp), so that a crash, a hang or a runaway allocation in one is an
// error, never the end of the program. Private to the assets module.
//
// Fork safety: the child inherits one thread (the caller's). It must do nothing but `work`
// and exit: no TBB, no other thread's locks (glibc's malloc resets its own in the child).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "flypath/core/expected.h"

namespace flypath::isolation {

struct Limits {
    double cpuSeconds = 600.0;      // RLIMIT_CPU
    double wallSeconds = 0.0;       // 0: four times cpuSeconds
    std::uint64_t memoryBytes = 0;  // address space the child may add; 0: the physical memory
    // Names the limits take in messages ("the limit importSeconds (600)").
    std::string secondsName = "importSeconds";
};

// What a failed child did, phrased to follow "the OBJ importer failed on this file: ".
// Error::badInput for what the work did (a crash, a limit, its own error), Error::runtime when
// no child could be started.
Expected<std::vector<unsigned char>> runInChildProcess(
    const std::function<std::vector<unsigned char>()>& work, const Limits& limits);

// The machine's physical memory in bytes (the default memory limit).
std::uint64_t physicalMemoryBytes();

// Whether this build can limit a child's address space: the sanitizers reserve terabytes of it.
bool limitsAddressSpace();

}  // namespace flypath::isolation
