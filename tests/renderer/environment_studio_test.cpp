// The studio look (docs/rendering.md "The studio"): an untextured model reads as a shape (nothing
// clipped, its silhouette a step in brightness), the same on any number of threads, an unlit
// material shows its colour as it is, emission shows without light, a smoother surface has a
// brighter highlight, and a MASK material's cut-outs show what lies behind them.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "flypath/core/image.h"
#include "flypath/core/texel.h"
#include "flypath/core/tone_mapping.h"
#include "flypath/renderer/render_scene.h"
#include "support/legibility.h"
#include "support/render_support.h"
#include "support/test_meshes.h"

namespace flypath {
namespace {

using testing::clippedFraction;
using testing::silhouetteStep;

// A closed box from lo to hi with flat faces (four corners a face, normals outward) and uv
// spanning each face.
TriangleMesh box(const glm::vec3& lo, const glm::vec3& hi) {
    TriangleMesh mesh;
    const glm::vec3 centre = 0.5f * (lo + hi), half = 0.5f * (hi - lo);
    for (int axis = 0; axis < 3; ++axis) {
        for (float side : {-1.0f, 1.0f}) {
            glm::vec3 n(0.0f);
            n[axis] = side;
            const glm::vec3 u = axis == 1 ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
            const glm::vec3 v = glm::cross(n, u);
            const unsigned first = unsigned(mesh.positions.size());
            for (int k = 0; k < 4; ++k) {
                const float a = k == 1 || k == 2 ? 1.0f : -1.0f, b = k >= 2 ? 1.0f : -1.0f;
                mesh.positions.push_back(centre + half * (n + a * u + b * v));
                mesh.normals.push_back(n);
                mesh.uvs.push_back({0.5f + 0.5f * a, 0.5f + 0.5f * b});
            }
            mesh.triangles.push_back({first, first + 1, first + 2});
            mesh.triangles.push_back({first, first + 2, first + 3});
        }
    }
    return mesh;
}

// A raw scan's stand-in: a sphere on a box, no material, no colours.
Model bareModel() {
    Model model;
    model.meshes.push_back(box({-6, 0, -4}, {6, 5, 4}));
    model.meshes.push_back(testing::uvSphere({0.0, 9.0, 0.0}, 4.0, 24, 48));
    return model;
}

// The scene `--model M --environment studio` makes of `model`, seen at 640x360 from the
// camera `30,auto,auto,20`.
struct StudioView {
    ImageBuffers image;
    std::vector<std::uint8_t> rgb;
};
StudioView renderInStudio(Model model, SubjectLighting lighting = SubjectLighting::Materials) {
    SceneSettings settings = testing::modelSceneSettings("studio");
    settings.subjects.front().lighting = lighting;
    Expected<RenderScene> scene = RenderScene::fromModel(std::move(model), settings);
    EXPECT_TRUE(scene) << scene.error().message;
    StudioView view;
    if (!scene) return view;
    const SceneSettings& s = scene->settings();
    const DistanceRange distances = distanceRange(s.orbit);
    const CameraConfig config{30.0, 0.5 * (distances.min + distances.max),
                              0.5 * (s.camera.heightMin + s.camera.heightMax), 20.0};
    RenderOptions options = frameRenderOptions(s.render);
    options.width = 640;
    options.height = 360;
    scene->render(poseFromConfig(config, s.orbit, s.camera.fovDeg), options, view.image);
    view.rgb = toRgb8(view.image);
    return view;
}

TEST(Legibility, MeasuresKnowAnswersOnASyntheticImage) {
    // A 20 x 10 image of grey 100 with a 6 x 4 subject square of grey 150, one pixel clipped.
    const int width = 20, height = 10;
    std::vector<std::uint8_t> rgb(3 * width * height, 100), subject(width * height, 0);
    for (int y = 3; y < 7; ++y) {
        for (int x = 7; x < 13; ++x) {
            subject[std::size_t(y) * width + x] = 1;
            std::fill_n(&rgb[3 * (std::size_t(y) * width + x)], 3, std::uint8_t(150));
        }
    }
    EXPECT_NEAR(silhouetteStep(rgb, subject, width, height), 50.0, 1e-9);
    EXPECT_EQ(clippedFraction(rgb), 0.0);
    rgb[0] = 254;
    EXPECT_NEAR(clippedFraction(rgb), 1.0 / 200.0, 1e-12);
    rgb[0] = 253;
    EXPECT_EQ(clippedFraction(rgb), 0.0);
    // A subject darker than its surroundings steps down.
    for (std::size_t p = 0; p < subject.size(); ++p) {
        if (subject[p]) std::fill_n(&rgb[3 * p], 3, std::uint8_t(40));
    }
    EXPECT_NEAR(silhouetteStep(rgb, subject, width, height), -60.0, 1e-9);
}

TEST(StudioLook, AnUntexturedModelReadsAsAShape) {
    const StudioView view = renderInStudio(bareModel());
    ASSERT_FALSE(view.rgb.empty());
    EXPECT_LE(clippedFraction(view.rgb), 0.01);
    EXPECT_GE(std::abs(silhouetteStep(view.rgb, view.image.subject, 640, 360)), 20.0);
    // The backdrop is grey, not white: the floor and sky stay well below the clip (away from
    // the silhouette, whose pixels mix in the subject).
    int brightest = 0;
    for (int y = 1; y + 1 < 360; ++y) {
        for (int x = 1; x + 1 < 640; ++x) {
            bool nearSubject = false;
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx)
                    nearSubject |= view.image.id[std::size_t(y + dy) * 640 + x + dx] == kIdSubject;
            }
            if (nearSubject) continue;
            const std::uint8_t* c = &view.rgb[3 * (std::size_t(y) * 640 + x)];
            brightest = std::max({brightest, int(c[0]), int(c[1]), int(c[2])});
        }
    }
    EXPECT_LT(brightest, 200);
}

