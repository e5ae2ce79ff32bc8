// Adaptive anti-aliasing and filtered textures: the default frame settings against a 64-spp
// fixed render of the same view (the built-in scene at a keyframe of its planned path, and a
// textured model), the same bytes for any thread count, and the mip pyramid's averages.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <limits>

#include "flypath/assets/scene_file.h"
#include "flypath/core/texel.h"
#include "flypath/pipeline/scene_loader.h"
#include "flypath/renderer/render_scene.h"
#include "support/render_support.h"
#include "texture_filter.h"

namespace flypath {
namespace {

// Small frames keep the 64-spp references quick; more edges fall on each pixel than at the
// default 1280x720, so this is the harder case for the PSNR.
constexpr int kWidth = 640;
constexpr int kHeight = 360;

RenderOptions defaultFrame(int width = kWidth, int height = kHeight) {
    RenderSettings settings;  // the defaults `render` and `still` use
    settings.width = width;
    settings.height = height;
    return frameRenderOptions(settings);
}

RenderOptions fixedFrame(int spp, int width = kWidth, int height = kHeight) {
    RenderOptions options = defaultFrame(width, height);
    options.adaptive.enabled = false;
    options.spp = spp;
    return options;
}

TEST(FrameSettings, DefaultIsAdaptiveUpToSixteenSamples) {
    const RenderOptions options = frameRenderOptions(RenderSettings{});
    EXPECT_TRUE(options.adaptive.enabled);
    EXPECT_EQ(options.spp, 16);
    EXPECT_STREQ(samplePattern(RenderSettings{}), kAdaptiveSamplePattern);
    RenderSettings fixed;
    fixed.sampling = Sampling::Fixed;
    EXPECT_FALSE(frameRenderOptions(fixed).adaptive.enabled);
    EXPECT_STREQ(samplePattern(fixed), kSamplePattern);
}

class BuiltInFrames : public testing::BuiltInSceneTest {
protected:
    // Keyframe 3 of the built-in scene's default plan (`flypath plan`): low over the sand,
    // the wreck, seaweed, bubbles and caustics in view.
    static CameraPose keyframe() {
        const SceneSettings& s = scene_->settings();
        return poseFromConfig({98.18, 26.33, 4.65, 9.92}, s.orbit, s.camera.fovDeg);
    }
};

TEST_F(BuiltInFrames, DefaultKeyframeIsCloseTo64SamplesForFewerRaysThanFour) {
    ImageBuffers reference, adaptive, four;
    scene_->render(keyframe(), fixedFrame(64), reference);
    const RenderStats stats = scene_->render(keyframe(), defaultFrame(), adaptive);
    scene_->render(keyframe(), fixedFrame(4), four);
    const double pixels = double(kWidth) * kHeight;
    const double psnr = psnr8(adaptive, reference);
    // Just under what it gives at 640x360 (BENCHMARKS.md "Final frames").
    EXPECT_GE(psnr, 51.0) << psnr;
    // Better than four samples everywhere, for fewer rays.
    EXPECT_GT(psnr, psnr8(four, reference));
    EXPECT_LT(double(stats.samples), 4.0 * pixels);
    // Some pixels, not all, were refined; the AOVs are the first (centre) sample's.
    EXPECT_GT(stats.refinedPixels, 0u);
    EXPECT_LT(double(stats.refinedPixels), 0.5 * pixels);
    EXPECT_EQ(adaptive.id, reference.id);
    EXPECT_EQ(adaptive.depth, reference.depth);
}

TEST_F(BuiltInFrames, AdaptiveFramesAreTheSameBytesOnAnyThreadCount) {
    RenderOptions options = defaultFrame(161, 97);  // not a multiple of the tile size
    ImageBuffers one, two, serial;
    tbb::task_arena(1).execute([&] { scene_->render(keyframe(), options, one); });
    tbb::task_arena(2).execute([&] { scene_->render(keyframe(), options, two); });
    options.parallel = false;
    scene_->render(keyframe(), options, serial);
    EXPECT_EQ(one.color, two.color);
    EXPECT_EQ(one.color, serial.color);
    EXPECT_EQ(one.normal, two.normal);
    EXPECT_EQ(one.depth, two.depth);
    EXPECT_EQ(one.id, two.id);
}

TEST_F(BuiltInFrames, OneSampleMaximumIsTheFixedOneSampleRender) {
    RenderOptions adaptive = defaultFrame();
    adaptive.spp = 1;
    ImageBuffers a, b;
    const RenderStats stats = scene_->render(keyframe(), adaptive, a);
    scene_->render(keyframe(), fixedFrame(1), b);
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(stats.samples, std::uint64_t(kWidth) * kHeight);
}

// A textured model: a sphere and a floor under a checker of 1024x1024 texels (32 squares),
// repeated, so that far away many texels fall under a pixel.
Texture checker(int size, int squares) {
    Texture texture;
    texture.width = texture.height = size;
    texture.rgba.resize(std::size_t(size) * size * 4);
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool dark = ((x * squares / size) + (y * squares / size)) % 2 == 0;
            const glm::vec4 colour =
                dark ? glm::vec4(0.05f, 0.1f, 0.15f, 1.0f) : glm::vec4(0.8f, 0.6f, 0.3f, 1.0f);
            encodeTexel(colour, &texture.rgba[(std::size_t(y) * size + x) * 4]);
        }
    }
    return texture;
}

