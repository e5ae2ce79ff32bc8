#include "frame_folder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "flypath/core/atomic_file.h"
#include "flypath/core/sha256.h"
#include "flypath/renderer/render_scene.h"
#include "interrupt.h"
#include "render_job.h"
#include "video.h"

namespace flypath::cli {

namespace {

using OrderedJson = nlohmann::ordered_json;

constexpr const char* kManifestFormat = "flypath-frames";
constexpr int kManifestVersion = 1;
constexpr const char* kIdAttribute = "flypath:frames";
constexpr const char* kIsaAttribute = "flypath:isa";

std::string sizeText(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

std::string numberText(double value) { return fmt::format("{:.10g}", value); }

// The file's bytes; nullopt when it does not exist.
std::optional<std::string> readIfThere(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec) && !ec) return std::nullopt;
    std::ifstream in(file, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in && !in.eof()) {
        fail(Error::runtime(file.string() + ": cannot read: " + std::strerror(errno)));
    }
    return bytes;
}

}  // namespace

std::string manifestToJson(const FrameManifest& m) {
    OrderedJson root;
    root["format"] = kManifestFormat;
    root["version"] = kManifestVersion;
    root["frames"] = m.frames;
    root["size"] = {m.width, m.height};
    root["spp"] = m.spp;
    root["sampling"] = m.sampling;
    root["frame_format"] = m.format;
    root["fps"] = m.fps;
    root["seconds"] = m.seconds;
    root["path_sha256"] = m.pathSha256;
    root["flypath_version"] = m.flypathVersion;
    root["isa"] = m.isa;
    return root.dump(2) + "\n";
}

FrameManifest manifestFromJson(const std::string& text, const std::string& name) {
    nlohmann::json root;
    try {
        root = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        fail(Error::badInput(name + ": not valid JSON (" + e.what() + ")"));
    }
    std::string field;  // the one being read, for the message
    auto at = [&](const char* key) -> const nlohmann::json& {
        field = key;
        return root.at(key);
    };
    try {
        FrameManifest m;
        if (at("format").get<std::string>() != kManifestFormat)
            throw std::invalid_argument("expected \"flypath-frames\"");
        if (at("version").get<int>() != kManifestVersion)
            throw std::invalid_argument("this flypath reads version 1");
        m.frames = at("frames").get<long>();
        const auto& size = at("size");
        if (!size.is_array() || size.size() != 2) throw std::invalid_argument("expected [W, H]");
        m.width = size[0].get<int>();
        m.height = size[1].get<int>();
        m.spp = at("spp").get<int>();
        m.sampling = at("sampling").get<std::string>();
        m.format = at("frame_format").get<std::string>();
        if (m.format != "png" && m.format != "exr")
            throw std::invalid_argument("expected \"png\" or \"exr\"");
        m.fps = at("fps").get<double>();
        m.seconds = at("seconds").get<double>();
        m.pathSha256 = at("path_sha256").get<std::string>();
        m.flypathVersion = at("flypath_version").get<std::string>();
        m.isa = at("isa").get<std::string>();
        if (m.frames < 1 || m.width < 1 || m.height < 1 || m.spp < 1 || !(m.fps > 0))
            throw std::invalid_argument("out of range");
        return m;
    } catch (const std::exception& e) {
        const std::string what = dynamic_cast<const nlohmann::json::exception*>(&e)
                                     ? "missing or of the wrong type"
                                     : e.what();
        fail(Error::badInput(name + ": " + field + ": " + what));
    }
}

std::string manifestId(const FrameManifest& manifest) {
    return sha256Hex(manifestToJson(manifest)).substr(0, 16);
}

ImageText frameText(const FrameManifest& manifest) {
    return {{kIdAttribute, manifestId(manifest)}, {kIsaAttribute, manifest.isa}};
}

