// The frame folder's manifest: its JSON read back as written, errors naming the field, the id
// every frame carries, exactly-once creation, and the frame file names.
#include "flypath/assets/frame_manifest.h"

#include <gtest/gtest.h>

#include "support/sample_manifest.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::sampleManifest;

TEST(FrameManifest, JsonListsTheFieldsInOrderAndReadsBack) {
    const FrameManifest m = sampleManifest();
    const std::string text = frameManifestToJson(m);
    EXPECT_EQ(text,
              "{\n"
              "  \"format\": \"flypath-frames\",\n"
              "  \"version\": 1,\n"
              "  \"frames\": 4,\n"
              "  \"size\": [\n    16,\n    8\n  ],\n"
              "  \"spp\": 1,\n"
              "  \"sampling\": \"centred-adaptive\",\n"
              "  \"frame_format\": \"png\",\n"
              "  \"fps\": 4.0,\n"
              "  \"seconds\": 1.0,\n"
              "  \"path_sha256\": \"" +
                  std::string(64, 'b') +
                  "\",\n"
                  "  \"flypath_version\": \"9.9.9\",\n"
                  "  \"isa\": \"sse2\"\n"
                  "}\n");
    const Expected<FrameManifest> back = frameManifestFromJson(text, "m.json");
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(frameManifestToJson(*back), text);
}

TEST(FrameManifest, BrokenFilesNameTheFileAndTheField) {
    const Expected<FrameManifest> syntax = frameManifestFromJson("{", "m.json");
    ASSERT_FALSE(syntax);
    EXPECT_NE(syntax.error().message.find("m.json: not valid JSON"), std::string::npos);

    const Expected<FrameManifest> missing =
        frameManifestFromJson("{\"format\": \"flypath-frames\", \"version\": 1}", "m.json");
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().message, "m.json: frames: missing or of the wrong type");
    EXPECT_EQ(missing.error().kind, Error::Kind::BadInput);

    std::string text = frameManifestToJson(sampleManifest());
    text.replace(text.find("\"png\""), 5, "\"jpg\"");
    const Expected<FrameManifest> format = frameManifestFromJson(text, "m.json");
    ASSERT_FALSE(format);
    EXPECT_EQ(format.error().message, "m.json: frame_format: expected \"png\" or \"exr\"");

    FrameManifest zero = sampleManifest();
    zero.spp = 0;
    const Expected<FrameManifest> range =
        frameManifestFromJson(frameManifestToJson(zero), "m.json");
    ASSERT_FALSE(range);
    EXPECT_EQ(range.error().message, "m.json: spp: out of range");
}

TEST(FrameManifest, EveryFieldChangesTheId) {
    const FrameManifest m = sampleManifest();
    const std::string id = frameManifestId(m);
    EXPECT_EQ(id.size(), 16u);
    FrameManifest other = m;
    other.spp = 2;
    EXPECT_NE(frameManifestId(other), id);
    other = m;
    other.isa = "avx2";
    EXPECT_NE(frameManifestId(other), id);
    const ImageText text = frameText(m);
    ASSERT_EQ(text.size(), 2u);
    EXPECT_EQ(text[0].second, id);
    EXPECT_EQ(text[1].second, "sse2");
}

TEST(FrameManifest, IsCreatedOnceAndReadBack) {
    const testing::TempDir dir;
    const Expected<std::optional<FrameManifest>> none = readFrameManifest(dir.path());
    ASSERT_TRUE(none) << none.error().message;
    EXPECT_FALSE(*none);

    const FrameManifest m = sampleManifest();
    const Expected<bool> first = createFrameManifest(dir.path(), m);
    ASSERT_TRUE(first) << first.error().message;
    EXPECT_TRUE(*first);
    FrameManifest second = m;
    second.frames = 5;
    const Expected<bool> again = createFrameManifest(dir.path(), second);
    ASSERT_TRUE(again) << again.error().message;
    EXPECT_FALSE(*again);

    const Expected<std::optional<FrameManifest>> read = readFrameManifest(dir.path());
    ASSERT_TRUE(read && *read);
    EXPECT_EQ((*read)->frames, 4);
    EXPECT_EQ(testing::readFile(dir / kFrameManifestName), frameManifestToJson(m));
}

TEST(FrameFiles, AreNumberedWithFiveDigitsAndJudgedByTheirText) {
    EXPECT_EQ(frameFileName(42, "png"), "frame_00042.png");
    EXPECT_EQ(frameFileName(123456, "exr"), "frame_123456.exr");
    EXPECT_EQ(frameFilePattern("png"), "frame_%05d.png");

    const testing::TempDir dir;
    ImageBuffers image;
    image.width = 8;
    image.height = 4;
    image.color.assign(4 * image.pixelCount(), 0.5f);
    const ImageText text = frameText(sampleManifest());
    const auto file = dir / frameFileName(0, "png");
    EXPECT_FALSE(frameIsComplete(file, text));
    ASSERT_TRUE(writePng(file, image, text).ok());
    EXPECT_TRUE(frameIsComplete(file, text));
    FrameManifest other = sampleManifest();
    other.seconds = 4.0;
    EXPECT_FALSE(frameIsComplete(file, frameText(other)));

    const Expected<ImageHeader> header = readImageHeader(file);
    ASSERT_TRUE(header) << header.error().message;
    EXPECT_EQ(frameIsa(*header), "sse2");
    ASSERT_TRUE(writePng(dir / "plain.png", image).ok());
    const Expected<ImageHeader> plain = readImageHeader(dir / "plain.png");
    ASSERT_TRUE(plain) << plain.error().message;
    EXPECT_EQ(frameIsa(*plain), "none");
    EXPECT_FALSE(frameCarries(*plain, text));
}

}  // namespace
}  // namespace flypath
