#include "flypath/assets/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "flypath/core/atomic_file.h"

namespace flypath {

namespace {

const char* kExrChannels[] = {"R", "G", "B", "A", "N.X", "N.Y", "N.Z", "Z", "id", "subject"};
constexpr int kExrChannelCount = 10;

// Encodes into memory, for formats whose writer takes an IOProxy; nullopt for the others.
std::optional<Expected<std::string>> encodeWithOiio(const std::string& name,
                                                    const OIIO::ImageSpec& spec,
                                                    OIIO::TypeDesc format, const void* pixels) {
    auto out = OIIO::ImageOutput::create(name);
    if (!out) {
        return Expected<std::string>(
            Error::badInput(name + ": cannot write this image format (" + OIIO::geterror() + ")"));
    }
    if (!out->supports("ioproxy")) return std::nullopt;
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    bool ok =
        out->set_ioproxy(&memory) && out->open(name, spec) && out->write_image(format, pixels);
    ok = out->close() && ok;
    if (!ok)
        return Expected<std::string>(Error::runtime(name + ": cannot encode: " + out->geterror()));
    return Expected<std::string>(std::string(encoded.begin(), encoded.end()));
}

Status writeWithOiio(const std::filesystem::path& file, const OIIO::ImageSpec& spec,
                     OIIO::TypeDesc format, const void* pixels) {
    if (Status status = checkWritableFolder(file); !status) return status;
    const std::filesystem::path temporary = temporarySibling(file);
    // Encode into memory and write the bytes ourselves: OIIO's PNG writer does not report a
    // failed write, so a full disk left an empty file and a success.
    if (auto encoded = encodeWithOiio(temporary.string(), spec, format, pixels)) {
        if (!*encoded) {
            Error error = encoded->error();
            error.message = file.string() + error.message.substr(temporary.string().size());
            return error;
        }
        return writeFileAtomically(file, encoded->value());
    }
    auto out = OIIO::ImageOutput::create(temporary.string());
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

OIIO::ImageSpec rgb8Spec(int width, int height) {
    OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    return spec;
}

std::string lowerExtension(const std::filesystem::path& file) {
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

}  // namespace

Status writePngRgb8(const std::filesystem::path& file, int width, int height,
                    const std::uint8_t* rgb) {
    return writeWithOiio(file, rgb8Spec(width, height), OIIO::TypeDesc::UINT8, rgb);
}

Expected<std::string> encodePngRgb8(int width, int height, const std::uint8_t* rgb) {
    auto encoded = encodeWithOiio("image.png", rgb8Spec(width, height), OIIO::TypeDesc::UINT8, rgb);
    if (!encoded) return Error::runtime("image.png: the PNG writer cannot encode into memory");
    return std::move(*encoded);
}

std::string base64Encode(const std::string& bytes) { return OIIO::Strutil::base64_encode(bytes); }

namespace {

void addText(OIIO::ImageSpec& spec, const ImageText& text) {
    for (const auto& [name, value] : text) spec.attribute(name, value);
}

// Frames and stills are written by the thousand: the Sub row filter with zlib's run-length
// strategy encodes a 1280x720 frame in about a sixth of the CPU of OpenImageIO's default
// (level 6, no filter) for files a few percent larger (BENCHMARKS.md, "Final frames").
void setFastPngCompression(OIIO::ImageSpec& spec) {
    spec.attribute("png:compressionLevel", 1);
    spec.attribute("png:filter", 16);      // PNG_FILTER_SUB
    spec.attribute("compression", "rle");  // Z_RLE
}

}  // namespace

Status writePng(const std::filesystem::path& file, const ImageBuffers& image,
                const ImageText& text) {
    const std::vector<std::uint8_t> rgb = toRgb8(image);
    OIIO::ImageSpec spec = rgb8Spec(image.width, image.height);
    setFastPngCompression(spec);
    addText(spec, text);
    return writeWithOiio(file, spec, OIIO::TypeDesc::UINT8, rgb.data());
}

Status writeExr(const std::filesystem::path& file, const ImageBuffers& image,
                const ImageText& text) {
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
        px[9] = image.subject.size() == pixels ? float(image.subject[i]) : 0.0f;
    }
    OIIO::ImageSpec spec(image.width, image.height, kExrChannelCount, OIIO::TypeDesc::FLOAT);
    spec.channelnames.assign(std::begin(kExrChannels), std::end(kExrChannels));
    spec.alpha_channel = 3;
    spec.z_channel = 7;
    // Run-length: lossless, and about a fifth of the CPU of zip for files about a third larger
    // (BENCHMARKS.md, "Final frames"); the encode otherwise costs more than the render.
    spec.attribute("compression", "rle");
    spec.attribute("oiio:ColorSpace", "Linear");
    // OpenImageIO stamps EXRs with the current time unless told otherwise; a fixed stamp keeps
    // identical renders byte-identical.
    spec.attribute("DateTime", "2000:01:01 00:00:00");
    addText(spec, text);
    return writeWithOiio(file, spec, OIIO::TypeDesc::FLOAT, data.data());
}

Status writeImage(const std::filesystem::path& file, const ImageBuffers& image,
                  const ImageText& text) {
    const std::string ext = lowerExtension(file);
    if (ext == ".png") return writePng(file, image, text);
    if (ext == ".exr") return writeExr(file, image, text);
    return Error::badInput(file.string() + ": unsupported image type '" + ext +
                           "' (use .png or .exr)");
}

Expected<ImageHeader> readImageHeader(const std::filesystem::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) return Error::badInput(file.string() + ": cannot read: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    ImageHeader header;
    header.width = spec.width;
    header.height = spec.height;
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
        if (p.type() == OIIO::TypeDesc::STRING) header.text[p.name().string()] = p.get_string();
    }
    return header;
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
              id = channel("id"), subject = channel("subject");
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
    // Files from before several subjects have no `subject` channel: subject pixels are subject 1.
    image.subject.resize(pixels);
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
        image.subject[i] = subject >= 0 ? std::uint8_t(std::lround(px[subject]))
                                        : std::uint8_t(image.id[i] == kIdSubject ? 1 : 0);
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
