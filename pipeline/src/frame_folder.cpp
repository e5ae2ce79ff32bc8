#include "flypath/pipeline/frame_folder.h"

#include <fmt/format.h>

#include <algorithm>

#include "flypath/core/atomic_file.h"
#include "flypath/renderer/render_scene.h"

namespace flypath {

namespace {

std::string sizeText(int width, int height) {
    return std::to_string(width) + "x" + std::to_string(height);
}

std::string numberText(double value) { return fmt::format("{:.10g}", value); }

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

Expected<FrameManifest> checkAgainst(const std::filesystem::path& folder,
                                     const FrameManifest& manifest, const FrameManifest& wanted) {
    const std::string file = (folder / kFrameManifestName).string();
    const std::vector<std::string> found = differences(manifest, wanted);
    if (!found.empty()) {
        return Error::badInput(file + ": the folder's frames were rendered with other settings: " +
                               fmt::format("{}", fmt::join(found, "; ")) +
                               "; render with the folder's settings, into another folder, or "
                               "remove the folder to start over");
    }
    const std::optional<RayIsa> isa = parseRayIsa(manifest.isa);
    if (!isa) return Error::badInput(file + ": isa: unknown ISA '" + manifest.isa + "'");
    if (!cpuSupports(*isa)) {
        return Error::badInput(file + ": isa: the folder's frames use Embree's " + manifest.isa +
                               " kernels, which this CPU (" + rayIsaName(widestRayIsa()) +
                               ") cannot run; render it on CPUs that can, or start a new folder "
                               "with --isa for the oldest CPU (docs/scale_out.md \"Mixed CPUs\")");
    }
    return manifest;
}

Expected<FrameFolderClaim> checkedClaim(const std::filesystem::path& folder,
                                        const FrameManifest& manifest, const FrameManifest& wanted,
                                        bool wrote) {
    Expected<FrameManifest> checked = checkAgainst(folder, manifest, wanted);
    if (!checked) return checked.error();
    return FrameFolderClaim{std::move(checked).value(), wrote};
}

}  // namespace

Expected<FrameFolderClaim> claimFrameFolder(const std::filesystem::path& folder,
                                            const FrameManifest& wanted) {
    Expected<std::optional<FrameManifest>> existing = readFrameManifest(folder);
    if (!existing) return existing.error();
    if (*existing) return checkedClaim(folder, **existing, wanted, false);
    FrameManifest manifest = wanted;
    if (manifest.isa.empty()) manifest.isa = rayIsaName(widestRayIsa());
    const Expected<bool> created = createFrameManifest(folder, manifest);
    if (!created) return created.error();
    if (*created) return FrameFolderClaim{manifest, true};
    // Another render wrote it first (they started together): theirs counts.
    Expected<std::optional<FrameManifest>> theirs = readFrameManifest(folder);
    if (!theirs) return theirs.error();
    if (*theirs) return checkedClaim(folder, **theirs, wanted, false);
    return Error::runtime((folder / kFrameManifestName).string() +
                          ": written by another render and then removed");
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

Expected<FrameCensus> takeFrameCensus(const std::filesystem::path& folder,
                                      const FrameManifest& manifest) {
    FrameCensus census;
    const ImageText text = frameText(manifest);
    for (long f = 0; f < manifest.frames; ++f) {
        const std::filesystem::path frame = folder / frameFileName(f, manifest.format);
        std::error_code ec;
        if (!std::filesystem::is_regular_file(frame, ec)) {
            census.missing.push_back(f);
            continue;
        }
        const Expected<ImageHeader> header = readImageHeader(frame);
        if (!header) return header.error();
        if (header->width == manifest.width && header->height == manifest.height &&
            frameCarries(*header, text))
            continue;
        census.foreign.push_back(f);
        const std::string theirs = frameIsa(*header);
        std::vector<std::string>& isas = census.foreignIsas;
        if (theirs != manifest.isa && std::find(isas.begin(), isas.end(), theirs) == isas.end())
            isas.push_back(theirs);
    }
    return census;
}

}  // namespace flypath
