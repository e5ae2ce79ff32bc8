#include "flypath/assets/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>

#include "flypath/core/atomic_file.h"
#include "support/test_support.h"

namespace flypath {
namespace {

ImageBuffers gradient(int width, int height) {
    ImageBuffers image;
    image.width = width;
    image.height = height;
    const std::size_t n = image.pixelCount();
    image.color.resize(4 * n);
    image.normal.resize(3 * n);
    image.depth.resize(n);
    image.id.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        image.color[4 * i + 0] = float(i % width) / float(width);
        image.color[4 * i + 1] = float(i / width) / float(height);
        image.color[4 * i + 2] = 0.25f;
        image.color[4 * i + 3] = 1.0f;
        image.normal[3 * i + 0] = 0.0f;
        image.normal[3 * i + 1] = 0.6f;
        image.normal[3 * i + 2] = 0.8f;
        image.depth[i] = i % 7 == 0 ? INFINITY : float(i) * 0.5f;
        image.id[i] = std::uint8_t(i % 6);
    }
    return image;
}

// Opens FILE with OpenImageIO, so a test reads what another reader finds there, once WRITTEN (how
// writing it went) says it is there.
std::unique_ptr<OIIO::ImageInput> openWritten(const Status& written,
                                              const std::filesystem::path& file) {
    EXPECT_TRUE(written.ok()) << file;
    return written.ok() ? OIIO::ImageInput::open(file.string()) : nullptr;
}

TEST(ImageIo, SrgbTransferIsExactAtKnownPoints) {
    EXPECT_EQ(linearToSrgb8(0.0f), 0);
    EXPECT_EQ(linearToSrgb8(1.0f), 255);
    EXPECT_EQ(linearToSrgb8(2.0f), 255);
    EXPECT_EQ(linearToSrgb8(-1.0f), 0);
    EXPECT_EQ(linearToSrgb8(NAN), 0);
    EXPECT_EQ(linearToSrgb8(0.2159f), 128);  // sRGB mid grey (128 / 255)
}

TEST(ImageIo, ExrHasTheContractChannelsAndRoundTrips) {
    testing::TempDir dir;
    const ImageBuffers image = gradient(37, 21);
    auto in = openWritten(writeExr(dir / "view.exr", image), dir / "view.exr");
    ASSERT_TRUE(in);
    std::vector<std::string> names = in->spec().channelnames;
    std::sort(names.begin(), names.end());
    std::vector<std::string> expected{"A",   "B", "G", "N.X", "N.Y",
                                      "N.Z", "R", "Z", "id",  "subject"};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(names, expected);
    in->close();
    auto back = readExr(dir / "view.exr");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->color, image.color);
    EXPECT_EQ(back->normal, image.normal);
    EXPECT_EQ(back->id, image.id);
    for (std::size_t i = 0; i < image.depth.size(); ++i) {
        if (std::isinf(image.depth[i])) {
            EXPECT_TRUE(std::isinf(back->depth[i]));
        } else {
            EXPECT_EQ(back->depth[i], image.depth[i]);
        }
    }
}

// Writes `image` twice, as a.EXT and b.EXT in `dir`: the two files must be the same bytes.
void expectSameBytesTwice(const testing::TempDir& dir, const ImageBuffers& image,
                          const std::string& extension) {
    const auto a = dir / ("a" + extension), b = dir / ("b" + extension);
    ASSERT_TRUE(writeImage(a, image).ok());
    ASSERT_TRUE(writeImage(b, image).ok());
    EXPECT_EQ(testing::readFile(a), testing::readFile(b));
}

TEST(ImageIo, ExrIsByteIdenticalAcrossWrites) {
    testing::TempDir dir;
    expectSameBytesTwice(dir, gradient(16, 9), ".exr");
}

TEST(ImageIo, PngIsEightBitSrgbAndRepeatable) {
    testing::TempDir dir;
    const ImageBuffers image = gradient(40, 30);
    expectSameBytesTwice(dir, image, ".png");
    auto back = readPngAsColor(dir / "a.png");
    ASSERT_TRUE(back.ok());
    const std::size_t pixel = 5 * 40 + 17;
    EXPECT_EQ(std::lround(back->color[4 * pixel] * 255.0f), linearToSrgb8(image.color[4 * pixel]));
}

// Noise and flat runs side by side, so both the row filter and the run-length coding are used.
ImageBuffers noisyFrame(int width, int height) {
    ImageBuffers image = gradient(width, height);
    image.subject.resize(image.pixelCount());
    std::uint32_t state = 12345;
    auto next = [&] { return state = state * 1664525u + 1013904223u; };
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
        const bool flat = (i / std::size_t(width)) % 4 == 0;
        for (int c = 0; c < 3; ++c) {
            image.color[4 * i + c] = flat ? 0.5f : float(next() >> 8) / float(1 << 24);
        }
        image.normal[3 * i] = flat ? 0.0f : float(next() >> 8) / float(1 << 24) - 0.5f;
        image.depth[i] = flat ? INFINITY : float(next() >> 16);
        image.subject[i] = std::uint8_t(next() % 3);
    }
    return image;
}

TEST(ImageIo, PngFramesReadBackWithExactlyTheirEightBitPixels) {
    testing::TempDir dir;
    const ImageBuffers image = noisyFrame(123, 45);
    auto in = openWritten(writePng(dir / "frame.png", image), dir / "frame.png");
    ASSERT_TRUE(in);
    ASSERT_EQ(in->spec().nchannels, 3);
    std::vector<std::uint8_t> back(image.pixelCount() * 3);
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, back.data()));
    EXPECT_EQ(back, toRgb8(image));
}

TEST(ImageIo, ExrFramesAreRunLengthCodedAndReadBackExactly) {
    testing::TempDir dir;
    const ImageBuffers image = noisyFrame(123, 45);
    ASSERT_TRUE(writeExr(dir / "frame.exr", image).ok());
    auto header = readImageHeader(dir / "frame.exr");
    ASSERT_TRUE(header.ok());
    EXPECT_EQ(header->text["compression"], "rle");
    auto back = readExr(dir / "frame.exr");
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->color, image.color);
    EXPECT_EQ(back->normal, image.normal);
    EXPECT_EQ(back->depth, image.depth);  // infinities compare equal
    EXPECT_EQ(back->id, image.id);
    EXPECT_EQ(back->subject, image.subject);
}

TEST(ImageIo, UnwritableFolderIsAnErrorNamingThePathAndLeavesNothing) {
    testing::TempDir dir;
    const ImageBuffers image = gradient(8, 8);
    const auto target = dir / "missing" / "view.png";
    const Status status = writePng(target, image);
    ASSERT_FALSE(status.ok());
    EXPECT_NE(status.error().message.find(target.string()), std::string::npos);
    EXPECT_FALSE(std::filesystem::exists(target));
    const Status wrongType = writeImage(dir / "view.jpg", image);
    ASSERT_FALSE(wrongType.ok());
    EXPECT_NE(wrongType.error().message.find(".jpg"), std::string::npos);
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
        ADD_FAILURE() << "left behind: " << entry.path();
    }
}

}  // namespace
}  // namespace flypath