TEST(StudioLook, TheSameImageOnAnyNumberOfThreads) {
    StudioView one, many;
    {
        const tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
        one = renderInStudio(bareModel());
    }
    many = renderInStudio(bareModel());
    ASSERT_FALSE(one.image.color.empty());
    EXPECT_EQ(one.image.color, many.image.color);
}

// A cube whose texture is one solid colour, unlit (KHR_materials_unlit, or --lighting unlit).
Model solidCube(bool unlit) {
    Model model;
    Texture texture;
    texture.width = texture.height = 2;
    for (int i = 0; i < 4; ++i) {
        for (int value : {150, 90, 60, 255}) texture.rgba.push_back(std::uint8_t(value));
    }
    model.textures.push_back(texture);
    Material material;
    material.baseColorTexture = 0;
    material.unlit = unlit;
    model.materials.push_back(material);
    model.meshes.push_back(box({-5, 0, -5}, {5, 10, 5}));
    model.meshes.back().material = 0;
    return model;
}

// The median and the 5th-95th percentile spread of the subject's 8-bit channels and luminance.
struct SubjectColour {
    int median[3] = {0, 0, 0};
    double spread = 0.0;
};
SubjectColour subjectColour(const StudioView& view) {
    std::vector<int> channel[3];
    std::vector<double> luminance;
    for (std::size_t p = 0; p < view.image.pixelCount(); ++p) {
        if (view.image.id[p] != kIdSubject) continue;
        for (int c = 0; c < 3; ++c) channel[c].push_back(view.rgb[3 * p + c]);
        luminance.push_back(testing::luminance8(&view.rgb[3 * p]));
    }
    SubjectColour out;
    if (luminance.empty()) return out;
    for (int c = 0; c < 3; ++c) {
        std::sort(channel[c].begin(), channel[c].end());
        out.median[c] = channel[c][channel[c].size() / 2];
    }
    std::sort(luminance.begin(), luminance.end());
    out.spread = luminance[luminance.size() * 95 / 100] - luminance[luminance.size() * 5 / 100];
    return out;
}

TEST(StudioLook, AnUnlitCubeShowsItsColourOnEveryFace) {
    for (const auto& [unlit, lighting] :
         {std::pair{true, SubjectLighting::Materials}, std::pair{false, SubjectLighting::Unlit}}) {
        const SubjectColour colour = subjectColour(renderInStudio(solidCube(unlit), lighting));
        EXPECT_NEAR(colour.median[0], 150, 4);
        EXPECT_NEAR(colour.median[1], 90, 4);
        EXPECT_NEAR(colour.median[2], 60, 4);
        EXPECT_LE(colour.spread, 6.0);
    }
    // Lit, its faces differ: the key light and the sky's occlusion shape it.
    const SubjectColour lit = subjectColour(renderInStudio(solidCube(true), SubjectLighting::Lit));
    EXPECT_GT(lit.spread, 20.0);
}

TEST(StudioLook, AnEmissiveBlackCubeShowsItsEmissionOnEveryFace) {
    Model model;
    Material material;
    material.baseColorFactor = {0.0f, 0.0f, 0.0f, 1.0f};
    material.emissiveFactor = {0.5f, 0.25f, 0.1f};
    model.materials.push_back(material);
    model.meshes.push_back(box({-5, 0, -5}, {5, 10, 5}));
    model.meshes.back().material = 0;
    const SubjectColour colour = subjectColour(renderInStudio(model));
    const glm::vec3 display = pbrNeutral(material.emissiveFactor);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(colour.median[c], encodeColour(display[c]), 3) << c;
    EXPECT_LE(colour.spread, 6.0) << "not lit, not shadowed";
}

