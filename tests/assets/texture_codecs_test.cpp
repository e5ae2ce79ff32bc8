// WebP and AVIF textures, written by the test with libwebp's and libavif's own encoders, through
// glTF's EXT_texture_webp and EXT_texture_avif and an OBJ material.
#include "texture_codecs.h"

#include <avif/avif.h>
#include <gtest/gtest.h>
#include <webp/encode.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "flypath/assets/gltf_loader.h"
#include "flypath/assets/model_loader.h"
#include "support/gltf_builder.h"
#include "support/load_errors.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using nlohmann::json;
using namespace testing;

constexpr int kSide = 8;

// An 8x8 image: the left half one colour, the right another, opaque.
std::vector<unsigned char> halves() {
    std::vector<unsigned char> rgba;
    for (int y = 0; y < kSide; ++y) {
        for (int x = 0; x < kSide; ++x) {
            const bool left = x < kSide / 2;
            rgba.insert(rgba.end(), {static_cast<unsigned char>(left ? 200 : 40),
                                     static_cast<unsigned char>(left ? 60 : 180),
                                     static_cast<unsigned char>(left ? 30 : 90), 255});
        }
    }
    return rgba;
}

std::vector<unsigned char> webpBytes(const std::vector<unsigned char>& rgba) {
    std::uint8_t* out = nullptr;
    const std::size_t size = WebPEncodeLosslessRGBA(rgba.data(), kSide, kSide, kSide * 4, &out);
    std::vector<unsigned char> bytes(out, out + size);
    WebPFree(out);
    return bytes;
}

// Lossless AVIF: 4:4:4 with the identity matrix and the lossless quantizer.
std::vector<unsigned char> avifBytes(const std::vector<unsigned char>& rgba) {
    std::unique_ptr<avifImage, decltype(&avifImageDestroy)> image(
        avifImageCreate(kSide, kSide, 8, AVIF_PIXEL_FORMAT_YUV444), &avifImageDestroy);
    image->matrixCoefficients = AVIF_MATRIX_COEFFICIENTS_IDENTITY;
    image->yuvRange = AVIF_RANGE_FULL;
    avifRGBImage rgb;
    avifRGBImageSetDefaults(&rgb, image.get());
    rgb.format = AVIF_RGB_FORMAT_RGBA;
    rgb.depth = 8;
    rgb.pixels = const_cast<std::uint8_t*>(rgba.data());
    rgb.rowBytes = kSide * 4;
    EXPECT_EQ(avifImageRGBToYUV(image.get(), &rgb), AVIF_RESULT_OK);
    std::unique_ptr<avifEncoder, decltype(&avifEncoderDestroy)> encoder(avifEncoderCreate(),
                                                                        &avifEncoderDestroy);
    encoder->minQuantizer = encoder->maxQuantizer = AVIF_QUANTIZER_LOSSLESS;
    encoder->speed = AVIF_SPEED_FASTEST;
    avifRWData output = AVIF_DATA_EMPTY;
    EXPECT_EQ(avifEncoderWrite(encoder.get(), image.get(), &output), AVIF_RESULT_OK);
    std::vector<unsigned char> bytes(output.data, output.data + output.size);
    avifRWDataFree(&output);
    return bytes;
}

// The texture's texels, as bytes.
std::vector<int> srgb8(const Texture& texture) {
    return std::vector<int>(texture.rgba.begin(), texture.rgba.end());
}

void expectHalves(const Model& model) {
    ASSERT_EQ(model.textures.size(), 1u);
    ASSERT_EQ(model.textures[0].width, kSide);
    ASSERT_EQ(model.textures[0].height, kSide);
    const std::vector<int> texels = srgb8(model.textures[0]);
    const std::vector<unsigned char> expected = halves();
    for (std::size_t i = 0; i < expected.size(); ++i) {
        ASSERT_NEAR(texels[i], expected[i], 1) << "value " << i;
    }
}

// A textured triangle whose texture reads image 1 through EXTENSION; image 0 is a PNG fallback
// of another colour.
GltfBuilder codedTexture(const char* extension, const std::vector<unsigned char>& bytes,
                         const char* mimeType, bool required) {
    const std::vector<unsigned char> grey(4 * 4, 128);
    return GltfBuilder::codedTexture(extension, bytes, mimeType, required,
                                     testing::pngBytes(2, 2, grey));
}

