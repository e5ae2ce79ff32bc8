// A full disk or a read-only folder is an error naming the file, never a silent success, and
// leaves nothing behind. Uses small tmpfs mounts, so it needs root (skipped otherwise).
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "flypath/core/atomic_file.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::CommandResult;
using testing::runFlypath;
using testing::TempDir;

std::filesystem::path wreck() { return testing::builtInScene().parent_path() / "wreck.glb"; }

// A tmpfs of `kilobytes` at `folder`, filled to the last byte when `full`.
class SmallDisk {
public:
    SmallDisk(const std::filesystem::path& folder, int kilobytes, bool readOnly) : folder_(folder) {
        std::filesystem::create_directories(folder);
        const std::string options = "size=" + std::to_string(kilobytes) + "k";
        mounted_ = ::mount("tmpfs", folder.c_str(), "tmpfs", readOnly ? MS_RDONLY : 0,
                           options.c_str()) == 0;
    }
    ~SmallDisk() {
        if (mounted_) ::umount(folder_.c_str());
    }
    bool mounted() const { return mounted_; }
    void fill() {
        std::ofstream filler(folder_ / "filler", std::ios::binary);
        const std::string block(4096, 'x');
        while (filler.write(block.data(), std::streamsize(block.size()))) {
        }
    }
    // Every entry but the filler.
    std::vector<std::string> leftovers() const {
        std::vector<std::string> names;
        for (const auto& entry : std::filesystem::directory_iterator(folder_)) {
            if (entry.path().filename() != "filler") names.push_back(entry.path().filename());
        }
        return names;
    }

private:
    std::filesystem::path folder_;
    bool mounted_ = false;
};

// Each test with a 64 KiB tmpfs at dir/disk: full (FullDisk) or read-only (ReadOnlyDisk);
// skipped where it cannot be mounted.
template <bool kReadOnly>
class DiskTest : public ::testing::Test {
protected:
    void SetUp() override {
        if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
        if (!kReadOnly) disk.fill();
    }

    TempDir dir;
    SmallDisk disk{dir / "disk", 64, kReadOnly};
};
using FullDisk = DiskTest<false>;
using ReadOnlyDisk = DiskTest<true>;

// `flypath still` of the wreck in the studio, one sample a pixel, to `output`.
CommandResult still(const std::filesystem::path& output, const std::string& size) {
    return runFlypath({"still", "--model", wreck().string(), "--environment", "studio", "--camera",
                       "auto,auto,auto,auto", "--size", size, "--spp", "1", "-o", output.string()});
}

// The command failed, named `output`, and left nothing on the disk.
void expectFailureNaming(const CommandResult& result, const std::filesystem::path& output,
                         const SmallDisk& disk) {
    EXPECT_NE(result.exitCode, 0) << result.err;
    EXPECT_NE(result.err.find(output.string()), std::string::npos) << result.err;
    EXPECT_TRUE(disk.leftovers().empty());
}

TEST_F(FullDisk, WriteFileAtomicallyReportsAFullDiskAndLeavesNothing) {
    const Status status = writeFileAtomically(dir / "disk" / "a.json", std::string(10000, 'y'));
    ASSERT_FALSE(status);
    EXPECT_NE(status.error().message.find((dir / "disk" / "a.json").string()), std::string::npos)
        << status.error().message;
    EXPECT_NE(status.error().message.find("No space left on device"), std::string::npos)
        << status.error().message;
    EXPECT_TRUE(disk.leftovers().empty());
}

TEST_F(FullDisk, StillOnAFullDiskFailsWithThePath) {
    const auto output = dir / "disk" / "view.png";
    expectFailureNaming(still(output, "320x180"), output, disk);
}

TEST_F(FullDisk, PlanOnAFullDiskFailsWithThePath) {
    const std::string scene = R"({"subject": {"model": ")" + wreck().string() +
                              R"("}, "environment": "studio",
        "planner": {"nodes": 3, "root_candidates": 5}, "evaluation": {"size": [40, 30]}})";
    std::ofstream(dir / "scene.json") << scene;
    const auto output = dir / "disk" / "path.json";
    expectFailureNaming(
        runFlypath({"plan", (dir / "scene.json").string(), "-o", output.string(), "-q"}), output,
        disk);
}

TEST_F(ReadOnlyDisk, RenderIntoAReadOnlyFolderIsBadInputWithThePath) {
    const auto output = dir / "disk" / "view.png";
    const CommandResult result = still(output, "64x36");
    EXPECT_EQ(result.exitCode, 2) << result.err;
    EXPECT_NE(result.err.find(output.string()), std::string::npos) << result.err;
}

}  // namespace
}  // namespace flypath