Model texturedModel() {
    Model model;
    model.textures.push_back(checker(1024, 32));
    model.materials.push_back({glm::vec4(1.0f), 0});
    TriangleMesh sphere = testing::uvSphere({0.0, 3.1, 0.0}, 3.0, 64, 128, glm::dvec2(4.0, 2.0));
    sphere.material = 0;
    model.meshes.push_back(std::move(sphere));
    // A 40 x 40 floor, the checker repeated 4 times across it, a little above the studio's
    // ground plane (which it hides).
    TriangleMesh floor;
    floor.positions = {{-20, 0.1f, -20}, {20, 0.1f, -20}, {20, 0.1f, 20}, {-20, 0.1f, 20}};
    floor.normals.assign(4, glm::vec3(0, 1, 0));
    floor.uvs = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    floor.triangles = {{0, 2, 1}, {0, 3, 2}};
    floor.material = 0;
    model.meshes.push_back(std::move(floor));
    return model;
}

// A model in the studio (no seafloor, no water), with a hard key light and no sky occlusion:
// the textures' sampling alone is under test, not the noise of the studio's soft light.
Expected<RenderScene> inStudio(Model model) {
    SceneSettings settings;
    settings.environment = EnvironmentType::Studio;
    settings.studio.sunRadiusDeg = 0.0;
    settings.studio.occlusionRays = 0;
    return RenderScene::fromModel(std::move(model), settings);
}

// The textured model's sphere on its floor, from in front and above.
CameraPose sphereView() {
    CameraPose pose;
    pose.position = {0.0, 5.0, 14.0};
    pose.direction = glm::normalize(glm::dvec3(0.0, -2.0, -14.0));
    pose.fovDeg = 50.0;
    return pose;
}

// Straight down on the textured model's floor, away from the sphere and its shadow.
CameraPose floorFromAbove() {
    CameraPose pose;
    pose.position = {14.0, 6.0, 14.0};
    pose.direction = {0.0, -1.0, 0.0};
    pose.up = {0.0, 0.0, -1.0};
    pose.fovDeg = 50.0;
    return pose;
}

TEST(TexturedModel, DefaultStillIsCloseTo64Samples) {
    auto built = inStudio(texturedModel());
    ASSERT_TRUE(built.ok()) << built.error().message;
    const RenderScene& scene = *built;
    const CameraPose pose = sphereView();
    // The reference supersamples the texture too (each of its 64 samples reads its own share
    // of the pixel): the texture filter's own error counts against the default still.
    RenderOptions supersampled = fixedFrame(64);
    supersampled.supersampleTextures = true;
    ImageBuffers reference, adaptive;
    scene.render(pose, supersampled, reference);
    scene.render(pose, defaultFrame(), adaptive);
    ImageBuffers one, four, sixtyFour;
    scene.render(pose, fixedFrame(1), one);
    scene.render(pose, fixedFrame(4), four);
    scene.render(pose, fixedFrame(64), sixtyFour);
    // Sharp checker edges everywhere and a horizon at a grazing angle against the studio's grey
    // backdrop: just under what it gives at this size (BENCHMARKS.md "Final frames").
    const double psnr = psnr8(adaptive, reference);
    EXPECT_GE(psnr, 47.5) << psnr;
    // A fixed render reads the texture once per surface a pixel, as refined pixels do: more
    // samples are better, the default better still, and close to a fixed 64-sample render (what
    // differs is only where edges cross).
    EXPECT_GT(psnr8(four, reference), psnr8(one, reference) + 4.0);
    EXPECT_GT(psnr, psnr8(four, reference) + 1.0);
    EXPECT_GE(psnr8(adaptive, sixtyFour), 54.5) << psnr8(adaptive, sixtyFour);
}

