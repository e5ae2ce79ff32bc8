// flypath render: the fly-through along a planned path, as PNG/EXR frames and an MP4.
#include <cmath>
#include <optional>

#include "commands.h"
#include "common.h"
#include "encode_job.h"
#include "flypath/assets/frame_manifest.h"
#include "flypath/core/sha256.h"
#include "flypath/pipeline/frame_folder.h"
#include "keyframe_ref.h"
#include "render_job.h"

namespace flypath::cli {

namespace {

struct RenderCommandOptions : PathCommandOptions {
    GlobalOptions global;
    std::string size;
    std::optional<double> fps;
    std::optional<double> seconds;
    std::optional<int> spp;
    std::string sampling;
    std::string frames;
    std::string shard;
    std::string format = "png";
    std::string isa;
    std::string video;
    bool clean = false;
};

FrameRange parseFrames(const std::string& text, long count) {
    if (text.empty()) return {0, count};
    const auto colon = text.find(':');
    long a = 0, b = 0;
    try {
        if (colon == std::string::npos) throw std::invalid_argument("");
        std::size_t used = 0;
        a = colon == 0 ? 0 : std::stol(text.substr(0, colon), &used);
        if (colon != 0 && used != colon) throw std::invalid_argument("");
        b = colon + 1 == text.size() ? count : std::stol(text.substr(colon + 1), &used);
        if (colon + 1 != text.size() && used != text.size() - colon - 1) {
            throw std::invalid_argument("");
        }
    } catch (const std::exception&) {
        fail(Error::badInput("--frames " + text + ": expected A:B (frames A..B-1)"));
    }
    if (a < 0 || b <= a || b > count) {
        fail(Error::badInput("--frames " + text + ": the sequence has frames 0.." +
                             std::to_string(count - 1) +
                             "; need 0 <= A < B <= " + std::to_string(count)));
    }
    return {a, b};
}

int runRender(const RenderCommandOptions& options) {
    ThreadLimit threads(options.global.threads);
    const PathFile path = orFail(readPathFile(options.path));
    FrameSettings settings = path.render;
    settings.fps = options.fps.value_or(path.render.fps);
    settings.seconds = options.seconds.value_or(path.render.seconds);
    settings.spp = options.spp.value_or(path.render.spp);
    if (!options.sampling.empty()) settings.sampling = *parseEnum<Sampling>(options.sampling);
    if (!options.size.empty()) {
        std::tie(settings.width, settings.height) = parseSize(options.size, "--size");
    }
    if (options.size.empty()) {
        checkImagePixels(settings.width, settings.height, options.path + ": render.size");
    }
    const long count =
        checkedFrameCount(settings.fps, settings.seconds, "; render a long film in parts");
    const FrameRange range = parseFrames(options.frames, count);
    const auto [shardIndex, shardCount] =
        options.shard.empty() ? std::pair{0, 1} : parseShard(options.shard);
    // Shard I of K: the frames f with f % K == I, as `study --shard` splits its seeds.
    std::vector<long> frames;
    for (long f = range.begin; f < range.end; ++f) {
        if (f % shardCount == shardIndex) frames.push_back(f);
    }
    if (!options.video.empty()) {
        if (options.format != "png") {
            fail(
                Error::badInput("--video needs --format png (the video is encoded from the PNG "
                                "frames)"));
        }
        checkOutputFile(options.video, {".mp4"});
    }

    FrameManifest wanted;
    wanted.frames = count;
    wanted.width = settings.width;
    wanted.height = settings.height;
    wanted.spp = settings.spp;
    wanted.sampling = samplePattern(settings);
    wanted.format = options.format;
    wanted.fps = settings.fps;
    wanted.seconds = settings.seconds;
    wanted.pathSha256 = orFail(sha256File(options.path));
    wanted.flypathVersion = FLYPATH_VERSION;
    if (!options.isa.empty()) {
        const std::optional<RayIsa> isa = parseRayIsa(options.isa);
        if (!isa || !cpuSupports(*isa)) {
            fail(Error::badInput("--isa " + options.isa + ": this CPU runs up to " +
                                 rayIsaName(widestRayIsa())));
        }
        wanted.isa = options.isa;
    }

    const std::filesystem::path folder = options.output;
    // The folder, and a manifest this render writes, go again if the scene does not load.
    CreatedOutputs created;
    created.folder(folder);
    checkOutputFile(folder / "frame", {});
    const FrameFolderClaim claim = orFail(claimFrameFolder(folder, wanted));
    if (claim.wroteManifest) created.file(folder / kFrameManifestName);
    const FrameManifest& manifest = claim.manifest;
    const TemporarySweep sweep = sweepTemporaries(folder, options.clean);
    if (!options.global.quiet && sweep.removed > 0) {
        std::fprintf(stderr, "render: removed %ld temporary files of %s\n", sweep.removed,
                     options.clean ? "earlier renders (--clean)" : "renders that died");
    }
    if (!options.global.quiet && shardCount > 1) {
        std::fprintf(stderr, "render: shard %d/%d, %zu of %ld frames, %d threads\n", shardIndex,
                     shardCount, frames.size(), count, threads.threads());
    }

    RenderScene scene = buildScene(settingsForPath(path), options.allowExternalFiles,
                                   options.global.quiet, true, parseRayIsa(manifest.isa));
    created.keep();
    renderFrameFiles(scene, path, settings, frames, folder, options.format, frameText(manifest),
                     options.global.quiet);

    if (!options.video.empty()) encodeFrameFolder(folder, options.video, options.global.quiet);
    return kExitSuccess;
}

void addRenderOptions(CLI::App& app, RenderCommandOptions& options) {
    app.add_option("--size", options.size, "Frame size WxH (default 1280x720)");
    app.add_option("--fps", options.fps, "Frames per second (default 30)")
        ->check(CLI::Range(1.0, 240.0));
    app.add_option("--seconds", options.seconds, "Duration in seconds (default 15)")
        ->check(CLI::Range(0.05, 36000.0));
    app.add_option("--spp", options.spp,
                   "Samples per pixel: the most a pixel gets with adaptive sampling, every "
                   "pixel's with fixed (default: the path's, 16)")
        ->check(CLI::Range(1, 1024));
    app.add_option("--sampling", options.sampling,
                   "adaptive (one sample a pixel, more at edges and detail) or fixed "
                   "(default: the path's, adaptive)")
        ->check(CLI::IsMember({"adaptive", "fixed"}));
    app.add_option("--frames", options.frames,
                   "Render only frames A..B-1 (numbering as in the full render)")
        ->type_name("A:B");
    app.add_option("--shard", options.shard,
                   "Render only shard I of K (0 <= I < K): the frames f with f % K == I, as "
                   "study --shard splits; with --frames, of those frames")
        ->type_name("I/K");
    app.add_option("--format", options.format, "Frame format")
        ->check(CLI::IsMember({"png", "exr"}))
        ->capture_default_str();
    app.add_option("--isa", options.isa,
                   "Embree kernels for a new folder: sse2, sse4.2, avx or avx2 (default: the "
                   "folder's, else the widest this CPU runs)")
        ->check(CLI::IsMember({"sse2", "sse4.2", "avx", "avx2"}));
    app.add_flag("--clean", options.clean,
                 "Remove every temporary file in the folder first, also of other hosts (only "
                 "when no other render of the folder runs)");
    app.add_option("--video", options.video,
                   "Also encode FILE.mp4 (H.264) once every frame is there (flypath encode)");
}

}  // namespace

Command addRenderCommand(CLI::App& root) {
    return makePathCommand(root, "render", "Render the fly-through of a planned path",
                           "Output folder for the frames", addRenderOptions, runRender);
}

}  // namespace flypath::cli
