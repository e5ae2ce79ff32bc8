#include "texture_codecs.h"

#include <avif/avif.h>
#include <webp/decode.h>

#include <cstring>
#include <memory>

namespace flypath::gltf {
namespace {

struct AvifDecoderDeleter {
    void operator()(avifDecoder* decoder) const { avifDecoderDestroy(decoder); }
};
using AvifDecoder = std::unique_ptr<avifDecoder, AvifDecoderDeleter>;

// A decoder over the bytes with its header parsed, or nothing (and why).
AvifDecoder parsedAvif(const unsigned char* bytes, std::size_t size, std::string& failure) {
    AvifDecoder decoder(avifDecoderCreate());
    if (!decoder) {
        failure = "libavif could not create a decoder";
        return nullptr;
    }
    decoder->maxThreads = 1;  // a texture is one task among the loader's others
    decoder->strictFlags = AVIF_STRICT_DISABLED;
    avifResult result = avifDecoderSetIOMemory(decoder.get(), bytes, size);
    if (result == AVIF_RESULT_OK) result = avifDecoderParse(decoder.get());
    if (result != AVIF_RESULT_OK) {
        failure = std::string("AVIF: ") + avifResultToString(result);
        return nullptr;
    }
    return decoder;
}

}  // namespace

CodedImage codedImageOf(const unsigned char* bytes, std::size_t size) {
    if (size >= 12 && std::memcmp(bytes, "RIFF", 4) == 0 && std::memcmp(bytes + 8, "WEBP", 4) == 0)
        return CodedImage::Webp;
    // An ISO-BMFF file whose ftyp box names the AVIF brand (still image or sequence).
    if (size >= 12 && std::memcmp(bytes + 4, "ftyp", 4) == 0 &&
        (std::memcmp(bytes + 8, "avif", 4) == 0 || std::memcmp(bytes + 8, "avis", 4) == 0))
        return CodedImage::Avif;
    return CodedImage::Other;
}

std::optional<glm::ivec2> codedImageSize(CodedImage format, const unsigned char* bytes,
                                         std::size_t size, std::string& failure) {
    if (format == CodedImage::Webp) {
        int width = 0, height = 0;
        if (!WebPGetInfo(bytes, size, &width, &height)) {
            failure = "its WebP header does not parse";
            return std::nullopt;
        }
        return glm::ivec2(width, height);
    }
    if (format == CodedImage::Avif) {
        AvifDecoder decoder = parsedAvif(bytes, size, failure);
        if (!decoder) return std::nullopt;
        return glm::ivec2(int(decoder->image->width), int(decoder->image->height));
    }
    failure = "neither WebP nor AVIF";
    return std::nullopt;
}

bool decodeCodedImage(CodedImage format, const unsigned char* bytes, std::size_t byteCount,
                      glm::ivec2 size, std::vector<unsigned char>& rgba, std::string& failure) {
    const std::size_t stride = std::size_t(size.x) * 4;
    rgba.assign(stride * std::size_t(size.y), 0);
    if (format == CodedImage::Webp) {
        if (!WebPDecodeRGBAInto(bytes, byteCount, rgba.data(), rgba.size(), int(stride))) {
            failure = "its WebP data does not decode";
            return false;
        }
        return true;
    }
    if (format != CodedImage::Avif) {
        failure = "neither WebP nor AVIF";
        return false;
    }
    AvifDecoder decoder = parsedAvif(bytes, byteCount, failure);
    if (!decoder) return false;
    const avifResult next = avifDecoderNextImage(decoder.get());
    if (next != AVIF_RESULT_OK) {
        failure = std::string("AVIF: ") + avifResultToString(next);
        return false;
    }
    if (int(decoder->image->width) != size.x || int(decoder->image->height) != size.y) {
        failure = "its AVIF image is not the size its header gave";
        return false;
    }
    avifRGBImage rgb;
    avifRGBImageSetDefaults(&rgb, decoder->image);
    rgb.format = AVIF_RGB_FORMAT_RGBA;
    rgb.depth = 8;
    rgb.pixels = rgba.data();
    rgb.rowBytes = std::uint32_t(stride);
    const avifResult converted = avifImageYUVToRGB(decoder->image, &rgb);
    if (converted != AVIF_RESULT_OK) {
        failure = std::string("AVIF: ") + avifResultToString(converted);
        return false;
    }
    return true;
}

}  // namespace flypath::gltf