std::optional<FrameManifest> readManifest(const std::filesystem::path& folder) {
    const std::filesystem::path file = folder / kManifestName;
    const std::optional<std::string> text = readIfThere(file);
    if (!text) return std::nullopt;
    return manifestFromJson(*text, file.string());
}

namespace {

// Every setting that differs, as "size 320x180 (this render: 64x36)".
std::vector<std::string> differences(const FrameManifest& folder, const FrameManifest& wanted) {
    std::vector<std::string> out;
    auto differ = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
        if (theirs != ours) out.push_back(what + " " + theirs + " (this render: " + ours + ")");
    };
    differ("frames", std::to_string(folder.frames), std::to_string(wanted.frames));
    differ("size", sizeText(folder.width, folder.height), sizeText(wanted.width, wanted.height));
    differ("spp", std::to_string(folder.spp), std::to_string(wanted.spp));
    differ("sampling", folder.sampling, wanted.sampling);
    differ("format", folder.format, wanted.format);
    if (folder.fps != wanted.fps) differ("fps", numberText(folder.fps), numberText(wanted.fps));
    if (folder.seconds != wanted.seconds)
        differ("seconds", numberText(folder.seconds), numberText(wanted.seconds));
    differ("path file sha256", folder.pathSha256.substr(0, 12), wanted.pathSha256.substr(0, 12));
    differ("flypath version", folder.flypathVersion, wanted.flypathVersion);
    if (!wanted.isa.empty()) differ("isa", folder.isa, wanted.isa);
    return out;
}

std::string joined(const std::vector<std::string>& parts, const char* separator) {
    std::string out;
    for (const auto& part : parts) out += (out.empty() ? "" : separator) + part;
    return out;
}

FrameManifest checkAgainst(const std::filesystem::path& folder, const FrameManifest& manifest,
                           const FrameManifest& wanted) {
    const std::vector<std::string> found = differences(manifest, wanted);
    if (!found.empty()) {
        fail(Error::badInput(
            (folder / kManifestName).string() +
            ": the folder's frames were rendered with other settings: " + joined(found, "; ") +
            "; render with the folder's settings, into another folder, or "
            "remove the folder to start over"));
    }
    const std::optional<RayIsa> isa = parseRayIsa(manifest.isa);
    if (!isa) {
        fail(Error::badInput((folder / kManifestName).string() + ": isa: unknown ISA '" +
                             manifest.isa + "'"));
    }
    if (!cpuSupports(*isa)) {
        fail(Error::badInput((folder / kManifestName).string() + ": isa: the folder's frames use " +
                             "Embree's " + manifest.isa + " kernels, which this CPU (" +
                             rayIsaName(widestRayIsa()) +
                             ") cannot run; render it on CPUs that can, or start a new folder "
                             "with --isa for the oldest CPU (README \"Mixed CPUs\")"));
    }
    return manifest;
}

}  // namespace

FrameManifest claimFrameFolder(const std::filesystem::path& folder, FrameManifest wanted) {
    const std::filesystem::path file = folder / kManifestName;
    if (std::optional<FrameManifest> existing = readManifest(folder)) {
        return checkAgainst(folder, *existing, wanted);
    }
    FrameManifest manifest = wanted;
    if (manifest.isa.empty()) manifest.isa = rayIsaName(widestRayIsa());
    if (orFail(createFileAtomically(file, manifestToJson(manifest)))) return manifest;
    // Another render wrote it first (they started together): theirs counts.
    if (std::optional<FrameManifest> theirs = readManifest(folder)) {
        return checkAgainst(folder, *theirs, wanted);
    }
    fail(Error::runtime(file.string() + ": written by another render and then removed"));
}

