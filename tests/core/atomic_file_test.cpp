// Atomic writes on a folder that many processes share: temporary names unique per host and
// process, owners judged dead only when provably so, errors with their real cause, and
// create-once files.
#include "flypath/core/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "support/test_support.h"

namespace flypath {
namespace {

TEST(AtomicFile, TemporaryNamesCarryHostAndProcessAndKeepTheExtension) {
    const auto temporary = temporarySibling("dir/frame_00001.png");
    EXPECT_EQ(temporary.parent_path(), "dir");
    EXPECT_EQ(temporary.extension(), ".png");
    const std::string name = temporary.filename().string();
    EXPECT_EQ(name, ".frame_00001.png.tmp-" + temporaryHostTag() + "-" +
                        std::to_string(::getpid()) + ".png");
    const auto owner = temporaryOwner(name);
    ASSERT_TRUE(owner);
    EXPECT_EQ(owner->host, temporaryHostTag());
    EXPECT_EQ(owner->pid, long(::getpid()));
    EXPECT_EQ(temporaryHostTag().find('-'), std::string::npos);
    EXPECT_EQ(temporaryHostTag().find('/'), std::string::npos);
}

TEST(AtomicFile, OwnersOfOtherNamesAreUnknown) {
    for (const std::string name :
         {"frame_00001.png", ".frame_00001.png.tmp-123.png", ".frame.png.tmp--5.png",
          ".frame.png.tmp-host-x.png", ".frame.png.tmp-host-12x.png", ".frame.png"}) {
        SCOPED_TRACE(name);
        EXPECT_FALSE(temporaryOwner(name));
    }
    const auto noExtension = temporaryOwner(".notes.tmp-node_7-42");
    ASSERT_TRUE(noExtension);
    EXPECT_EQ(noExtension->host, "node_7");
    EXPECT_EQ(noExtension->pid, 42);
}

TEST(AtomicFile, OnlyAnOwnerOnThisHostWithoutAProcessIsDead) {
    const long gone = testing::exitedProcessId();
    ASSERT_GT(gone, 0);
    EXPECT_TRUE(temporaryOwnerIsDead({temporaryHostTag(), gone}));
    EXPECT_FALSE(temporaryOwnerIsDead({temporaryHostTag(), long(::getpid())}));
    EXPECT_FALSE(temporaryOwnerIsDead({temporaryHostTag(), long(::getppid())}));
    EXPECT_FALSE(temporaryOwnerIsDead({"another-host_1", gone}));
}

TEST(AtomicFile, WritesCompleteFilesAndNamesTheCauseOfAFailure) {
    testing::TempDir dir;
    ASSERT_TRUE(writeFileAtomically(dir / "a.txt", "hello").ok());
    EXPECT_EQ(testing::readFile(dir / "a.txt"), "hello");
    const Status missingFolder = writeFileAtomically(dir / "nope" / "a.txt", "x");
    ASSERT_FALSE(missingFolder.ok());
    EXPECT_NE(missingFolder.error().message.find("does not exist"), std::string::npos);
}

TEST(AtomicFile, CommitReportsTheRenameErrorNotTheCleanUpsOne) {
    testing::TempDir dir;
    // The temporary vanished (another process removed it): the cause is ENOENT, and the message
    // must not read "Success" (what the clean-up's removal of the missing file left behind).
    const Status vanished = commitTemporary(dir / ".gone.tmp-x-1", dir / "target.txt");
    ASSERT_FALSE(vanished.ok());
    EXPECT_NE(vanished.error().message.find("No such file or directory"), std::string::npos)
        << vanished.error().message;
    EXPECT_EQ(vanished.error().message.find("Success"), std::string::npos);
    // Onto a folder that is not empty: the rename's own error, and the temporary is removed.
    std::filesystem::create_directories(dir / "full" / "inside");
    testing::writeText(dir / ".t.tmp-x-1", "x");
    const Status ontoFolder = commitTemporary(dir / ".t.tmp-x-1", dir / "full");
    ASSERT_FALSE(ontoFolder.ok());
    EXPECT_EQ(ontoFolder.error().message.find("Success"), std::string::npos)
        << ontoFolder.error().message;
    EXPECT_FALSE(std::filesystem::exists(dir / ".t.tmp-x-1"));
}

TEST(AtomicFile, CreateOnceNeverReplaces) {
    testing::TempDir dir;
    const auto first = createFileAtomically(dir / "m.json", "first");
    ASSERT_TRUE(first) << first.error().message;
    EXPECT_TRUE(*first);
    const auto second = createFileAtomically(dir / "m.json", "second");
    ASSERT_TRUE(second) << second.error().message;
    EXPECT_FALSE(*second);
    EXPECT_EQ(testing::readFile(dir / "m.json"), "first");
    // No temporary is left behind either way.
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
        names.push_back(entry.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"m.json"});
    EXPECT_FALSE(createFileAtomically(dir / "no" / "m.json", "x"));
}

}  // namespace
}  // namespace flypath