TEST(TexturedModel, TheTexturesOwnDetailTakesNoMoreSamples) {
    // Looking straight down on the checker floor, away from the sphere and its shadow: every
    // pixel's colour bends (the checker's edges), but more samples on one textured surface
    // would read the same filtered texture, so none is refined (docs/rendering.md "Sampling").
    auto built = inStudio(texturedModel());
    ASSERT_TRUE(built.ok()) << built.error().message;
    const CameraPose pose = floorFromAbove();
    RenderOptions options = defaultFrame(160, 90);
    ImageBuffers image;
    const RenderStats stats = built->render(pose, options, image);
    const double pixels = double(options.width) * options.height;
    EXPECT_EQ(stats.refinedPixels, 0u);
    EXPECT_EQ(double(stats.samples), pixels);
    // The same floor untextured, in the same light: also no pixel refined, and the textured
    // image is no flat colour (its checker is seen).
    Model plain = texturedModel();
    plain.materials[0].baseColorTexture = -1;
    auto flat = inStudio(std::move(plain));
    ASSERT_TRUE(flat.ok());
    ImageBuffers untextured;
    EXPECT_EQ(flat->render(pose, options, untextured).refinedPixels, 0u);
    float low = 1.0f, high = 0.0f;
    for (std::size_t i = 0; i < image.color.size(); i += 4) {
        low = std::min(low, image.color[i]);
        high = std::max(high, image.color[i]);
    }
    EXPECT_GT(high - low, 0.3f);
}

TEST(TexturedModel, AnotherSurfaceBesideATextureIsAnEdge) {
    // The same view, the floor split where the camera looks: the checker to the left, to the
    // right a plain material of the checker's average colour. Same object, same plane, and the
    // image without the texture's detail is flat across the seam; the pixels along it still
    // take more samples (their neighbours show another surface), and only they.
    Model model = texturedModel();
    model.meshes.pop_back();  // the floor
    const Texture& texture = model.textures[0];
    glm::vec4 mean(0.0f);
    const std::size_t texels = texture.rgba.size() / 4;
    for (std::size_t i = 0; i < texels; ++i) mean += glm::vec4(glm::vec3(texture.texel(i)), 1.0f);
    mean /= float(texels);
    model.materials.push_back({mean, -1});
    const auto half = [](float x0, float x1, int material) {
        TriangleMesh floor;
        floor.positions = {{x0, 0.1f, -20}, {x1, 0.1f, -20}, {x1, 0.1f, 20}, {x0, 0.1f, 20}};
        floor.normals.assign(4, glm::vec3(0, 1, 0));
        floor.uvs = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
        floor.triangles = {{0, 2, 1}, {0, 3, 2}};
        floor.material = material;
        return floor;
    };
    model.meshes.push_back(half(-20.0f, 14.03f, 0));
    model.meshes.push_back(half(14.03f, 20.0f, 1));
    auto built = inStudio(std::move(model));
    ASSERT_TRUE(built.ok()) << built.error().message;
    const CameraPose pose = floorFromAbove();
    RenderOptions options = defaultFrame(160, 90);
    ImageBuffers image, reference;
    const RenderStats stats = built->render(pose, options, image);
    // The seam is a column of the image: one or two pixels wide, 90 tall.
    EXPECT_GE(stats.refinedPixels, std::uint64_t(options.height));
    EXPECT_LE(stats.refinedPixels, std::uint64_t(3 * options.height));
    RenderOptions fixed = options;
    fixed.adaptive.enabled = false;
    fixed.spp = 64;
    fixed.supersampleTextures = true;
    built->render(pose, fixed, reference);
    // Just under what it gives; the seam's pixels unrefined, each reading one side's texture
    // over the whole pixel, fall far below.
    EXPECT_GE(psnr8(image, reference), 49.0) << psnr8(image, reference);
}

