// Loading a subject into a scene (pipeline/scene_loader.h): a georeferenced model re-centred in
// double renders as the same model at the origin does, in each format survey software writes;
// a z-up file with `up: z` renders as the model turned by hand; and the scene's origin in the
// model file's own coordinates (modelOrigin, modelFrameFromScene).
#include "flypath/pipeline/scene_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "flypath/assets/scene_file.h"
#include "flypath/core/image.h"
#include "support/auto_pose.h"
#include "support/survey_models.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using testing::filePositions;
using testing::kUtmOffset;
using testing::StatueMesh;
using testing::statueMesh;
using testing::TempDir;

struct Still {
    std::vector<int> pixels;  // 8-bit sRGB, as a PNG holds them
    std::optional<glm::dvec3> origin;
    std::vector<std::string> warnings;
};

// The model as `--model FILE --environment studio [--up z]` sees it from the auto camera, on the
// ellipse orbit: where a footprint track starts may flip between two points of a symmetric
// footprint for a change in the last bit of a position, and the view with it.
Still renderStill(const std::filesystem::path& model, UpAxis up = UpAxis::Y) {
    SceneSettings settings = sceneForModel(model, EnvironmentType::Studio, up);
    settings.orbit.shape = OrbitShape::Ellipse;
    settings.orbit.shapeGiven = true;
    Expected<RenderScene> scene = loadRenderScene(settings);
    EXPECT_TRUE(scene) << scene.error().message;
    if (!scene) return {};
    const ImageBuffers image = testing::renderFromAutoPose(*scene, 160, 120);
    Still still{{}, modelOrigin(*scene), scene->warnings()};
    for (std::size_t i = 0; i < image.pixelCount(); ++i) {
        for (int c = 0; c < 3; ++c) still.pixels.push_back(linearToSrgb8(image.color[4 * i + c]));
    }
    return still;
}

double psnr(const std::vector<int>& a, const std::vector<int>& b) {
    if (a.size() != b.size() || a.empty()) return 0.0;
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += double(a[i] - b[i]) * double(a[i] - b[i]);
    const double mse = sum / double(a.size());
    return mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
}

// How each format holds a statue at an offset.
struct Format {
    const char* name;
    const char* extension;
    std::function<void(const std::filesystem::path&, const StatueMesh&, const glm::dvec3&)> write;
};

const Format kFormats[] = {
    {"double PLY", ".ply",
     [](const auto& file, const StatueMesh& mesh, const glm::dvec3& offset) {
         testing::writeStatuePly(file, mesh, filePositions(mesh, offset));
     }},
    {"OBJ text", ".obj",
     [](const auto& file, const StatueMesh& mesh, const glm::dvec3& offset) {
         testing::writeStatueObj(file, mesh, filePositions(mesh, offset));
     }},
    {"glTF node translation", ".gltf",
     [](const auto& file, const StatueMesh& mesh, const glm::dvec3& offset) {
         testing::writeStatueGltf(file, mesh, offset);
     }},
};

TEST(SceneLoader, AStatueAtUtmCoordinatesRendersAsTheSameStatueAtTheOrigin) {
    const TempDir folder;
    const StatueMesh mesh = statueMesh();
    for (const Format& format : kFormats) {
        SCOPED_TRACE(format.name);
        const auto atOrigin = folder / (std::string("origin") + format.extension);
        const auto atUtm = folder / (std::string("utm") + format.extension);
        format.write(atOrigin, mesh, glm::dvec3(0.0));
        format.write(atUtm, mesh, kUtmOffset);
        const Still reference = renderStill(atOrigin);
        const Still georeferenced = renderStill(atUtm);
        ASSERT_FALSE(reference.pixels.empty());
        // As float, 512345.67 resolves 1/32: the head would be a box (31 dB in the issue).
        EXPECT_GE(psnr(reference.pixels, georeferenced.pixels), 50.0);
        EXPECT_TRUE(georeferenced.warnings.empty()) << georeferenced.warnings.front();
        // The scene's origin is the statue's foot (its centre, on the ground) in the file.
        ASSERT_TRUE(georeferenced.origin && reference.origin);
        const glm::dvec3 shift = *georeferenced.origin - *reference.origin;
        EXPECT_NEAR(shift.x, kUtmOffset.x, 1e-6);
        EXPECT_NEAR(shift.y, kUtmOffset.y, 1e-6);
        EXPECT_NEAR(shift.z, kUtmOffset.z, 1e-6);
    }
}