TemporarySweep sweepTemporaries(const std::filesystem::path& folder, bool everything) {
    TemporarySweep sweep;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.empty() || name[0] != '.' || name.find(".tmp-") == std::string::npos) continue;
        const std::optional<TemporaryOwner> owner = temporaryOwner(name);
        if (everything || (owner && temporaryOwnerIsDead(*owner))) {
            std::error_code removeError;
            if (std::filesystem::remove(entry.path(), removeError)) ++sweep.removed;
        } else {
            ++sweep.kept;
        }
    }
    return sweep;
}

bool frameIsComplete(const std::filesystem::path& file, const ImageText& text) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) return false;
    const Expected<ImageHeader> header = readImageHeader(file);
    if (!header) return false;
    for (const auto& [name, value] : text) {
        const auto found = header->text.find(name);
        if (found == header->text.end() || found->second != value) return false;
    }
    return true;
}

std::string describeRanges(const std::vector<long>& frames) {
    std::string out;
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        if (!out.empty()) out += ", ";
        out += std::to_string(frames[i]);
        if (j > i) out += "-" + std::to_string(frames[j]);
        i = j + 1;
    }
    return out;
}

void encodeFrameFolder(const std::filesystem::path& folder, const std::filesystem::path& video,
                       bool quiet) {
    const std::filesystem::path file = folder / kManifestName;
    const std::optional<FrameManifest> manifest = readManifest(folder);
    if (!manifest) {
        std::error_code ec;
        fail(Error::badInput(std::filesystem::is_directory(folder, ec)
                                 ? file.string() + ": no frame manifest; encode takes a folder "
                                                   "that flypath render wrote"
                                 : folder.string() + ": no such folder"));
    }
    if (manifest->format != "png") {
        fail(Error::badInput(file.string() + ": the frames are " + manifest->format +
                             "; encode takes PNG frames (render --format png)"));
    }
    checkOutputFile(video, {".mp4"});
    std::vector<long> missing;
    std::vector<long> foreign;
    std::vector<std::string> foreignIsas;
    const ImageText text = frameText(*manifest);
    for (long f = 0; f < manifest->frames; ++f) {
        const std::filesystem::path frame = folder / frameFileName(f, "png");
        std::error_code ec;
        if (!std::filesystem::is_regular_file(frame, ec)) {
            missing.push_back(f);
            continue;
        }
        const Expected<ImageHeader> header = readImageHeader(frame);
        if (!header) fail(header.error());
        bool same = header->width == manifest->width && header->height == manifest->height;
        for (const auto& [name, value] : text) {
            const auto found = header->text.find(name);
            same = same && found != header->text.end() && found->second == value;
        }
        if (!same) {
            foreign.push_back(f);
            const auto isa = header->text.find(kIsaAttribute);
            const std::string theirs = isa == header->text.end() ? "none" : isa->second;
            if (theirs != manifest->isa &&
                std::find(foreignIsas.begin(), foreignIsas.end(), theirs) == foreignIsas.end())
                foreignIsas.push_back(theirs);
        }
    }
    if (!missing.empty()) {
        fail(Error::runtime(folder.string() + ": " + std::to_string(missing.size()) + " of " +
                            std::to_string(manifest->frames) +
                            " frames missing: " + describeRanges(missing) +
                            "; render them first (encode never renders)"));
    }
    if (!foreign.empty()) {
        const std::string isas = foreignIsas.empty()
                                     ? ""
                                     : " (ISA " + joined(foreignIsas, ", ") + ", the manifest's " +
                                           manifest->isa + ": ISAs never mix in one video)";
        fail(Error::badInput(folder.string() + ": frames " + describeRanges(foreign) +
                             " were not rendered with the settings of " + kManifestName + isas +
                             "; remove them and render them again"));
    }
    const Status encoded = encodePngSequence(video, (folder / "frame_%05d.png").string(), 0,
                                             manifest->frames, manifest->fps);
    throwIfInterrupted("the frames are kept; the unfinished video was removed");
    orFail(encoded);
    if (!quiet) std::fprintf(stderr, "encode: %s\n", video.string().c_str());
}

}  // namespace flypath::cli