TEST(TexturedModel, AdaptiveFramesAreTheSameBytesOnAnyThreadCount) {
    // Refined pixels read each textured surface once, over the part of the pixel their
    // samples on it cover (docs/rendering.md "Sampling"): in the same order whatever thread renders
    // the tile.
    auto built = inStudio(texturedModel());
    ASSERT_TRUE(built.ok()) << built.error().message;
    const CameraPose pose = sphereView();
    RenderOptions options = defaultFrame(161, 97);  // not a multiple of the tile size
    ImageBuffers one, two, serial;
    tbb::task_arena(1).execute([&] { built->render(pose, options, one); });
    tbb::task_arena(2).execute([&] { built->render(pose, options, two); });
    options.parallel = false;
    const RenderStats stats = built->render(pose, options, serial);
    EXPECT_GT(stats.refinedPixels, 0u);
    EXPECT_EQ(one.color, two.color);
    EXPECT_EQ(one.color, serial.color);
    // A fixed render's textured parts too.
    RenderOptions fixed = fixedFrame(6, 161, 97);
    ImageBuffers fixedOne, fixedTwo;
    tbb::task_arena(1).execute([&] { built->render(pose, fixed, fixedOne); });
    tbb::task_arena(2).execute([&] { built->render(pose, fixed, fixedTwo); });
    EXPECT_EQ(fixedOne.color, fixedTwo.color);
}

TEST(MipTexture, LevelsAverageTheTextureAndSmallFootprintsAreBilinear) {
    const Texture texture = checker(48, 6);  // not a power of two
    const MipTexture mips(texture);
    ASSERT_EQ(mips.levels(), 6);  // 48, 24, 12, 6, 3, 1 texels a side
    glm::dvec4 mean(0.0);
    const std::size_t texels = texture.rgba.size() / 4;
    for (std::size_t i = 0; i < texels; ++i) mean += glm::dvec4(texture.texel(i));
    mean /= double(texels);
    // A footprint of the whole texture reads its mean from the 1x1 level, within the 8-bit
    // steps each of the five levels above it was stored in (about 0.005 in linear at 0.4).
    const glm::vec4 far = mips.sample({0.3f, 0.7f}, 1000.0f);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(far[c], mean[c], 0.01);
    // Up to one texel it is the texture's own bilinear lookup, bit for bit.
    for (const glm::vec2 uv : {glm::vec2(0.01f, 0.5f), glm::vec2(0.77f, 0.123f)}) {
        EXPECT_EQ(mips.sample(uv, 0.5f), texture.sample(uv));
        EXPECT_EQ(mips.sample(uv, 1.0f), texture.sample(uv));
    }
    // On the edge between two checker squares (8 texels each), a footprint of one square
    // blurs them: between the dark and light colours, not either.
    const glm::vec4 blurred = mips.sample({8.0f / 48.0f, 4.0f / 48.0f}, 8.0f);
    EXPECT_GT(blurred.r, 0.1f);
    EXPECT_LT(blurred.r, 0.75f);
}