TEST(TextureCodecs, SignaturesAndHeaders) {
    const std::vector<unsigned char> webp = webpBytes(halves()), avif = avifBytes(halves());
    EXPECT_EQ(gltf::codedImageOf(webp.data(), webp.size()), gltf::CodedImage::Webp);
    EXPECT_EQ(gltf::codedImageOf(avif.data(), avif.size()), gltf::CodedImage::Avif);
    const std::vector<unsigned char> png = testing::pngBytes(2, 2, std::vector<unsigned char>(16));
    EXPECT_EQ(gltf::codedImageOf(png.data(), png.size()), gltf::CodedImage::Other);
    std::string failure;
    EXPECT_EQ(gltf::codedImageSize(gltf::CodedImage::Avif, avif.data(), avif.size(), failure),
              glm::ivec2(kSide, kSide))
        << failure;
    // Cut short: the header parses, the pixels do not decode.
    std::vector<unsigned char> pixels;
    EXPECT_FALSE(gltf::decodeCodedImage(gltf::CodedImage::Webp, webp.data(), webp.size() / 2,
                                        {kSide, kSide}, pixels, failure));
    EXPECT_FALSE(failure.empty());
}

TEST(TextureCodecs, WebpAndAvifTexturesLoadFromGlb) {
    TempDir dir;
    struct Codec {
        const char* extension;
        std::vector<unsigned char> bytes;
        const char* mimeType;
    };
    const Codec codecs[] = {{"EXT_texture_webp", webpBytes(halves()), "image/webp"},
                            {"EXT_texture_avif", avifBytes(halves()), "image/avif"}};
    for (const Codec& codec : codecs) {
        for (bool required : {true, false}) {
            SCOPED_TRACE(std::string(codec.extension) + (required ? " required" : " used"));
            const GltfBuilder builder =
                codedTexture(codec.extension, codec.bytes, codec.mimeType, required);
            Expected<Model> model = loadGltf(builder.writeGlb(dir / "model.glb"));
            ASSERT_TRUE(model) << model.error().message;
            EXPECT_TRUE(model->warnings.empty()) << model->warnings.front();
            expectHalves(*model);
        }
    }
}

TEST(TextureCodecs, AWebpDataUriAndAnObjMaterialLoad) {
    TempDir dir;
    const std::vector<unsigned char> webp = webpBytes(halves());
    GltfBuilder builder = codedTexture("EXT_texture_webp", webp, "image/webp", true);
    builder.document["images"][1] = {{"uri", "data:image/webp;base64," + testing::base64(webp)}};
    Expected<Model> fromUri = loadGltf(builder.writeGltf(dir / "model.gltf"));
    ASSERT_TRUE(fromUri) << fromUri.error().message;
    expectHalves(*fromUri);

    testing::writeBytes(dir / "halves.webp", webp);
    testing::writeText(dir / "model.mtl", "newmtl painted\nmap_Kd halves.webp\n");
    testing::writeText(dir / "model.obj",
                       "mtllib model.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                       "usemtl painted\nf 1/1 2/2 3/3\n");
    Expected<Model> fromObj = loadModel(dir / "model.obj");
    ASSERT_TRUE(fromObj) << fromObj.error().message;
    expectHalves(*fromObj);
}

TEST(TextureCodecs, TheSizeLimitAndBrokenDataAreNamed) {
    TempDir dir;
    const GltfBuilder avif =
        codedTexture("EXT_texture_avif", avifBytes(halves()), "image/avif", true);
    const auto file = avif.writeGlb(dir / "avif.glb");
    GltfLoadOptions options;
    options.maxTextureDimension = 4;
    const std::string limited = testing::gltfLoadError(file, options);
    EXPECT_NE(limited.find("image 1 is 8x8, larger than the limit maxTextureDimension (4)"),
              std::string::npos)
        << limited;

    std::vector<unsigned char> broken = webpBytes(halves());
    broken.resize(broken.size() / 2);
    const GltfBuilder webp = codedTexture("EXT_texture_webp", broken, "image/webp", true);
    Expected<Model> model = loadGltf(webp.writeGlb(dir / "webp.glb"));
    ASSERT_TRUE(model) << model.error().message;
    ASSERT_EQ(model->warnings.size(), 1u);
    EXPECT_NE(model->warnings[0].find("image 1 could not be decoded"), std::string::npos)
        << model->warnings[0];
    EXPECT_TRUE(model->textures.empty());
}

}  // namespace
}  // namespace flypath
