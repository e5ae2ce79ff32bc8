// The public RenderScene: a scene built from a model and its settings, and the render call.
// The work is done by the renderer's parts: embree_scene (the ray caster), the environment
// looks, surfaces, tile_loop and adaptive_sampling.
#include "flypath/renderer/render_scene.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "adaptive_sampling.h"
#include "embree_scene.h"
#include "environment.h"
#include "flypath/core/camera_track.h"
#include "subject_hierarchy.h"
#include "surfaces.h"
#include "texture_filter.h"
#include "tile_loop.h"
#include "view.h"

namespace flypath {

struct RenderScene::Impl {
    Impl(SceneSettings s, Model m, double scale)
        : settings(std::move(s)),
          subject(std::move(m)),
          environment(makeEnvironment(settings, scale)) {}

    SceneSettings settings;
    Model subject;
    Bounds subjectBounds;
    std::vector<Bounds> subjectBoundsEach;  // by subject, in the scene's order
    // The subject's boxes, for the packets a subject-only render traces.
    SubjectHierarchy subjectTree;
    // The same without the triangles buried in the ground: what the framing term can see.
    SubjectHierarchy framingTree;
    std::unique_ptr<Environment> environment;
    std::vector<std::string> warnings;
    double time = 0.0;
    EmbreeScene embree;
    // The mip pyramids of the subject's textures (indexed as Model::textures).
    std::vector<MipTexture> mips;
};

namespace {

// How much the --model orbit (radius 1.9-2.3 bounding radii) must widen for the subject to fit
// whole in the frame: seen from the nearest point of the orbit's ellipse at its largest radius
// (z_scale x radius_max), its top on the upper thirds line and its bottom and sides inside the
// framing margin, at the final render's aspect. The subject's near side is taken half its
// footprint's diagonal closer than its centre; 1 when it already fits.
double orbitFitFactor(const Bounds& bounds, const SceneSettings& settings) {
    const glm::dvec3 extent = glm::dvec3(bounds.max) - glm::dvec3(bounds.min);
    const double radius = std::max(1e-30, double(bounds.radius()));
    const double near = 0.5 * std::sqrt(extent.x * extent.x + extent.z * extent.z);
    const double tanHalf =
        std::tan(glm::radians(std::clamp(settings.camera.fovDeg, 1.0, 179.0)) * 0.5);
    const double aspect = settings.render.height > 0
                              ? double(settings.render.width) / double(settings.render.height)
                              : 16.0 / 9.0;
    const double margin = std::clamp(settings.evaluation.framingMargin, 0.0, 0.2);
    const double below = 2.0 / 3.0 - margin;  // the thirds line to the bottom margin
    const double across = 1.0 - 2.0 * margin;
    const double vertical = near + extent.y / (2.0 * tanHalf * below);
    const double horizontal = near + 2.0 * near / (2.0 * tanHalf * aspect * across);
    const double nearest = std::max(1e-6, settings.orbit.zScale) * 2.3 * radius;
    return std::max(1.0, std::max(vertical, horizontal) / nearest);
}

void translateModel(Model& model, const glm::vec3& offset) {
    for (auto& mesh : model.meshes) {
        for (auto& p : mesh.positions) p += offset;
    }
    model.origin -= glm::dvec3(offset);
}

// A --model subject centred on the origin, resting on the ground (sunk as the look has it),
// with orbit and camera ranges in proportion to it as the built-in scene's are to its wreck
// (radius 25-30 around a wreck of radius 13), widened where it could not be seen whole.
Bounds placeOnGround(RenderScene::Impl& impl, const Bounds& bounds) {
    SceneSettings& s = impl.settings;
    const double groundY = impl.environment->ground().heightAt(0.0, 0.0);
    // On a footprint track the subject sinks as one of the radius its cross-section stands for.
    const double sink = impl.environment->sink(s.orbit.shape == OrbitShape::Footprint
                                                   ? kReferenceRadius * impl.environment->scale()
                                                   : double(bounds.radius()));
    const glm::vec3 offset{-bounds.centre().x, float(groundY - sink) - bounds.min.y,
                           -bounds.centre().z};
    translateModel(impl.subject, offset);
    for (PointOfInterest& point : s.pointsOfInterest)
        if (!point.node.empty()) point.position += glm::dvec3(offset);
    const Bounds placed = impl.subject.bounds();
    const double r = placed.radius();
    const double cy = placed.centre().y;
    const double fit = orbitFitFactor(placed, s);
    s.orbit.radiusMin = 1.9 * r * fit;
    s.orbit.radiusMax = 2.3 * r * fit;
    s.orbit.radiusDelta = 0.077 * r * fit;
    s.orbit.minClearance = 0.11 * r;
    s.orbit.maxHeight = cy + 1.5 * r * fit;
    s.camera.heightMin = std::max(groundY + 2.0 * s.orbit.minClearance, cy + 0.2 * r * fit);
    s.camera.heightMax = cy + 0.8 * r * fit;
    s.camera.heightDelta = 0.19 * r * fit;
    return placed;
}

// Each subject's bounds, and the subject each point of interest belongs to: the one it names,
// or the first whose bounds hold it.
void assignSubjects(RenderScene::Impl& impl) {
    SceneSettings& s = impl.settings;
    impl.subjectBoundsEach.assign(std::max<std::size_t>(1, s.subjects.size()), Bounds{});
    for (const TriangleMesh& mesh : impl.subject.meshes) {
        Bounds& each = impl.subjectBoundsEach[std::size_t(
            std::clamp(mesh.subject, 0, int(impl.subjectBoundsEach.size()) - 1))];
        for (const glm::vec3& p : mesh.positions) each.extend(p);
    }
    for (PointOfInterest& point : s.pointsOfInterest) {
        point.subjectIndex = -1;
        for (std::size_t i = 0; i < s.subjects.size(); ++i) {
            const Bounds& each = impl.subjectBoundsEach[i];
            const bool named = !point.node.empty() && s.subjects[i].name == point.subject;
            const glm::vec3 p(point.position);
            const bool inside = point.node.empty() && !each.empty() &&
                                glm::all(glm::greaterThanEqual(p, each.min)) &&
                                glm::all(glm::lessThanEqual(p, each.max));
            if (named || (inside && point.subjectIndex < 0)) point.subjectIndex = int(i);
        }
    }
}

// The subject's box hierarchies: all of it, and what frames it (triangles wholly more than 2%
// of its radius below the ground, a wreck's keel or a scan's base, left out).
void buildHierarchies(RenderScene::Impl& impl, const Bounds& bounds) {
    impl.subjectTree = SubjectHierarchy(impl.subject.meshes);
    const Heightfield& ground = impl.environment->ground();
    const float margin = 0.02f * bounds.radius();
    const auto buried = [&ground, margin](const glm::vec3& p) {
        return p.y < float(ground.heightAt(p.x, p.z)) - margin;
    };
    impl.framingTree = SubjectHierarchy(
        impl.subject.meshes, [&buried](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
            return !(buried(a) && buried(b) && buried(c));
        });
    if (impl.framingTree.empty()) impl.framingTree = impl.subjectTree;
}

// Sizes `out` for the options (buffers are reused), open water where a subject-only render
// traces nothing.
void prepareBuffers(const RenderOptions& options, ImageBuffers& out) {
    out.width = options.width;
    out.height = options.height;
    const std::size_t pixels = out.pixelCount();
    if (options.shade && !options.castOnly) {
        out.color.resize(pixels * 4);
    } else {
        out.color.clear();
    }
    if (options.castOnly) {
        out.normal.clear();
    } else {
        out.normal.resize(pixels * 3);
    }
    out.depth.resize(pixels);
    out.id.resize(pixels);
    out.subject.resize(pixels);
    if (options.subjectOnly) {
        std::fill(out.normal.begin(), out.normal.end(), 0.0f);
        std::fill(out.depth.begin(), out.depth.end(), kInfinity);
        std::fill(out.id.begin(), out.id.end(), std::uint8_t(kIdNothing));
        std::fill(out.subject.begin(), out.subject.end(), std::uint8_t(0));
        std::fill(out.color.begin(), out.color.end(), 0.0f);
    }
}

// Every mesh of a subject whose settings say lit or unlit gets a material that says so (a copy,
// as subjects may share materials); a mesh without a material keeps the bare albedo.
void applySubjectLighting(const std::vector<SubjectSettings>& subjects, Model& model) {
    std::map<std::pair<int, bool>, int> copies;  // (material, unlit) -> the copy's index
    for (TriangleMesh& mesh : model.meshes) {
        if (mesh.subject < 0 || std::size_t(mesh.subject) >= subjects.size()) continue;
        const SubjectLighting lighting = subjects[std::size_t(mesh.subject)].lighting;
        if (lighting == SubjectLighting::Materials) continue;
        const bool unlit = lighting == SubjectLighting::Unlit;
        const bool known =
            mesh.material >= 0 && std::size_t(mesh.material) < model.materials.size();
        if (known ? model.materials[std::size_t(mesh.material)].unlit == unlit : !unlit) continue;
        const auto key = std::make_pair(known ? mesh.material : -1, unlit);
        auto it = copies.find(key);
        if (it == copies.end()) {
            Material copy;
            if (known) {
                copy = model.materials[std::size_t(mesh.material)];
            } else if (mesh.colors.empty()) {
                copy.baseColorFactor = glm::vec4(glm::vec3(float(kBareSubjectAlbedo)), 1.0f);
            }
            copy.unlit = unlit;
            model.materials.push_back(copy);
            it = copies.emplace(key, int(model.materials.size()) - 1).first;
        }
        mesh.material = it->second;
    }
}

// The finished image's scene light as display light: after every sample is averaged, as the
// tone mapper is not linear.
void toneMapImage(ToneMapping mapping, bool parallel, ImageBuffers& out) {
    if (mapping == ToneMapping::None) return;
    const auto rows = [&](int y0, int y1) {
        toneMapPixels(mapping, out.color.data(), std::size_t(y0) * out.width,
                      std::size_t(y1) * out.width);
    };
    if (parallel) {
        tbb::parallel_for(tbb::blocked_range<int>(0, out.height),
                          [&](const tbb::blocked_range<int>& r) { rows(r.begin(), r.end()); });
    } else {
        rows(0, out.height);
    }
}

}  // namespace

RenderScene::RenderScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RenderScene::RenderScene(RenderScene&&) noexcept = default;
RenderScene& RenderScene::operator=(RenderScene&&) noexcept = default;
RenderScene::~RenderScene() = default;

Expected<RenderScene> RenderScene::fromModel(Model model, SceneSettings settings,
                                             std::optional<RayIsa> isa) {
    Bounds bounds = model.bounds();
    if (bounds.empty()) {
        return Error::badInput(settings.subjects.front().model.string() +
                               ": the model has no triangles");
    }
    resolveEvaluationSize(settings.evaluation, settings.render);
    const bool onGround = settings.subjects.size() == 1 && settings.subjects[0].placeOnGround;
    // A subject placed on the ground gets the footprint track unless the scene names a shape,
    // and then surroundings in proportion to its cross-section (camera_track.h).
    if (onGround && !settings.orbit.shapeGiven) settings.orbit.shape = OrbitShape::Footprint;
    const double scale =
        !onGround ? 1.0
        : settings.orbit.shape == OrbitShape::Footprint
            ? fitFootprintSurroundings(settings, model.meshes, bounds, kReferenceRadius)
            : std::max(1e-6, double(bounds.radius())) / kReferenceRadius;
    applySubjectLighting(settings.subjects, model);
    auto impl = std::make_unique<Impl>(std::move(settings), std::move(model), scale);
    if (onGround) bounds = placeOnGround(*impl, bounds);
    impl->subjectBounds = bounds;
    assignSubjects(*impl);
    SceneSettings& s = impl->settings;
    if (!s.orbit.centreGiven) s.orbit.centre = glm::dvec3(bounds.centre());
    resolveFootprintTrack(s, impl->subject.meshes, bounds, onGround,
                          impl->environment->ground().heightAt(0.0, 0.0));
    impl->environment->populate(bounds);
    impl->warnings = impl->subject.warnings;
    buildHierarchies(*impl, bounds);
    // Each pyramid on its own: the same levels for any thread count.
    const std::vector<Texture>& textures = impl->subject.textures;
    impl->mips.resize(textures.size());
    tbb::parallel_for(std::size_t{0}, textures.size(),
                      [&](std::size_t i) { impl->mips[i] = MipTexture(textures[i]); });
    if (Status status = impl->embree.build(isa.value_or(widestRayIsa()), impl->subject,
                                           *impl->environment, impl->time);
        !status) {
        return status.error();
    }
    return RenderScene(std::move(impl));
}

const SceneSettings& RenderScene::settings() const { return impl_->settings; }
const Bounds& RenderScene::subjectBounds() const { return impl_->subjectBounds; }
const std::vector<Bounds>& RenderScene::subjectBoundsEach() const {
    return impl_->subjectBoundsEach;
}
bool RenderScene::pointVisible(const glm::dvec3& eye, const PointOfInterest& point) const {
    return impl_->embree.pointVisible(eye, point);
}
const Model& RenderScene::subject() const { return impl_->subject; }
const std::vector<std::string>& RenderScene::warnings() const { return impl_->warnings; }

SceneStats RenderScene::stats() const {
    SceneStats stats;
    stats.subjectTriangles = impl_->subject.triangleCount();
    stats.subjectPoints = impl_->subject.pointCount();
    stats.subjectBoxes = impl_->subjectTree.leafCount();
    stats.environmentTriangles = impl_->embree.groundTriangles();
    for (const GeneratedMesh& solid : impl_->environment->solids()) {
        stats.environmentTriangles += solid.mesh->triangles.size();
    }
    impl_->environment->countElements(stats);
    return stats;
}

Status RenderScene::setTime(double seconds) {
    if (seconds == impl_->time) return Status::success();
    impl_->time = seconds;
    return impl_->embree.pose(*impl_->environment, seconds);
}

double RenderScene::time() const { return impl_->time; }

ScreenRect RenderScene::subjectScreenRect(const CameraPose& pose, int width, int height) const {
    return impl_->framingTree.screenRect(pose, width, height);
}

ScreenRect RenderScene::subjectScreenRectBetweenSides(const CameraPose& pose, int width,
                                                      int height) const {
    return impl_->framingTree.screenRectBetweenSides(pose, width, height);
}

double RenderScene::environmentScale() const { return impl_->environment->scale(); }

double RenderScene::groundHeight(double x, double z) const {
    return impl_->environment->ground().heightAt(x, z);
}

double RenderScene::clearance(const glm::dvec3& p) const {
    // Rays reach kClearanceRange times the environment's scale.
    constexpr double kClearanceRange = 1000.0;
    const double aboveGround = p.y - groundHeight(p.x, p.z);
    if (aboveGround < 0.0) return aboveGround;
    return impl_->embree.clearance(p, kClearanceRange * impl_->environment->scale(), aboveGround);
}

RenderOptions frameRenderOptions(const RenderSettings& settings) {
    RenderOptions options;
    options.width = settings.width;
    options.height = settings.height;
    options.spp = settings.spp;
    options.adaptive.enabled = settings.sampling == Sampling::Adaptive;
    return options;
}

RenderStats RenderScene::render(const CameraPose& pose, const RenderOptions& options,
                                ImageBuffers& out) const {
    prepareBuffers(options, out);
    PacketMask mask;
    bool masked = false;
    if (options.subjectOnly) {
        mask.packetWidth = kPacketWidth;
        mask.packetHeight = kPacketHeight;
        masked = impl_->subjectTree.markPackets(pose, options.width, options.height, mask);
    }
    const SurfaceReader surfaces(impl_->embree, *impl_->environment, impl_->subject.materials,
                                 impl_->mips);
    const View view = makeView(pose, options, impl_->environment->scale());
    const ToneMapping toneMapping = impl_->settings.render.toneMapping;
    const FrameContext frame{impl_->embree, *impl_->environment, surfaces,
                             view,          impl_->time,         toneMapping};
    RenderStats stats;
    const bool shade = options.shade && !options.castOnly;
    if (options.adaptive.enabled && shade && !masked && options.spp > 1) {
        renderAdaptive(frame, options, out, stats);
    } else {
        const TilePass pass{options, out, masked ? &mask : nullptr};
        stats.samples =
            forEachTile(options.width, options.height, options.parallel,
                        [&](const TileRect& tile) { return renderTile(frame, pass, tile); });
    }
    if (shade) toneMapImage(frame.toneMapping, options.parallel, out);
    return stats;
}

}  // namespace flypath