TEST(MipTexture, ParallelogramFootprintsReadTheBoxAverage) {
    const Texture texture = checker(256, 16);  // squares of 16 texels, edges on the mip grid
    const MipTexture mips(texture);
    // The box average over a parallelogram, from 64 x 64 bilinear lookups (as many samples a
    // pixel, each its own texel's worth, would read).
    const auto boxAverage = [&](glm::vec2 uv, glm::vec2 a, glm::vec2 b) {
        glm::dvec4 sum(0.0);
        constexpr int n = 64;
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const float s = (i + 0.5f) / n - 0.5f, t = (j + 0.5f) / n - 0.5f;
                sum += glm::dvec4(texture.sample(uv + s * a + t * b));
            }
        }
        return glm::vec4(sum / double(n * n));
    };
    std::uint64_t state = 12345;
    const auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return float((state >> 11) * 0x1.0p-53);
    };
    double shares = 0.0, single = 0.0;
    const int cases = 200;
    for (int c = 0; c < cases; ++c) {
        const glm::vec2 uv{next(), next()};
        // A pixel of 4-20 texels, seen square on or at a slant up to 1:6, at any angle.
        const float width = (4.0f + 16.0f * next()) / 256.0f, slant = 1.0f + 5.0f * next();
        const float angle = 6.2831853f * next();
        const glm::vec2 along{std::cos(angle), std::sin(angle)};
        const glm::vec2 a = width * slant * along, b = width * glm::vec2(-along.y, along.x);
        const float truth = boxAverage(uv, a, b).r;
        shares += std::pow(double(mips.sample(uv, a, b).r - truth), 2);
        // One trilinear lookup over the same area.
        const float texels = 256.0f * std::sqrt(std::abs(a.x * b.y - a.y * b.x));
        single += std::pow(double(mips.sample(uv, texels).r - truth), 2);
    }
    const double contrast = 0.8 - 0.05;  // the checker's red channel, light minus dark
    const double rmsShares = std::sqrt(shares / cases) / contrast;
    const double rmsSingle = std::sqrt(single / cases) / contrast;
    // About half the first bound, and far below one lookup.
    EXPECT_LT(rmsShares, 0.005) << rmsShares;
    EXPECT_LT(rmsShares, 0.1 * rmsSingle) << rmsShares << " " << rmsSingle;
    // Within a texel it is the texture's own lookup.
    const glm::vec2 uv{0.37f, 0.61f};
    EXPECT_EQ(mips.sample(uv, glm::vec2(0.5f / 256, 0.0f), glm::vec2(0.0f, 0.5f / 256)),
              texture.sample(uv));
    // A footprint flattened to a line across four squares reads their average, not a texel.
    const glm::vec4 line =
        mips.sample({0.5f, 0.53f}, glm::vec2(64.0f / 256, 0.0f), glm::vec2(0.0f));
    EXPECT_NEAR(line.r, boxAverage({0.5f, 0.53f}, glm::vec2(64.0f / 256, 0.0f), glm::vec2(0.0f)).r,
                0.02);
    // NaN sides read the texel, infinite ones the whole texture's mean; both finite.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    EXPECT_EQ(mips.sample(uv, glm::vec2(0.1f, 0.0f), glm::vec2(nan)), texture.sample(uv));
    const glm::vec4 whole = mips.sample(uv, glm::vec2(inf, 0.0f), glm::vec2(0.0f, 0.1f));
    // The squares' mean as the 8-bit texture holds them, within the steps of the eight levels
    // stored above it.
    const float dark = kTexelTables.colour[encodeColour(0.05f)];
    const float light = kTexelTables.colour[encodeColour(0.8f)];
    EXPECT_NEAR(whole.r, 0.5f * (light + dark), 0.01);
}

TEST(SamplePattern, EveryPrefixARenderStopsAtIsCentredAndMeasuresEdges) {
    EXPECT_EQ(pixelSampleOffset(0), glm::vec2(0.5f));
    for (int n : {1, 4, 6, 8, 10, 12, 16, 64, 100}) {
        glm::dvec2 mean(0.0);
        for (int i = 0; i < n; ++i) {
            const glm::vec2 o = pixelSampleOffset(i);
            EXPECT_GE(o.x, 0.0f);
            EXPECT_LT(o.x, 1.0f);
            EXPECT_GE(o.y, 0.0f);
            EXPECT_LT(o.y, 1.0f);
            mean += glm::dvec2(o);
        }
        mean /= double(n);
        EXPECT_NEAR(mean.x, 0.5, 1e-4) << n;
        EXPECT_NEAR(mean.y, 0.5, 1e-4) << n;
    }
    // The area a straight edge covers in the pixel, from n point samples, against the exact
    // area (from a 256 x 256 grid): random edges that cross the pixel's neighbourhood.
    std::uint64_t state = 777;
    const auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double((state >> 11) * 0x1.0p-53);
    };
    const auto rmsError = [&](int n) {
        double sum = 0.0;
        std::uint64_t saved = state;
        const int edges = 300;
        for (int e = 0; e < edges; ++e) {
            const double angle = 6.283185307 * next(), offset = 1.2 * next() - 0.6;
            const glm::dvec2 normal{std::cos(angle), std::sin(angle)};
            const auto inside = [&](glm::dvec2 p) {
                return glm::dot(normal, p - glm::dvec2(0.5)) > offset;
            };
            int covered = 0;
            for (int y = 0; y < 256; ++y)
                for (int x = 0; x < 256; ++x) covered += inside({(x + 0.5) / 256, (y + 0.5) / 256});
            int hits = 0;
            for (int i = 0; i < n; ++i) hits += inside(glm::dvec2(pixelSampleOffset(i)));
            sum += std::pow(double(hits) / n - covered / 65536.0, 2);
        }
        state = saved;
        return std::sqrt(sum / edges);
    };
    // Just above what the pattern gives, in fractions of the pixel.
    EXPECT_LT(rmsError(4), 0.12);
    EXPECT_LT(rmsError(12), 0.055);
}

}  // namespace
}  // namespace flypath