TEST(SceneLoader, AZUpFileWithUpZRendersAsTheModelTurnedByHand) {
    const TempDir folder;
    const StatueMesh mesh = statueMesh();
    // A z-up scanner's file: east, north, height. Turned by hand to y up, north is -z.
    testing::writeStatuePly(folder / "z_up.ply", mesh, filePositions(mesh, kUtmOffset, true));
    const glm::dvec3 turned(kUtmOffset.x, kUtmOffset.z, -kUtmOffset.y);
    testing::writeStatuePly(folder / "y_up.ply", mesh, filePositions(mesh, turned));
    const Still turnedByHand = renderStill(folder / "y_up.ply");
    const Still zUp = renderStill(folder / "z_up.ply", UpAxis::Z);
    ASSERT_FALSE(turnedByHand.pixels.empty());
    EXPECT_TRUE(turnedByHand.pixels == zUp.pixels);  // the turn is exact
    // Read as y-up it lies on its side: another picture.
    EXPECT_LT(psnr(turnedByHand.pixels, renderStill(folder / "z_up.ply").pixels), 30.0);
    // The origin is in the file's own (z-up) coordinates: east, north, height of the foot.
    ASSERT_TRUE(zUp.origin);
    EXPECT_NEAR(zUp.origin->x, kUtmOffset.x, 1e-3);
    EXPECT_NEAR(zUp.origin->y, kUtmOffset.y, 1e-3);
    EXPECT_NEAR(zUp.origin->z, kUtmOffset.z, 0.2);
}

TEST(SceneLoader, TheUpAxisTurnsZUpFilesSoTheirZBecomesY) {
    SubjectSettings subject;
    subject.up = UpAxis::Z;
    const glm::dvec4 p = placementMatrix(subject) * glm::dvec4(1.0, 2.0, 3.0, 1.0);
    EXPECT_EQ(glm::dvec3(p), glm::dvec3(1.0, 3.0, -2.0));
    subject.up = UpAxis::Y;
    EXPECT_EQ(glm::dvec3(placementMatrix(subject) * glm::dvec4(1.0, 2.0, 3.0, 1.0)),
              glm::dvec3(1.0, 2.0, 3.0));
}

TEST(SceneLoader, TheModelFrameIsTheSceneTranslatedByTheOriginWithTheFilesUpAxis) {
    SubjectSettings subject;
    const glm::dvec3 origin(512345.5, 100.25, -4123456.75);
    const glm::dvec4 position(1.0, 2.0, 3.0, 1.0);
    EXPECT_EQ(glm::dvec3(modelFrameFromScene(subject, origin) * position),
              origin + glm::dvec3(position));
    // z up: the model file's point is origin + the position turned back, and glTF's frame is
    // that point turned to y up again.
    subject.up = UpAxis::Z;
    const glm::dvec3 file = origin + glm::dvec3(1.0, -3.0, 2.0);
    EXPECT_EQ(glm::dvec3(modelFrameFromScene(subject, origin) * position),
              glm::dvec3(file.x, file.z, -file.y));
}

TEST(SceneLoader, AScenesSubjectThatKeepsItsPositionsHasNoModelOrigin) {
    Expected<SceneSettings> settings = loadSceneFile(testing::builtInScene());
    ASSERT_TRUE(settings) << settings.error().message;
    Expected<RenderScene> scene = loadRenderScene(*settings);
    ASSERT_TRUE(scene) << scene.error().message;
    EXPECT_FALSE(modelOrigin(*scene));
}

}  // namespace
}  // namespace flypath