// The brightest luminance on a dark grey sphere of `roughness` (dark, so that its lit side
// stays well below white).
double peakLuminance(float roughness) {
    Model model;
    Material material;
    material.baseColorFactor = {0.1f, 0.1f, 0.1f, 1.0f};
    material.metallicFactor = 0.0f;
    material.roughnessFactor = roughness;
    model.materials.push_back(material);
    model.meshes.push_back(testing::uvSphere({0.0, 5.0, 0.0}, 5.0, 48, 96));
    model.meshes.back().material = 0;
    const StudioView view = renderInStudio(model);
    double peak = 0.0;
    for (std::size_t p = 0; p < view.image.pixelCount(); ++p) {
        if (view.image.id[p] == kIdSubject)
            peak = std::max(peak, testing::luminance8(&view.rgb[3 * p]));
    }
    return peak;
}

TEST(StudioLook, ASmootherSphereHasABrighterHighlight) {
    const double smooth = peakLuminance(0.2f), satin = peakLuminance(0.35f),
                 rough = peakLuminance(1.0f);
    EXPECT_GT(smooth, satin + 20.0);
    EXPECT_GT(satin, rough + 20.0);
}

// The colour of the brightest pixel on a sphere whose base colour is a solid red texture (read
// once a pixel, after its samples are shaded), metal or not.
glm::ivec3 highlightColour(float metallic, float roughness) {
    Model model;
    Texture red;
    red.width = red.height = 1;
    red.rgba = {200, 40, 40, 255};
    model.textures.push_back(red);
    Material material;
    material.baseColorTexture = 0;
    material.metallicFactor = metallic;
    material.roughnessFactor = roughness;
    model.materials.push_back(material);
    TriangleMesh sphere = testing::uvSphere({0.0, 5.0, 0.0}, 5.0, 48, 96);
    sphere.uvs.assign(sphere.positions.size(), glm::vec2(0.5f));
    sphere.material = 0;
    model.meshes.push_back(sphere);
    const StudioView view = renderInStudio(model);
    double peak = -1.0;
    glm::ivec3 colour(0);
    for (std::size_t p = 0; p < view.image.pixelCount(); ++p) {
        const double y = testing::luminance8(&view.rgb[3 * p]);
        if (view.image.id[p] != kIdSubject || y <= peak) continue;
        peak = y;
        colour = {view.rgb[3 * p], view.rgb[3 * p + 1], view.rgb[3 * p + 2]};
    }
    return colour;
}

TEST(StudioLook, AMetalsHighlightTakesItsBaseColour) {
    const glm::ivec3 diffuse = highlightColour(0.0f, 1.0f);  // roughness 1: no highlight
    // A dielectric's highlight is the light's white over the red: green rises with it.
    const glm::ivec3 paint = highlightColour(0.0f, 0.35f);
    EXPECT_GT(paint.g, diffuse.g + 15) << paint.r << " " << paint.g << " " << diffuse.g;
    // A metal's is its base colour's (the texture's red): red rises, green does not.
    const glm::ivec3 metal = highlightColour(1.0f, 0.5f);
    EXPECT_GT(metal.r, diffuse.r + 20) << metal.r << " " << diffuse.r;
    EXPECT_LT(metal.g, diffuse.g + 5) << metal.g << " " << diffuse.g;
}

// The subject pixels of a 10 x 10 upright plate facing +z, under a checker of 4 x 4 texels
// whose alpha is 255 and 0 in turn, as MASK or opaque.
std::size_t plateCoverage(AlphaMode mode) {
    Model model;
    model.meshes.push_back(testing::texturedQuad({{{-5, 0, 0}, {5, 0, 0}, {5, 10, 0}, {-5, 10, 0}}},
                                                 {0, 0, 1}, {{{0, 1}, {1, 1}, {1, 0}, {0, 0}}}, 0));
    model.textures.push_back(testing::alphaChecker(4, 60, 160, 60));
    Material material;
    material.baseColorTexture = 0;
    material.alphaMode = mode;
    model.materials.push_back(material);
    const StudioView view = renderInStudio(model);
    std::size_t count = 0;
    for (std::size_t p = 0; p < view.image.pixelCount(); ++p)
        count += view.image.id[p] == kIdSubject ? 1 : 0;
    return count;
}

TEST(StudioLook, AMaskPlateShowsTheBackdropThroughItsCutOuts) {
    const std::size_t opaque = plateCoverage(AlphaMode::Opaque);
    const std::size_t masked = plateCoverage(AlphaMode::Mask);
    ASSERT_GT(opaque, 1000u);
    EXPECT_NEAR(double(masked) / double(opaque), 0.5, 0.05);
}

}  // namespace
}  // namespace flypath
