#include "flypath/assets/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "flypath/core/atomic_file.h"

namespace flypath {

namespace {

const char* kExrChannels[] = {"R", "G", "B", "A", "N.X", "N.Y", "N.Z", "Z", "id"};
constexpr int kExrChannelCount = 9;

Status writeWithOiio(const std::filesystem::path& file, const OIIO::ImageSpec& spec,
                     OIIO::TypeDesc format, const void* pixels) {
    if (Status status = checkWritableFolder(file); !status) return status;
    const std::filesystem::path temporary = temporarySibling(file);
    auto out = OIIO::ImageOutput::create(temporary.string());
    if (!out) {
        return Error::badInput(file.string() + ": cannot write this image format (" +
                               OIIO::geterror() + ")");
    }
    // Encode into memory and write the bytes ourselves: OIIO's PNG writer does not report a
    // failed write, so a full disk left an empty file and a success.
    if (out->supports("ioproxy")) {
        std::vector<unsigned char> encoded;
        OIIO::Filesystem::IOVecOutput memory(encoded);
        bool ok = out->set_ioproxy(&memory) && out->open(temporary.string(), spec) &&
                  out->write_image(format, pixels);
        ok = out->close() && ok;
        if (!ok) return Error::runtime(file.string() + ": cannot encode: " + out->geterror());
        return writeFileAtomically(file, std::string(encoded.begin(), encoded.end()));
    }
    bool ok = out->open(temporary.string(), spec) && out->write_image(format, pixels);
    ok = out->close() && ok;
    if (!ok) {
        const std::string why = out->geterror();
        std::error_code ec;
        std::filesystem::remove(temporary, ec);
        return Error::runtime(file.string() + ": cannot write: " + why);
    }
    return commitTemporary(temporary, file);
}

std::string lowerExtension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

}  // namespace

std::uint8_t linearToSrgb8(float linear) {
    if (!(linear > 0.0f)) return 0;  // also NaN
    if (linear >= 1.0f) return 255;
    const float srgb =
        linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
    return std::uint8_t(std::lround(srgb * 255.0f));
}

Status writePngRgb8(const std::filesystem::path& file, int width, int height,
                    const std::uint8_t* rgb) {
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    return writeWithOiio(file, spec, OIIO::TypeDesc::UINT8, rgb);
}

Status writePng(const std::filesystem::path& file, const ImageBuffers& image) {
    std::vector<std::uint8_t> rgb(image.pixelCount() * 3, 0);
    if (image.color.size() == image.pixelCount() * 4) {
        for (std::size_t i = 0; i < image.pixelCount(); ++i) {
            for (int c = 0; c < 3; ++c) rgb[3 * i + c] = linearToSrgb8(image.color[4 * i + c]);
        }
    }
    return writePngRgb8(file, image.width, image.height, rgb.data());
}

Status writeExr(const std::filesystem::path& file, const ImageBuffers& image) {
    const std::size_t pixels = image.pixelCount();
    std::vector<float> data(pixels * kExrChannelCount, 0.0f);
    const bool hasColor = image.color.size() == pixels * 4;
    for (std::size_t i = 0; i < pixels; ++i) {
        float* px = &data[i * kExrChannelCount];
        for (int c = 0; c < 4; ++c) px[c] = hasColor ? image.color[4 * i + c] : 0.0f;
        if (!hasColor) px[3] = 1.0f;
        for (int c = 0; c < 3; ++c)
            px[4 + c] = image.normal.empty() ? 0.0f : image.normal[3 * i + c];
        px[7] = image.depth.empty() ? std::numeric_limits<float>::infinity() : image.depth[i];
        px[8] = image.id.empty() ? 0.0f : float(image.id[i]);
    }
    OIIO::ImageSpec spec(image.width, image.height, kExrChannelCount, OIIO::TypeDesc::FLOAT);
    spec.channelnames.assign(std::begin(kExrChannels), std::end(kExrChannels));
    spec.alpha_channel = 3;
    spec.z_channel = 7;
    spec.attribute("compression", "zip");
    spec.attribute("oiio:ColorSpace", "Linear");
    // OpenImageIO stamps EXRs with the current time unless told otherwise; a fixed stamp keeps
    // identical renders byte-identical.
    spec.attribute("DateTime", "2000:01:01 00:00:00");
    return writeWithOiio(file, spec, OIIO::TypeDesc::FLOAT, data.data());
}

Status writeImage(const std::filesystem::path& file, const ImageBuffers& image) {
    const std::string ext = lowerExtension(file);
    if (ext == ".png") return writePng(file, image);
    if (ext == ".exr") return writeExr(file, image);
    return Error::badInput(file.string() + ": unsupported image type '" + ext +
                           "' (use .png or .exr)");
}

Expected<ImageBuffers> readExr(const std::filesystem::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) return Error::badInput(file.string() + ": cannot read: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<float> data(std::size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, data.data())) {
        return Error::badInput(file.string() + ": cannot read: " + in->geterror());
    }
    auto channel = [&](const char* name) { return spec.channelindex(name); };
    const int r = channel("R"), g = channel("G"), b = channel("B"), a = channel("A"),
              nx = channel("N.X"), ny = channel("N.Y"), nz = channel("N.Z"), z = channel("Z"),
              id = channel("id");
    if (std::min({r, g, b, a, nx, ny, nz, z, id}) < 0) {
        return Error::badInput(file.string() +
                               ": not a flypath EXR (channels R,G,B,A,N.X,N.Y,"
                               "N.Z,Z,id expected)");
    }
    ImageBuffers image;
    image.width = spec.width;
    image.height = spec.height;
    const std::size_t pixels = image.pixelCount();
    image.color.resize(pixels * 4);
    image.normal.resize(pixels * 3);
    image.depth.resize(pixels);
    image.id.resize(pixels);
    for (std::size_t i = 0; i < pixels; ++i) {
        const float* px = &data[i * spec.nchannels];
        image.color[4 * i + 0] = px[r];
        image.color[4 * i + 1] = px[g];
        image.color[4 * i + 2] = px[b];
        image.color[4 * i + 3] = px[a];
        image.normal[3 * i + 0] = px[nx];
        image.normal[3 * i + 1] = px[ny];
        image.normal[3 * i + 2] = px[nz];
        image.depth[i] = px[z];
        image.id[i] = std::uint8_t(std::lround(px[id]));
    }
    return image;
}

Expected<ImageBuffers> readPngAsColor(const std::filesystem::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) return Error::badInput(file.string() + ": cannot read: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<std::uint8_t> data(std::size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, data.data())) {
        return Error::badInput(file.string() + ": cannot read: " + in->geterror());
    }
    ImageBuffers image;
    image.width = spec.width;
    image.height = spec.height;
    image.color.resize(image.pixelCount() * 4, 1.0f);
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
        for (int c = 0; c < 3; ++c) {
            const int source = std::min(c, spec.nchannels - 1);
            // Stored as 8-bit sRGB values scaled to [0, 1] (not linearized): tests compare bytes.
            image.color[4 * i + c] = data[i * spec.nchannels + source] / 255.0f;
        }
    }
    return image;
}

}  // namespace flypath
