#pragma once
// What the render tests share: the built-in scene built once, unshaded views and the box of
// their subject pixels, UV spheres, and the check that a subject-only render
// (RenderOptions::subjectOnly) traces the subject's pixels exactly as a full render.
// Header-only, like the other support headers that need the renderer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <memory>
#include <optional>

#include "flypath/assets/scene_file.h"
#include "flypath/core/camera.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "support/test_support.h"

namespace flypath::testing {

// The built-in scene's settings (scenes/shipwreck/scene.json), with a test failure when they
// do not load.
inline SceneSettings builtInSceneSettings() {
    auto settings = loadSceneFile(builtInScene());
    EXPECT_TRUE(settings.ok()) << (settings.ok() ? "" : settings.error().message);
    return settings.ok() ? settings.value() : SceneSettings{};
}

// The built-in scene, built; null, with a test failure, when it cannot be.
inline std::unique_ptr<RenderScene> builtInRenderScene() {
    auto scene = loadRenderScene(builtInSceneSettings());
    if (!scene.ok()) {
        ADD_FAILURE() << scene.error().message;
        return nullptr;
    }
    return std::make_unique<RenderScene>(std::move(scene).value());
}

// A suite of tests on the built-in scene, built once for the suite.
class BuiltInSceneTest : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        scene_ = builtInRenderScene();
        ASSERT_NE(scene_, nullptr);
    }
    static void TearDownTestSuite() { scene_.reset(); }

    static inline std::unique_ptr<RenderScene> scene_;
};

// The unshaded render (ids, normals, depth) of `pose` at `width` x `height`.
inline ImageBuffers unshadedView(const RenderScene& scene, const CameraPose& pose, int width,
                                 int height, bool subjectOnly = false) {
    RenderOptions options;
    options.width = width;
    options.height = height;
    options.shade = false;
    options.subjectOnly = subjectOnly;
    ImageBuffers view;
    scene.render(pose, options, view);
    return view;
}

// The camera at `angleDeg` in the middle of the scene's distance (radius or standoff), height
// and pitch ranges.
inline CameraPose midRangePose(const SceneSettings& s, double angleDeg) {
    const DistanceRange distances = distanceRange(s.orbit);
    const CameraConfig config{angleDeg, 0.5 * (distances.min + distances.max),
                              0.5 * (s.camera.heightMin + s.camera.heightMax),
                              0.5 * (s.camera.pitchMinDeg + s.camera.pitchMaxDeg)};
    return poseFromConfig(config, s.orbit, s.camera.fovDeg);
}

// The smallest box of whole pixels holding every pixel of the subject (x1 < 0 when none is).
struct PixelBox {
    int x0, y0, x1 = -1, y1 = -1;
};
inline PixelBox subjectPixelBox(const ImageBuffers& view) {
    PixelBox box{view.width, view.height};
    for (int y = 0; y < view.height; ++y) {
        for (int x = 0; x < view.width; ++x) {
            if (view.id[std::size_t(y) * view.width + x] != kIdSubject) continue;
            box.x0 = std::min(box.x0, x);
            box.y0 = std::min(box.y0, y);
            box.x1 = std::max(box.x1, x);
            box.y1 = std::max(box.y1, y);
        }
    }
    return box;
}

// A UV sphere of `rings` x `segments` quads, normals outward, faces counter-clockwise seen
// from outside; with `uvRepeat`, texture coordinates that wrap it that many times (u around,
// v from pole to pole).
inline TriangleMesh uvSphere(glm::dvec3 centre, double radius, int rings, int segments,
                             std::optional<glm::dvec2> uvRepeat = std::nullopt) {
    return uvSphereMesh(rings, segments, [&](TriangleMesh& mesh, const SpherePoint& at) {
        mesh.positions.push_back(glm::vec3(centre + radius * at.unit));
        mesh.normals.push_back(glm::vec3(at.unit));
        if (uvRepeat) {
            mesh.uvs.push_back(
                {float(uvRepeat->x * at.segment / segments), float(uvRepeat->y * at.ring / rings)});
        }
    });
}

// A subject-only render compared with the full render of the same views, pixel by pixel.
struct SubjectOnlyComparison {
    std::size_t pixels = 0;      // compared
    std::size_t subject = 0;     // subject pixels in the full render
    std::size_t traced = 0;      // pixels the subject-only render traced (anything but nothing)
    std::size_t mismatches = 0;  // subject pixels or traced ids that differ

    SubjectOnlyComparison& operator+=(const SubjectOnlyComparison& other) {
        pixels += other.pixels;
        subject += other.subject;
        traced += other.traced;
        mismatches += other.mismatches;
        return *this;
    }
};

// Renders `pose` in full and subject-only; the subject's pixels (ids, normals, depth) must be
// the same, and what the subject-only render traced must be what the full render saw there.
// Also the ids alone of the subject (castOnly, as the playback check renders) and the ids,
// subject indices, depths and normals a shaded render writes beside its colours (the unshaded
// renders trace a tile's packets before they read the hits, the shaded one a packet at a time).
inline SubjectOnlyComparison compareSubjectOnly(const RenderScene& scene, const CameraPose& pose,
                                                int width, int height) {
    const ImageBuffers a = unshadedView(scene, pose, width, height);
    const ImageBuffers b = unshadedView(scene, pose, width, height, true);
    RenderOptions idsOnly;
    idsOnly.width = width;
    idsOnly.height = height;
    idsOnly.shade = false;
    idsOnly.subjectOnly = true;
    idsOnly.castOnly = true;
    RenderOptions shaded = idsOnly;
    shaded.subjectOnly = false;
    shaded.castOnly = false;
    shaded.shade = true;
    ImageBuffers ids, colour;
    scene.render(pose, idsOnly, ids);
    scene.render(pose, shaded, colour);
    EXPECT_TRUE(ids.normal.empty());
    SubjectOnlyComparison result;
    result.pixels = a.pixelCount();
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
        const bool subjectA = a.id[i] == kIdSubject;
        if (subjectA != (b.id[i] == kIdSubject)) ++result.mismatches;
        if (subjectA != (ids.id[i] == kIdSubject) || a.subject[i] != ids.subject[i])
            ++result.mismatches;
        if (a.id[i] != colour.id[i] || a.subject[i] != colour.subject[i] ||
            a.depth[i] != colour.depth[i] ||
            std::memcmp(&a.normal[3 * i], &colour.normal[3 * i], 3 * sizeof(float)) != 0)
            ++result.mismatches;
        if (subjectA && a.depth[i] != ids.depth[i]) ++result.mismatches;
        if (subjectA) {
            ++result.subject;
            if (std::memcmp(&a.normal[3 * i], &b.normal[3 * i], 3 * sizeof(float)) != 0 ||
                a.depth[i] != b.depth[i]) {
                ++result.mismatches;
            }
        }
        if (b.id[i] != kIdNothing) {
            ++result.traced;
            if (a.id[i] != b.id[i]) ++result.mismatches;
        }
    }
    EXPECT_EQ(result.mismatches, 0u);
    return result;
}

// Over views all around the orbit: exact, and (the point of it) far fewer rays than the
// whole images.
inline void expectExactAndCheaper(const SubjectOnlyComparison& all) {
    EXPECT_EQ(all.mismatches, 0u);
    EXPECT_LT(all.traced, all.pixels * 3 / 4);
    EXPECT_GE(all.traced, all.subject);
}

}  // namespace flypath::testing
