#include "render_job.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "common.h"
#include "flypath/assets/frame_manifest.h"
#include "flypath/assets/image_io.h"
#include "interrupt.h"
#include "video.h"

namespace flypath::cli {

void renderFrame(RenderScene& scene, const CameraPose& pose, long frame,
                 const FrameSettings& settings, ImageBuffers& out) {
    orFail(scene.setTime(double(frame) / settings.fps));
    scene.render(pose, frameRenderOptions(settings), out);
}

namespace {

// Writes finished frames on a thread of its own while the next ones render, so encoding or
// compressing a frame (toRgb8, PNG, ffmpeg's pipe) never leaves the render pool waiting. Frames
// are written one at a time in the order they were handed over; at most `depth` wait, each
// in a buffer the renderer then reuses.
class FrameWriter {
public:
    using Write = std::function<Status(long frame, const ImageBuffers& image)>;
    FrameWriter(Write write, std::size_t depth) : write_(std::move(write)), free_(depth) {
        thread_ = std::thread([this] { run(); });
    }
    FrameWriter(const FrameWriter&) = delete;
    FrameWriter& operator=(const FrameWriter&) = delete;
    // Unwinding (an interruption, a failure): the frame being written is finished, the
    // waiting ones are dropped.
    ~FrameWriter() {
        {
            std::lock_guard lock(mutex_);
            abandon_ = true;
            queue_.clear();
            done_ = true;
        }
        changed_.notify_all();
        thread_.join();
    }

    // A buffer to render the next frame into; waits for the writer to free one.
    ImageBuffers& next() {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return !free_.empty(); });
        current_ = std::move(free_.back());
        free_.pop_back();
        return current_;
    }
    // Hands the buffer from next() to the writer. Fails with the first error of an earlier
    // frame's write.
    Status submit(long frame) {
        std::lock_guard lock(mutex_);
        if (!status_) return status_;
        queue_.push_back({frame, std::move(current_)});
        changed_.notify_all();
        return Status::success();
    }
    // Waits until every frame handed over is written.
    Status finish() {
        std::unique_lock lock(mutex_);
        done_ = true;
        changed_.notify_all();
        changed_.wait(lock, [&] { return queue_.empty() && !writing_; });
        return status_;
    }

private:
    void run() {
        std::unique_lock lock(mutex_);
        for (;;) {
            changed_.wait(lock, [&] { return !queue_.empty() || done_; });
            if (queue_.empty() || abandon_) break;
            auto [frame, image] = std::move(queue_.front());
            queue_.pop_front();
            writing_ = true;
            lock.unlock();
            Status status = status_ ? write_(frame, image) : Status::success();
            lock.lock();
            writing_ = false;
            if (status_ && !status) status_ = std::move(status);
            free_.push_back(std::move(image));
            changed_.notify_all();
        }
        writing_ = false;
        changed_.notify_all();
    }

    Write write_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<ImageBuffers> free_;
    std::deque<std::pair<long, ImageBuffers>> queue_;
    ImageBuffers current_;
    Status status_ = Status::success();
    bool writing_ = false;
    bool done_ = false;
    bool abandon_ = false;
    std::thread thread_;
};

// Two buffers: one rendering, one writing.
constexpr std::size_t kWriterDepth = 2;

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
    // Frames are written to a temporary name and renamed, on the writer's thread while the
    // next frame renders.
    FrameWriter writer(
        [&](long f, const ImageBuffers& image) {
            return writeImage(folder / frameFileName(f, format), image, text);
        },
        kWriterDepth);
    long done = 0;
    for (long f : todo) {
        // Between frames: stopping here keeps every finished frame (the one being written
        // is completed) and leaves no partial one.
        throwIfInterrupted("complete frames are kept, run again to resume");
        // Another render of the folder may have finished it meanwhile.
        if (frameIsComplete(folder / frameFileName(f, format), text)) {
            ++done;
            progress.update(done, rateDetail(done, long(todo.size()), start));
            continue;
        }
        renderFrame(scene, poses[std::size_t(f)], f, settings, writer.next());
        orFail(writer.submit(f));
        ++done;
        progress.update(done, rateDetail(done, long(todo.size()), start));
    }
    orFail(writer.finish());
    progress.finish(std::to_string(done) + " frames rendered");
}

void renderVideo(RenderScene& scene, const PathFile& path, const FrameSettings& settings,
                 const std::filesystem::path& video, bool quiet) {
    const std::vector<CameraPose> poses = framePoses(path, settings);
    VideoEncoder encoder;
    orFail(encoder.open(video, settings.width, settings.height, settings.fps));
    Progress progress("video", long(poses.size()), quiet);
    const auto start = std::chrono::steady_clock::now();
    {
        // ffmpeg is fed from the writer's thread while the next frame renders.
        std::vector<std::uint8_t> rgb;
        FrameWriter writer(
            [&](long, const ImageBuffers& image) {
                toRgb8(image, rgb);
                return encoder.write(rgb);
            },
            kWriterDepth);
        for (std::size_t f = 0; f < poses.size(); ++f) {
            // Unwinding stops the writer, then destroys the encoder, which stops ffmpeg and
            // removes the unfinished video.
            throwIfInterrupted("the unfinished video was removed");
            renderFrame(scene, poses[f], long(f), settings, writer.next());
            orFail(writer.submit(long(f)));
            progress.update(long(f + 1), rateDetail(long(f + 1), long(poses.size()), start));
        }
        orFail(writer.finish());
    }
    orFail(encoder.finish());
    progress.finish(video.string());
}

}  // namespace flypath::cli
