// Point clouds end to end (docs/own_model.md "Point clouds"): `still --model` on XYZ and LAS in
// both environments, a LAS (z-up) planned, rendered in two shards that add up to the whole and
// exported with --with-model as glTF points; FLYPATH_MAX_POINTS and LAZ are exit-2 errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "cli/cli_fixtures.h"
#include "flypath/assets/image_io.h"
#include "flypath/assets/path_file.h"
#include "support/gltf_reading.h"
#include "support/point_files.h"

namespace flypath {
namespace {

using namespace cli_testing;
using testing::LasOptions;
using testing::PointSample;

// 40k points over the bunny-like model, and the same as LAS (z up, UTM-like coordinates).
PointSample bunnySample() { return testing::samplePoints(testing::bunnyLikeModel(), 40'000); }

std::filesystem::path writeLas(const std::filesystem::path& folder, const PointSample& yUp) {
    PointSample zUp = yUp;
    const glm::dvec3 utm(512345.0, 4123456.0, 100.0);
    for (glm::dvec3& p : zUp.positions) p = glm::dvec3(p.x, -p.z, p.y) + utm;
    LasOptions options;
    options.minor = 4;
    options.format = 7;
    options.scale = 0.0001;
    options.offset = utm;
    const auto file = folder / "survey.las";
    testing::writeBytes(file, testing::lasFile(zUp, options));
    return file;
}

long subjectPixels(const ImageBuffers& image) {
    return long(std::count(image.id.begin(), image.id.end(), std::uint8_t(kIdSubject)));
}

TEST(PointCloudCommands, StillOfXyzAndLasInBothEnvironments) {
    TempDir dir;
    const PointSample sample = bunnySample();
    testing::writeText(dir / "bunny.xyz", testing::xyzText(sample, false, true));
    const auto las = writeLas(dir.path(), sample);
    for (const std::string environment : {"studio", "underwater"}) {
        std::vector<long> pixels;
        for (const auto& model : {dir / "bunny.xyz", las}) {
            const auto file = dir / (model.stem().string() + "_" + environment + ".exr");
            const CommandResult result = runFlypath(
                {"still", "--model", model, "--environment", environment, "--camera",
                 "30,auto,auto,15", "-o", file, "--size", "96x64", "--spp", "1", "--quiet"});
            ASSERT_EQ(result.exitCode, 0) << model << " " << environment << describe(result);
            const auto image = readExr(file);
            ASSERT_TRUE(image) << image.error().message;
            EXPECT_GT(subjectPixels(*image), 150) << file;
            pixels.push_back(subjectPixels(*image));
        }
        // The LAS (z up, turned by its default --up z) shows the bunny as the XYZ (y up) does.
        EXPECT_NEAR(double(pixels[1]) / double(pixels[0]), 1.0, 0.05) << environment;
    }
}

TEST(PointCloudCommands, PlanRenderShardsAndExportWithTheModelAsPoints) {
    TempDir dir;
    const auto las = writeLas(dir.path(), bunnySample());
    const nlohmann::json scene = tinySceneFor(las);
    testing::writeText(dir / "survey.json", scene.dump());
    const auto planned = planInto(dir / "survey.json", dir.path());
    ASSERT_FALSE(planned.empty());
    const auto plan = readPathFile(planned);
    ASSERT_TRUE(plan) << plan.error().message;
    EXPECT_FALSE(plan->keyframes.empty());
    ASSERT_TRUE(plan->origin);  // LAS's UTM offset, kept
    EXPECT_GT(plan->origin->x, 5e5);

    const CommandResult first =
        runFlypath({"render", planned, "-o", dir / "frames", "--frames", "0:2", "--quiet"});
    ASSERT_EQ(first.exitCode, 0) << describe(first);
    const CommandResult second =
        runFlypath({"render", planned, "-o", dir / "frames", "--frames", "2:5", "--quiet"});
    ASSERT_EQ(second.exitCode, 0) << describe(second);
    const CommandResult whole = runFlypath({"render", planned, "-o", dir / "whole", "--quiet"});
    ASSERT_EQ(whole.exitCode, 0) << describe(whole);
    for (int frame = 0; frame < 5; ++frame) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", frame);
        EXPECT_EQ(readFile(dir / "frames" / name), readFile(dir / "whole" / name)) << name;
    }

    const auto file = dir / "camera.glb";
    const CommandResult exported =
        runFlypath({"export-gltf", planned, "-o", file, "--with-model", "--quiet"});
    ASSERT_EQ(exported.exitCode, 0) << describe(exported);
    const tinygltf::Model gltf = testing::loadWrittenGltf(file);
    std::size_t points = 0;
    for (const tinygltf::Mesh& mesh : gltf.meshes) {
        for (const tinygltf::Primitive& primitive : mesh.primitives) {
            EXPECT_EQ(primitive.mode, TINYGLTF_MODE_POINTS);
            EXPECT_LT(primitive.indices, 0);
            points += gltf.accessors[std::size_t(primitive.attributes.at("POSITION"))].count;
            EXPECT_TRUE(primitive.attributes.count("COLOR_0"));
        }
    }
    EXPECT_EQ(points, 40'000u);
}

TEST(PointCloudCommands, TheLimitAndLazAreExitTwoErrors) {
    TempDir dir;
    const PointSample sample = bunnySample();
    testing::writeText(dir / "bunny.xyz", testing::xyzText(sample, false, false));
    ::setenv("FLYPATH_MAX_POINTS", "1000", 1);
    const CommandResult limited =
        runFlypath({"score", "--model", dir / "bunny.xyz", "--environment", "studio", "--camera",
                    "auto,auto,auto,auto"});
    ::unsetenv("FLYPATH_MAX_POINTS");
    expectBadInput(limited, (dir / "bunny.xyz").string());
    EXPECT_NE(limited.err.find("the limit maxPoints (1000); raise it with FLYPATH_MAX_POINTS="),
              std::string::npos)
        << limited.err;

    std::string laz = testing::lasFile(sample, LasOptions{});
    laz[104] = char(0x80);
    testing::writeBytes(dir / "survey.laz", laz);
    const CommandResult refused = runFlypath({"still", "--model", dir / "survey.laz", "--camera",
                                              "auto,auto,auto,auto", "-o", dir / "laz.png"});
    expectBadInput(refused, (dir / "survey.laz").string());
    EXPECT_NE(refused.err.find("laszip -i in.laz -o out.las"), std::string::npos) << refused.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "laz.png"));
}

}  // namespace
}  // namespace flypath
