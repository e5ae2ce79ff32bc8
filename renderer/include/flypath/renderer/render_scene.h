#pragma once
// A scene ready to ray-cast: the subject model plus the generated environment, on Embree.
// Embree itself stays private to the renderer module.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "flypath/core/camera.h"
#include "flypath/core/expected.h"
#include "flypath/core/image.h"
#include "flypath/core/mesh.h"
#include "flypath/core/settings.h"

namespace flypath {

// Embree's ray kernels by instruction set. Images differ in a few edge pixels between them, so
// renders that must add up byte for byte use one (docs/scale_out.md "Mixed CPUs").
enum class RayIsa { sse2, sse42, avx, avx2 };
const char* rayIsaName(RayIsa isa);  // "sse2", "sse4.2", "avx", "avx2"
std::optional<RayIsa> parseRayIsa(const std::string& name);
bool cpuSupports(RayIsa isa);
RayIsa widestRayIsa();  // the widest this CPU runs, at most avx2

// The names of the sub-pixel sample pattern of fixed and of adaptive renders. Frame manifests
// record them, so that frames rendered with another pattern are not resumed.
inline constexpr const char* kSamplePattern = "centred";
inline constexpr const char* kAdaptiveSamplePattern = "centred-adaptive";
// Sample `sample`'s offset inside its pixel, in [0, 1)^2 from the pixel's top left corner.
glm::vec2 pixelSampleOffset(int sample);

// Adaptive anti-aliasing (docs/rendering.md "Sampling"): one sample a pixel at its centre, then
// `secondStageSamples` where a pixel differs from a neighbour in object id, depth or colour, and
// the rest up to RenderOptions::spp where those samples disagree.
struct AdaptiveSampling {
    bool enabled = false;
    // Colours are compared as 8-bit sRGB by their largest channel difference: a pixel is refined
    // whose colour bends through it (|2 c - a - b| for neighbours a, b on either side) by more
    // than twice neighbourContrast. The seafloor's patterns are already filtered over each
    // sample's footprint, so its pixels take the larger seafloorContrast.
    int neighbourContrast = 6;
    int seafloorContrast = 12;
    // A depth edge: inverse depth bends through a pixel by more than depthRatio of its own
    // (beside open water, |d - d1| > depthRatio * min(d, d1)).
    float depthRatio = 0.1f;
    int secondStageSamples = 4;
    // After the second stage, the rest of a pixel's samples where they saw more than one object
    // and spread over more than mixedSpread 8-bit steps, or spread over more than sampleSpread
    // (subjectSpread where one saw the subject, whose textures have edges within one object).
    int mixedSpread = 8;
    int sampleSpread = 48;
    int subjectSpread = 16;
};

struct RenderOptions {
    int width = 320;
    int height = 240;
    // Samples per pixel of a fixed pattern; with adaptive sampling, the most a pixel gets.
    int spp = 1;
    AdaptiveSampling adaptive;
    // A render of several samples a pixel reads each textured surface once a pixel, over the
    // part its samples cover (docs/rendering.md "Sampling"). With supersampleTextures each sample
    // reads its own 1 / sqrt(spp) share instead, which converges to the texture's box average as
    // spp grows (the quality tests' reference).
    bool supersampleTextures = false;
    bool shade = true;     // colour with the look's light; false: id/normal/depth only
    bool parallel = true;  // tiles on the TBB pool; false for callers that parallelize over views
    // Primary rays only: depth and id, no normals, nothing shaded; what a score that reads only
    // ids needs (the playback check's thirds error).
    bool castOnly = false;
    // Trace only the pixels that can show the subject (from its box hierarchy, projected
    // conservatively); the rest read as open water: id nothing, depth infinite, normal and
    // colour 0. What the mask detector's scores need, at a fraction of the rays.
    bool subjectOnly = false;
};

// The options of a final frame or still with the render settings (size, sampling, spp).
RenderOptions frameRenderOptions(const RenderSettings& settings);
// kSamplePattern or kAdaptiveSamplePattern, as the settings sample.
const char* samplePattern(const RenderSettings& settings);

// What one render did.
struct RenderStats {
    std::uint64_t samples = 0;        // primary rays traced (a fixed render: pixels x spp)
    std::uint64_t refinedPixels = 0;  // adaptive: pixels that got more than the first sample
};

struct SceneStats {
    std::size_t subjectTriangles = 0;
    std::size_t subjectPoints = 0;  // of point clouds
    std::size_t subjectBoxes = 0;   // leaves of the subject's box hierarchy (subjectOnly)
    std::size_t environmentTriangles = 0;
    std::size_t seaweedStrands = 0;
    std::size_t bubbles = 0;
};

class RenderScene {
public:
    // A scene from a model in memory, in world space (pipeline/scene_loader.h reads the files):
    // generates the environment from the scene seed and, for --model scenes, scales orbit and
    // camera ranges to the model. `isa`: the Embree kernels, default widestRayIsa().
    static Expected<RenderScene> fromModel(Model model, SceneSettings settings,
                                           std::optional<RayIsa> isa = std::nullopt);

    RenderScene(RenderScene&&) noexcept;
    RenderScene& operator=(RenderScene&&) noexcept;
    ~RenderScene();

    const SceneSettings& settings() const;
    const Bounds& subjectBounds() const;
    // Each subject's bounds (scene "subjects"), in the scene's order.
    const std::vector<Bounds>& subjectBoundsEach() const;
    // Whether a camera at `eye` sees the point of interest: the ray towards it meets nothing
    // before it but the point's own subject. Thread-safe.
    bool pointVisible(const glm::dvec3& eye, const PointOfInterest& point) const;
    // The subject as placed in the scene (world space).
    const Model& subject() const;
    SceneStats stats() const;
    const std::vector<std::string>& warnings() const;

    // Poses the animated elements (seaweed, bubbles, caustics) for time t in seconds, not while
    // a render is running; an Embree failure in the rebuild is returned.
    Status setTime(double seconds);
    double time() const;

    // Height of the ground (seafloor or studio plane) at x, z.
    double groundHeight(double x, double z) const;
    // Distance from p to the nearest solid surface (subject, ground, rocks; not seaweed or
    // bubbles), estimated by rays in fixed directions; negative when p is inside a closed
    // object or below the ground. Thread-safe.
    double clearance(const glm::dvec3& p) const;

    // The bounding rectangle in pixels, not clipped to the image, of the subject's box hierarchy
    // (without the triangles buried in the ground) in a width x height view from `pose`: the
    // framing term (docs/scoring.md "The framing term"). Thread-safe.
    ScreenRect subjectScreenRect(const CameraPose& pose, int width, int height) const;
    // The same for the part of the subject between the frame's left and right edges: where a
    // subject longer than the frame meets its top and bottom (docs/camera_track.md).
    ScreenRect subjectScreenRectBetweenSides(const CameraPose& pose, int width, int height) const;
    // How much every length of the environment is stretched: 1 for scene files, the subject's
    // bounding radius over the built-in wreck's (13 units) for models placed on the ground
    // (docs/own_model.md "Scale-free surroundings").
    double environmentScale() const;

    // Renders the view into `out` (resized as needed; buffers are reused), the same whatever the
    // thread count. Thread-safe for concurrent calls.
    RenderStats render(const CameraPose& pose, const RenderOptions& options,
                       ImageBuffers& out) const;

    struct Impl;

private:
    explicit RenderScene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace flypath
