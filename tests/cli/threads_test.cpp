// The default thread count: the CPUs of the process's affinity mask (taskset, a batch system's
// binding), at most SLURM_CPUS_PER_TASK; --threads overrides both. path.json's timing.threads
// shows what plan used.
#include <gtest/gtest.h>
#include <sched.h>

#include <memory>

#include "cli/cli_fixtures.h"

namespace flypath {
namespace {

using namespace cli_testing;

class DefaultThreads : public ::testing::Test {
protected:
    void SetUp() override { scene = writeSmallScene(folder.path()); }

    // The threads `plan` used, run through env(1) with `environment` (VAR=value words) and
    // `prefix` (a program such as taskset and its arguments) before flypath.
    int planThreads(const std::vector<std::string>& environment,
                    const std::vector<std::string>& prefix = {},
                    const std::vector<std::string>& options = {}) {
        std::vector<std::string> command = {"-u", "SLURM_CPUS_PER_TASK"};
        command.insert(command.end(), environment.begin(), environment.end());
        command.insert(command.end(), prefix.begin(), prefix.end());
        const auto file = folder / "path.json";
        command.insert(command.end(),
                       {FLYPATH_BINARY, "plan", scene.string(), "-o", file.string(), "--quiet"});
        command.insert(command.end(), options.begin(), options.end());
        const CommandResult result = flypath::testing::runProgram("/usr/bin/env", command);
        EXPECT_EQ(result.exitCode, 0) << describe(result);
        return result.exitCode == 0 ? readJson(file)["timing"]["threads"].get<int>() : -1;
    }

    static int affinityCpus() {
        cpu_set_t mask;
        CPU_ZERO(&mask);
        return ::sched_getaffinity(0, sizeof mask, &mask) == 0 ? CPU_COUNT(&mask) : 1;
    }

    TempDir folder;
    std::filesystem::path scene;
};

TEST_F(DefaultThreads, FollowTheAffinityMask) {
    EXPECT_EQ(planThreads({}), affinityCpus());
    if (!std::filesystem::exists("/usr/bin/taskset")) GTEST_SKIP() << "no taskset";
    EXPECT_EQ(planThreads({}, {"/usr/bin/taskset", "-c", "0"}), 1);
}

TEST_F(DefaultThreads, AtMostSlurmCpusPerTask) {
    EXPECT_EQ(planThreads({"SLURM_CPUS_PER_TASK=1"}), 1);
    // More than the mask allows, or not a count: the mask decides.
    EXPECT_EQ(planThreads({"SLURM_CPUS_PER_TASK=4096"}), affinityCpus());
    EXPECT_EQ(planThreads({"SLURM_CPUS_PER_TASK=two"}), affinityCpus());
    // --threads overrides.
    EXPECT_EQ(planThreads({"SLURM_CPUS_PER_TASK=1"}, {}, {"--threads", "3"}), 3);
}

}  // namespace
}  // namespace flypath
