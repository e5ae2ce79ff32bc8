// Point clouds rendered as discs (embree_scene.cpp, surfaces.cpp): 200k points sampled over a
// closed bunny-like model (the Stanford bunny is not on this machine; test_support.h's
// bunnyLikeModel is a comparable closed scan-like surface) cover the mesh's subject pixels
// within 30% at the same cameras, loaded from PLY with normals, PLY without (normals
// estimated) and XYZ; their eye-space normals agree with the mesh's; the subject-only render
// traces their pixels exactly; both looks shade them in their colours.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "flypath/assets/model_loader.h"
#include "flypath/core/camera.h"
#include "flypath/renderer/render_scene.h"
#include "support/point_files.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using namespace flypath::testing;

constexpr std::size_t kPoints = 200'000;
constexpr int kWidth = 320, kHeight = 240;

RenderScene sceneOf(Model model, const std::string& environment = "underwater") {
    auto scene = RenderScene::fromModel(std::move(model), modelSceneSettings(environment));
    EXPECT_TRUE(scene.ok()) << scene.error().message;
    return std::move(scene).value();
}

Model loadedCloud(const std::filesystem::path& file) {
    GltfLoadOptions options;
    options.recentre = true;  // as a --model subject is loaded
    Expected<Model> model = loadModel(file, options);
    EXPECT_TRUE(model) << model.error().message;
    EXPECT_EQ(model->pointCount(), kPoints);
    return std::move(model).value();
}

class PointCloudRender : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        mesh_ = new RenderScene(sceneOf(bunnyLikeModel()));
        const PointSample sample = samplePoints(bunnyLikeModel(), kPoints);
        TempDir dir;
        writeBytes(dir / "normals.ply", plyPoints(sample, true, true));
        writeBytes(dir / "estimated.ply", plyPoints(sample, false, false));
        writeText(dir / "cloud.xyz", xyzText(sample, false, true));
        clouds_ = new std::vector<RenderScene>();
        for (const char* name : {"normals.ply", "estimated.ply", "cloud.xyz"}) {
            clouds_->push_back(sceneOf(loadedCloud(dir / name)));
        }
    }
    static void TearDownTestSuite() {
        delete mesh_;
        delete clouds_;
    }
    static RenderScene* mesh_;
    static std::vector<RenderScene>* clouds_;
};
RenderScene* PointCloudRender::mesh_ = nullptr;
std::vector<RenderScene>* PointCloudRender::clouds_ = nullptr;

TEST_F(PointCloudRender, CoversTheMeshSubjectPixelsWithin30PercentWithAgreeingNormals) {
    const char* names[] = {"PLY with normals", "PLY, normals estimated", "XYZ"};
    for (std::size_t c = 0; c < clouds_->size(); ++c) {
        for (const double angle : {0.0, 70.0, 160.0, 250.0}) {
            const CameraPose pose = midRangePose(mesh_->settings(), angle);
            const ImageBuffers mesh = unshadedView(*mesh_, pose, kWidth, kHeight);
            const ImageBuffers cloud = unshadedView((*clouds_)[c], pose, kWidth, kHeight);
            std::size_t meshPixels = 0, cloudPixels = 0, both = 0;
            double agreement = 0.0;
            for (std::size_t i = 0; i < mesh.id.size(); ++i) {
                const bool inMesh = mesh.id[i] == kIdSubject, inCloud = cloud.id[i] == kIdSubject;
                meshPixels += inMesh;
                cloudPixels += inCloud;
                if (!inMesh || !inCloud) continue;
                ++both;
                const glm::dvec3 a(mesh.normal[3 * i], mesh.normal[3 * i + 1],
                                   mesh.normal[3 * i + 2]);
                const glm::dvec3 b(cloud.normal[3 * i], cloud.normal[3 * i + 1],
                                   cloud.normal[3 * i + 2]);
                agreement += glm::dot(a, b);
            }
            SCOPED_TRACE(std::string(names[c]) + " at " + std::to_string(angle) + " degrees");
            ASSERT_GT(meshPixels, 2000u);
            EXPECT_NEAR(double(cloudPixels) / double(meshPixels), 1.0, 0.3);
            EXPECT_GT(double(both) / double(meshPixels), 0.95);
            EXPECT_GT(agreement / double(both), 0.9) << "mean cosine of the eye-space normals";
        }
    }
}

TEST_F(PointCloudRender, SubjectOnlyRendersTraceEveryDiscPixel) {
    SubjectOnlyComparison all;
    for (const double angle : {20.0, 200.0}) {
        all += compareSubjectOnly((*clouds_)[1], midRangePose(mesh_->settings(), angle), kWidth,
                                  kHeight);
    }
    expectExactAndCheaper(all);
}

TEST(PointCloudShading, BothLooksShadeTheDiscsInTheirColours) {
    // A red and a blue half: the lit colour follows each point's own.
    PointSample sample = samplePoints(bunnyLikeModel(), 50'000);
    for (std::size_t i = 0; i < sample.positions.size(); ++i) {
        sample.colors[i] = sample.positions[i].x < 0.0 ? std::array<std::uint8_t, 3>{230, 20, 20}
                                                       : std::array<std::uint8_t, 3>{20, 20, 230};
    }
    TempDir dir;
    writeText(dir / "halves.xyz", xyzText(sample, true, true));
    for (const std::string environment : {"studio", "underwater"}) {
        Expected<Model> model = loadModel(dir / "halves.xyz");
        ASSERT_TRUE(model) << model.error().message;
        RenderScene scene = sceneOf(std::move(model).value(), environment);
        RenderOptions options;
        options.width = 160;
        options.height = 120;
        ImageBuffers view;
        // From the front (+z), so the halves are left and right in the image.
        scene.render(midRangePose(scene.settings(), 90.0), options, view);
        std::vector<double> redOverBlue;
        for (std::size_t i = 0; i < view.id.size(); ++i) {
            if (view.id[i] != kIdSubject) continue;
            redOverBlue.push_back((view.color[4 * i] + 1e-4) / (view.color[4 * i + 2] + 1e-4));
        }
        SCOPED_TRACE(environment);
        ASSERT_GT(redOverBlue.size(), 500u);
        // The red half is far redder than the blue one, whatever the look's light.
        std::sort(redOverBlue.begin(), redOverBlue.end());
        const double bluer = redOverBlue[redOverBlue.size() / 5];
        const double redder = redOverBlue[redOverBlue.size() * 4 / 5];
        EXPECT_GT(redder / bluer, 4.0);
    }
}

}  // namespace
}  // namespace flypath
