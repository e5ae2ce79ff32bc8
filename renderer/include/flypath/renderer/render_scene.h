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

// The sub-pixel sample pattern RenderOptions::spp draws from (the centre, then points placed
// so that every prefix a render stops at averages to the centre; render_scene.cpp), and the
// same with adaptive sampling; frame manifests record it, so that frames of another pattern
// (the R2 sequence, "r2", before) are not resumed (nor frames of another flypath version).
inline constexpr const char* kSamplePattern = "centred";
inline constexpr const char* kAdaptiveSamplePattern = "centred-adaptive";
// Sample `sample`'s offset inside its pixel, in [0, 1)^2 from the pixel's top left corner.
glm::vec2 pixelSampleOffset(int sample);

// Adaptive anti-aliasing (docs/rendering.md "Sampling"): every pixel gets one sample, at its
// centre; a pixel that differs from one of its 8 neighbours in object id (the subject's silhouette,
// seaweed, bubbles), in depth or in colour gets `secondStageSamples` in all, and where those
// samples disagree (they see different objects and their colours differ, or their colours
// spread far) or its colour bent far, the rest up to RenderOptions::spp. On a textured model
// the colour's bend is judged without the textures' own detail (their average in their place),
// which more samples would not change. Samples are the first ones of the same pattern a fixed
// render uses, averaged with equal weights; a refined pixel reads each textured surface once,
// over the part of the pixel its samples on it cover, so that the samples measure which
// surfaces the pixel covers and the texture filter does the rest. Only the first pass's
// finished image and a pixel's own samples decide, so the result is the same for any thread
// count.
struct AdaptiveSampling {
    bool enabled = false;
    // Colours are compared as the 8-bit sRGB values they are written as, by their largest
    // channel difference. A pixel is refined whose colour bends through it (|2 c - a - b| for
    // its neighbours a, b on either side) by more than twice neighbourContrast; on the
    // seafloor, by more than twice seafloorContrast. The seafloor's patterns are filtered over
    // each sample's footprint, so that its centre sample reads the pixel's average: measured
    // on the built-in scene (BENCHMARKS.md "Final frames"), below 12 the sand pixels this adds
    // are smooth gradients and caustic lines that more samples do not change, and those
    // samples did more good on silhouettes.
    int neighbourContrast = 6;
    int seafloorContrast = 12;
    // A depth edge: inverse depth bends through a pixel by more than depthRatio of its own
    // (|2 / d - 1 / d1 - 1 / d2| > depthRatio / d for the neighbours d1, d2 on either side;
    // beside open water, |d - d1| > depthRatio * min(d, d1)). Object and depth edges count only
    // where the two sides' colours differ by more than 2 steps.
    float depthRatio = 0.1f;
    int secondStageSamples = 4;
    // After the second stage, a pixel takes the rest of its samples where they saw more than
    // one object and spread over more than mixedSpread 8-bit steps (an edge of something, what
    // most of the error is), or spread over more than sampleSpread whatever they saw;
    // subjectSpread where one of them saw the subject, whose textures have edges inside one
    // object (at 48 the textured test model lost 2 dB).
    int mixedSpread = 8;
    int sampleSpread = 48;
    int subjectSpread = 16;
};

struct RenderOptions {
    int width = 320;
    int height = 240;
    // Samples per pixel of a fixed stratified pattern; with adaptive sampling, the most a
    // pixel gets.
    int spp = 1;
    AdaptiveSampling adaptive;
    // A fixed render of more than one sample reads each textured surface once a pixel, over
    // the part of the pixel its samples cover, as refined pixels do (docs/rendering.md "Sampling").
    // With supersampleTextures, each sample reads the texture over its own 1 / sqrt(spp) share of
    // the pixel instead: the texture supersampled too, which converges to the texture's box
    // average over the pixel as spp grows whatever the texture filter's own error (what the
    // quality tests compare against), but does not tile the pixel at a few samples.
    bool supersampleTextures = false;
    bool shade = true;     // colour with shadows, caustics and water; false: id/normal/depth only
    bool parallel = true;  // tiles on the TBB pool; false for callers that parallelize over views
    // Primary rays only: depth and id, no normals, nothing shaded. The ray-cast ceiling that
    // evaluation throughput is measured against, and, with subjectOnly, what a score that
    // reads only ids needs (the playback check's thirds error).
    bool castOnly = false;
    // Trace only the pixels that can show the subject; the rest read as open water (id
    // nothing, depth infinite, normal and colour 0). What the mask detector's scores need,
    // exactly, at a fraction of the rays. The pixels come from a hierarchy of boxes around the
    // subject's triangles, built with the scene and at most 64 grid cells a side whatever the
    // model's size, projected conservatively (clipped where a box crosses the camera plane),
    // so finding them costs the same for a 30k- or an 8M-triangle model.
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
    std::size_t subjectBoxes = 0;  // leaves of the subject's box hierarchy (subjectOnly)
    std::size_t environmentTriangles = 0;
    std::size_t seaweedStrands = 0;
    std::size_t bubbles = 0;
};

class RenderScene {
public:
    // A scene from a model in memory (world space, the subject placement applied): generates
    // the environment from the scene seed, resolves the orbit centre and, for --model scenes,
    // scales orbit and camera ranges to the model. Files are read by the assets module
    // (pipeline/scene_loader.h loads a scene's model and calls this).
    // `isa`: the Embree kernels, default widestRayIsa().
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

    // Poses the animated elements (seaweed, bubbles, caustics) for time t in seconds. Not to be
    // called while a render is running. An Embree failure in the rebuild is returned.
    Status setTime(double seconds);
    double time() const;

    // Height of the ground (seafloor or studio plane) at x, z.
    double groundHeight(double x, double z) const;
    // Distance from p to the nearest solid surface (subject, ground, rocks; not seaweed or
    // bubbles), estimated by rays in fixed directions; negative when p is inside a closed
    // object or below the ground. Thread-safe.
    double clearance(const glm::dvec3& p) const;

    // Where the subject's box hierarchy (as RenderOptions::subjectOnly's, without the triangles
    // buried in the ground) projects in a width x height view from `pose`: its bounding
    // rectangle in pixels, not clipped to the image (the framing term, docs/scoring.md "The framing
    // term"). Thread-safe.
    ScreenRect subjectScreenRect(const CameraPose& pose, int width, int height) const;
    // The same for the part of the subject between the frame's left and right edges: where a
    // subject longer than the frame meets its top and bottom (docs/camera_track.md).
    ScreenRect subjectScreenRectBetweenSides(const CameraPose& pose, int width, int height) const;
    // How much every length of the environment is stretched: 1 for scene files, the subject's
    // bounding radius over the built-in wreck's (13 units) for models placed on the ground
    // (docs/own_model.md "Scale-free surroundings").
    double environmentScale() const;

    // Renders the view into `out` (resized as needed; buffers are reused). Deterministic: the
    // result never depends on the thread count. Thread-safe for concurrent calls.
    RenderStats render(const CameraPose& pose, const RenderOptions& options,
                       ImageBuffers& out) const;

    struct Impl;

private:
    explicit RenderScene(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace flypath
