#include "render_job.h"

#include <chrono>
#include <cstdio>

#include "common.h"
#include "flypath/assets/image_io.h"
#include "flypath/core/atomic_file.h"
#include "frame_folder.h"
#include "interrupt.h"
#include "keyframe_ref.h"
#include "video.h"

namespace flypath::cli {

void renderFrame(RenderScene& scene, const CameraPose& pose, long frame,
                 const FrameSettings& settings, ImageBuffers& out) {
    orFail(scene.setTime(double(frame) / settings.fps));
    RenderOptions options;
    options.width = settings.width;
    options.height = settings.height;
    options.spp = settings.spp;
    scene.render(pose, options, out);
}

std::string frameFileName(long frame, const std::string& format) {
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05ld.%s", frame, format.c_str());
    return name;
}

namespace {

std::string rateDetail(long done, long total, std::chrono::steady_clock::time_point start) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char detail[96];
    std::snprintf(detail, sizeof detail, "%ld/%ld frames, %.2f frames/s", done, total,
                  elapsed > 0 ? double(done) / elapsed : 0.0);
    return detail;
}

}  // namespace

void renderFrameFiles(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                      const std::vector<long>& frames, const std::filesystem::path& folder,
                      const std::string& format, const ImageText& text, bool quiet) {
    const std::vector<CameraPose> poses = framePoses(path, settings);
    std::vector<long> todo;
    for (long f : frames) {
        if (!frameIsComplete(folder / frameFileName(f, format), text)) todo.push_back(f);
    }
    if (!quiet && todo.size() < frames.size()) {
        std::fprintf(stderr, "render: %ld of %ld frames already complete, resuming\n",
                     long(frames.size() - todo.size()), long(frames.size()));
    }
    Progress progress("render", long(todo.size()), quiet);
    const auto start = std::chrono::steady_clock::now();
    ImageBuffers image;
    long done = 0;
    for (long f : todo) {
        // Between frames: a frame is written to a temporary name and renamed, so stopping here
        // keeps every finished frame and leaves no partial one.
        throwIfInterrupted("complete frames are kept, run again to resume");
        // Another render of the folder may have finished it meanwhile.
        if (frameIsComplete(folder / frameFileName(f, format), text)) {
            ++done;
            progress.update(done, rateDetail(done, long(todo.size()), start));
            continue;
        }
        renderFrame(scene, poses[std::size_t(f)], f, settings, image);
        orFail(writeImage(folder / frameFileName(f, format), image, text));
        ++done;
        progress.update(done, rateDetail(done, long(todo.size()), start));
    }
    progress.finish(std::to_string(done) + " frames rendered");
}

void renderVideo(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                 const std::filesystem::path& video, bool quiet) {
    const std::vector<CameraPose> poses = framePoses(path, settings);
    VideoEncoder encoder;
    orFail(encoder.open(video, settings.width, settings.height, settings.fps));
    Progress progress("video", long(poses.size()), quiet);
    const auto start = std::chrono::steady_clock::now();
    ImageBuffers image;
    for (std::size_t f = 0; f < poses.size(); ++f) {
        // Unwinding destroys the encoder, which stops ffmpeg and removes the unfinished video.
        throwIfInterrupted("the unfinished video was removed");
        renderFrame(scene, poses[f], long(f), settings, image);
        orFail(encoder.write(toRgb8(image)));
        progress.update(long(f + 1), rateDetail(long(f + 1), long(poses.size()), start));
    }
    orFail(encoder.finish());
    progress.finish(video.string());
}

}  // namespace flypath::cli
