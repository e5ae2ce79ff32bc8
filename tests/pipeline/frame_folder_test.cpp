// A folder of frames many renders fill: the first claim writes the manifest and adopts this CPU's
// ISA, later claims must agree with it (every difference named), temporaries of dead writers go,
// and the census finds the frames missing or rendered with other settings.
#include "flypath/pipeline/frame_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include "flypath/core/atomic_file.h"
#include "flypath/renderer/render_scene.h"
#include "support/sample_manifest.h"
#include "support/test_support.h"

namespace flypath {
namespace {

// The sample with no ISA: the folder's, or this CPU's widest.
FrameManifest wantedManifest() {
    FrameManifest m = testing::sampleManifest();
    m.isa.clear();
    return m;
}

TEST(FrameFolder, TheFirstClaimWritesTheManifestAndLaterOnesAgreeWithIt) {
    const testing::TempDir dir;
    const Expected<FrameFolderClaim> first = claimFrameFolder(dir.path(), wantedManifest());
    ASSERT_TRUE(first) << first.error().message;
    EXPECT_TRUE(first->wroteManifest);
    EXPECT_EQ(first->manifest.isa, rayIsaName(widestRayIsa()));
    EXPECT_TRUE(std::filesystem::exists(dir / kFrameManifestName));

    const Expected<FrameFolderClaim> again = claimFrameFolder(dir.path(), wantedManifest());
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_FALSE(again->wroteManifest);
    EXPECT_EQ(frameManifestId(again->manifest), frameManifestId(first->manifest));
}

TEST(FrameFolder, AClaimWithOtherSettingsNamesEveryDifference) {
    const testing::TempDir dir;
    ASSERT_TRUE(claimFrameFolder(dir.path(), wantedManifest()));
    FrameManifest other = wantedManifest();
    other.width = 32;
    other.fps = 8.0;
    const Expected<FrameFolderClaim> claim = claimFrameFolder(dir.path(), other);
    ASSERT_FALSE(claim);
    EXPECT_EQ(claim.error().kind, Error::Kind::BadInput);
    const std::string& message = claim.error().message;
    EXPECT_NE(message.find("size 16x8 (this render: 32x8); fps 4 (this render: 8)"),
              std::string::npos)
        << message;
}

TEST(FrameFolder, AnUnknownIsaInTheManifestIsBadInput) {
    const testing::TempDir dir;
    FrameManifest odd = wantedManifest();
    odd.isa = "neon";
    ASSERT_TRUE(createFrameManifest(dir.path(), odd));
    const Expected<FrameFolderClaim> claim = claimFrameFolder(dir.path(), wantedManifest());
    ASSERT_FALSE(claim);
    EXPECT_NE(claim.error().message.find("isa: unknown ISA 'neon'"), std::string::npos);
}

TEST(FrameFolder, SweepRemovesOnlyTemporariesOfDeadWritersOnThisHost) {
    const testing::TempDir dir;
    const std::string host = temporaryHostTag();
    const std::string dead =
        ".frame_00000.png.tmp-" + host + "-" + std::to_string(testing::exitedProcessId()) + ".png";
    const std::string alive =
        ".frame_00001.png.tmp-" + host + "-" + std::to_string(long(::getpid())) + ".png";
    const std::string remote = ".frame_00002.png.tmp-node17_4026531836-4242.png";
    for (const std::string& name : {dead, alive, remote}) testing::writeText(dir / name, "half");
    testing::writeText(dir / "frame_00003.png", "a frame, not a temporary");

    const TemporarySweep sweep = sweepTemporaries(dir.path(), false);
    EXPECT_EQ(sweep.removed, 1);
    EXPECT_EQ(sweep.kept, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / dead));
    EXPECT_TRUE(std::filesystem::exists(dir / alive));

    const TemporarySweep everything = sweepTemporaries(dir.path(), true);
    EXPECT_EQ(everything.removed, 2);
    EXPECT_TRUE(std::filesystem::exists(dir / "frame_00003.png"));
}

TEST(FrameFolder, CensusFindsMissingFramesAndFramesOfOtherSettings) {
    const testing::TempDir dir;
    const Expected<FrameFolderClaim> claim = claimFrameFolder(dir.path(), wantedManifest());
    ASSERT_TRUE(claim) << claim.error().message;
    const FrameManifest& manifest = claim->manifest;
    ImageBuffers image;
    image.width = manifest.width;
    image.height = manifest.height;
    image.color.assign(4 * image.pixelCount(), 0.25f);
    ASSERT_TRUE(writePng(dir / frameFileName(0, "png"), image, frameText(manifest)).ok());
    FrameManifest other = manifest;
    other.isa = manifest.isa == "sse2" ? "avx2" : "sse2";
    ASSERT_TRUE(writePng(dir / frameFileName(1, "png"), image, frameText(other)).ok());
    ASSERT_TRUE(writePng(dir / frameFileName(3, "png"), image).ok());

    const Expected<FrameCensus> census = takeFrameCensus(dir.path(), manifest);
    ASSERT_TRUE(census) << census.error().message;
    EXPECT_EQ(census->missing, std::vector<long>{2});
    EXPECT_EQ(census->foreign, (std::vector<long>{1, 3}));
    EXPECT_EQ(census->foreignIsas, (std::vector<std::string>{other.isa, "none"}));
}

}  // namespace
}  // namespace flypath
