// Point clouds (point_cloud.h): PLY without faces, OBJ with only v lines, XYZ/PTS text and LAS
// 1.2-1.4 written here, with and without normals and colours; LAZ refused; the maxPoints limit;
// errors naming the line or record; the disc radii and estimated normals on known shapes.
#include "point_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "flypath/assets/model_loader.h"
#include "flypath/core/texel.h"
#include "support/load_errors.h"
#include "support/point_files.h"
#include "support/test_support.h"

namespace flypath {
namespace {

using namespace flypath::testing;
namespace fs = std::filesystem;

// A 20 x 20 grid of points 0.1 apart on the plane y = 0, colours by column.
PointSample planeSample() {
    PointSample sample;
    for (int i = 0; i < 20; ++i) {
        for (int j = 0; j < 20; ++j) {
            sample.positions.emplace_back(0.1 * i, 0.0, 0.1 * j);
            sample.normals.emplace_back(0.0, 1.0, 0.0);
            sample.colors.push_back({std::uint8_t(10 * i), 128, 255});
        }
    }
    return sample;
}

const TriangleMesh& onlyCloud(const Model& model) {
    EXPECT_EQ(model.meshes.size(), 1u);
    EXPECT_TRUE(model.meshes.at(0).isPointCloud());
    return model.meshes.at(0);
}

// What every cloud loaded from planeSample() must be: its points, a radius each near the
// spacing, normals along +-y, and colours when the file has them.
void expectPlane(const Model& model, bool colors, const glm::dvec3& offset = glm::dvec3(0.0)) {
    const TriangleMesh& cloud = onlyCloud(model);
    ASSERT_EQ(cloud.positions.size(), 400u);
    ASSERT_EQ(cloud.pointRadii.size(), 400u);
    ASSERT_EQ(cloud.normals.size(), 400u);
    EXPECT_TRUE(cloud.triangles.empty());
    const glm::dvec3 first = glm::dvec3(cloud.positions[0]) + model.origin - offset;
    EXPECT_NEAR(first.x, 0.0, 1e-6);
    EXPECT_NEAR(first.y, 0.0, 1e-6);
    EXPECT_NEAR(first.z, 0.0, 1e-6);
    const glm::dvec3 last = glm::dvec3(cloud.positions[399]) + model.origin - offset;
    EXPECT_NEAR(last.x, 1.9, 1e-6);
    EXPECT_NEAR(last.z, 1.9, 1e-6);
    for (std::size_t i = 0; i < 400; ++i) {
        // The 8th neighbour on a grid of spacing 0.1 is a diagonal one (0.141); on the border
        // one farther, at a corner 0.283.
        const glm::dvec3 p = glm::dvec3(cloud.positions[i]) + model.origin - offset;
        const bool border = std::min({p.x, p.z, 1.9 - p.x, 1.9 - p.z}) < 0.05;
        EXPECT_GE(cloud.pointRadii[i], 0.099f) << i;
        EXPECT_LE(cloud.pointRadii[i], border ? 0.29f : 0.15f) << i;
        EXPECT_NEAR(std::abs(cloud.normals[i].y), 1.0f, 1e-4f) << i;
    }
    EXPECT_EQ(cloud.colors.size(), colors ? 400u : 0u);
    if (colors) {
        EXPECT_NEAR(cloud.colors[399].r, srgbToLinear(190.0f / 255.0f), 1e-3f);
        EXPECT_NEAR(cloud.colors[0].b, 1.0f, 1e-3f);
    }
}

Model loaded(const fs::path& file, const GltfLoadOptions& options = {}) {
    Expected<Model> model = loadModel(file, options);
    EXPECT_TRUE(model) << model.error().message;
    return model ? std::move(model).value() : Model{};
}

// The plane written by `write` as each variant (with and without normals, with and without
// colours) to STEM + variant + EXTENSION, and loaded back.
template <class Write>
void expectEachVariantLoads(const fs::path& stem, const std::string& extension,
                            const Write& write) {
    for (const bool normals : {false, true}) {
        for (const bool colors : {false, true}) {
            const fs::path file =
                stem.string() + std::to_string(normals) + std::to_string(colors) + extension;
            write(file, normals, colors);
            SCOPED_TRACE(file.string());
            expectPlane(loaded(file), colors);
        }
    }
}

TEST(PointCloud, XyzWithAndWithoutNormalsAndColours) {
    TempDir dir;
    const PointSample sample = planeSample();
    expectEachVariantLoads(dir / "plane", ".xyz",
                           [&](const fs::path& file, bool normals, bool colors) {
                               writeText(file, xyzText(sample, normals, colors));
                           });
}

TEST(PointCloud, XyzSeparatorsCommentsAndColumnRules) {
    TempDir dir;
    const fs::path file = dir / "cloud.xyz";
    // Commas, a comment, a blank line; six columns with fractions are normals.
    writeText(file, "# x,y,z,nx,ny,nz\n0,0,0,0,0,1.0\n\n1,0,0,0,0,1.0\n0,1,0,0,0,1.0\n");
    Model model = loaded(file);
    EXPECT_TRUE(onlyCloud(model).colors.empty());
    EXPECT_FLOAT_EQ(onlyCloud(model).normals[1].z, 1.0f);
    // Six whole numbers are colours, 0-255; fractions in r g b make them 0-1.
    writeText(file, "0 0 0 255 0 0\n1 0 0 255 0 0\n0 1 0 255 0 0\n");
    model = loaded(file);
    ASSERT_EQ(onlyCloud(model).colors.size(), 3u);
    EXPECT_FLOAT_EQ(onlyCloud(model).colors[0].r, 1.0f);
    writeText(file, "0 0 0 0.5 0.0 1.0 0 1 0\n1 0 0 0.5 0 1 0 1 0\n0 1 0 0.5 0 1 0 1 0\n");
    model = loaded(file);
    EXPECT_NEAR(onlyCloud(model).colors[0].r, srgbToLinear(0.5f), 1e-5f);
    EXPECT_FLOAT_EQ(onlyCloud(model).normals[2].y, 1.0f);
}

TEST(PointCloud, PtsWithItsCountLineAndIntensity) {
    TempDir dir;
    const fs::path file = dir / "scan.pts";
    // A count line, then x y z intensity r g b (Leica's layout), in two scans.
    writeText(file, "2\n0 0 0 -1200 255 0 0\n1 0 0 -1200 255 0 0\n1\n0 1 0 300 0 0 255\n");
    Model model = loaded(file);
    const TriangleMesh& cloud = onlyCloud(model);
    ASSERT_EQ(cloud.positions.size(), 3u);
    ASSERT_EQ(cloud.colors.size(), 3u);
    EXPECT_FLOAT_EQ(cloud.colors[2].b, 1.0f);
    EXPECT_FLOAT_EQ(cloud.colors[0].g, 0.0f);
    // Four columns: x y z intensity.
    writeText(file, "3\n0 0 0 5\n1 0 0 5\n0 1 0 5\n");
    EXPECT_TRUE(onlyCloud(loaded(file)).colors.empty());
}

TEST(PointCloud, BadTextLinesNameTheLine) {
    TempDir dir;
    const fs::path file = dir / "bad.xyz";
    writeText(file, "0 0 0\n1 0 0\n1 x 0\n");
    testing::expectErrorMentions(modelLoadError(file), file, {"line 3", "\"x\" is not a number"});
    writeText(file, "0 0 0\n1 0 0\n1 0\n");
    testing::expectErrorMentions(modelLoadError(file), file,
                                 {"line 3", "2 values", "first point has 3"});
    writeText(file, "0 0 0 1 1\n");
    testing::expectErrorMentions(modelLoadError(file), file, {"line 1", "5 values"});
    writeText(file, "# only a comment\n");
    testing::expectErrorMentions(modelLoadError(file), file, {"no point lines"});
    writeText(file, "0 0 0\n0 0 0\n");
    testing::expectErrorMentions(modelLoadError(file), file, {"zero extent"});
}

TEST(PointCloud, PlyWithoutFacesWithAndWithoutNormalsAndColours) {
    TempDir dir;
    const PointSample sample = planeSample();
    expectEachVariantLoads(dir / "plane", ".ply",
                           [&](const fs::path& file, bool normals, bool colors) {
                               writeBytes(file, plyPoints(sample, normals, colors));
                           });
    // ASCII, with float colours.
    const fs::path file = dir / "ascii.ply";
    writeText(file,
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nproperty float red\nproperty float green\nproperty float blue\n"
              "end_header\n0 0 0 1 0 0\n1 0 0 1 0 0\n0 1 0 0 0 1\n");
    const Model model = loaded(file);
    ASSERT_EQ(onlyCloud(model).colors.size(), 3u);
    EXPECT_FLOAT_EQ(onlyCloud(model).colors[0].r, 1.0f);
    EXPECT_FLOAT_EQ(onlyCloud(model).colors[2].b, 1.0f);
    // A header line outside the grammar (as Blender 2.47 wrote) is warned about once.
    writeText(file,
              "ply\nformat ascii 1.0\nCreated by Blender\nelement vertex 3\nproperty float x\n"
              "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
    const Model lenient = loaded(file);
    ASSERT_EQ(lenient.warnings.size(), 1u);
    EXPECT_NE(lenient.warnings[0].find("outside the PLY header grammar"), std::string::npos)
        << lenient.warnings[0];
}

TEST(PointCloud, ObjWithOnlyVertexLines) {
    TempDir dir;
    const PointSample sample = planeSample();
    std::string plain, withColoursAndNormals;
    for (std::size_t i = 0; i < sample.positions.size(); ++i) {
        const glm::dvec3& p = sample.positions[i];
        const std::string xyz =
            std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z);
        plain += "v " + xyz + "\n";
        withColoursAndNormals += "v " + xyz + " " + std::to_string(sample.colors[i][0] / 255.0) +
                                 " 0.50196 1\nvn 0 1 0\n";
    }
    const fs::path file = dir / "points.obj";
    writeText(file, plain);
    expectPlane(loaded(file), false);
    writeText(file, withColoursAndNormals);
    expectPlane(loaded(file), true);
    // Lines without faces are points too.
    writeText(file, "v 0 0 0\nv 1 0 0\nl 1 2\n");
    EXPECT_EQ(onlyCloud(loaded(file)).positions.size(), 2u);
    writeText(file, "v 0 0 0\nv 1 zero 0\n");
    testing::expectErrorMentions(modelLoadError(file), file,
                                 {"line 2", "\"zero\" is not a number"});
}

TEST(PointCloud, LasVersionsAndPointFormatsWithAndWithoutColours) {
    TempDir dir;
    const PointSample sample = planeSample();
    for (const int minor : {2, 3, 4}) {
        for (const int format : {0, 1, 2, 3, 6, 7, 8}) {
            if (format >= 6 && minor < 4) continue;  // formats 6-10 came with LAS 1.4
            const fs::path file =
                dir / ("v1" + std::to_string(minor) + "_f" + std::to_string(format) + ".las");
            LasOptions options;
            options.minor = minor;
            options.format = format;
            options.extraBytes = format == 3 ? 4 : 0;
            writeBytes(file, lasFile(sample, options));
            SCOPED_TRACE(file.string());
            expectPlane(loaded(file), format == 2 || format == 3 || format == 7 || format == 8);
        }
    }
}

TEST(PointCloud, LasAtUtmCoordinatesKeepsItsPrecisionAndIsZUp) {
    TempDir dir;
    // Millimetre spacing 5e5 m from the origin: float alone would keep only 3 cm.
    PointSample sample = planeSample();
    for (glm::dvec3& p : sample.positions) p *= 0.01;
    const glm::dvec3 utm(512345.67, 4123456.78, 100.0);
    LasOptions options;
    options.scale = 0.00001;
    options.offset = utm;
    for (glm::dvec3& p : sample.positions) p += utm;
    const fs::path file = dir / "survey.las";
    writeBytes(file, lasFile(sample, options));
    EXPECT_EQ(naturalUpAxis(file), UpAxis::Z);
    EXPECT_EQ(naturalUpAxis(dir / "scan.xyz"), UpAxis::Y);
    GltfLoadOptions recentred;
    recentred.recentre = true;
    const Model model = loaded(file, recentred);
    const TriangleMesh& cloud = onlyCloud(model);
    EXPECT_GT(glm::length(model.origin), 4e6);
    // Each point is back on its millimetre grid (the cloud is in spatial order, not the file's).
    for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
        const glm::dvec3 mm = (glm::dvec3(cloud.positions[i]) + model.origin - utm) / 0.001;
        EXPECT_NEAR(mm.x, std::round(mm.x), 0.02) << i;
        EXPECT_NEAR(mm.z, std::round(mm.z), 0.02) << i;
        EXPECT_NEAR(mm.y, 0.0, 0.02) << i;
    }
    // The grid's spacing survives: radii near 1 mm, not 3 cm.
    EXPECT_LT(cloud.pointRadii[210], 0.003f);
    EXPECT_GT(cloud.pointRadii[210], 0.0009f);
}

TEST(PointCloud, LazIsRefusedWithHowToDecompressIt) {
    TempDir dir;
    LasOptions options;
    options.format = 3;
    std::string bytes = lasFile(planeSample(), options);
    bytes[104] = char(3 | 0x80);  // LASzip's compressed-records bit
    const fs::path file = dir / "survey.laz";
    writeBytes(file, bytes);
    testing::expectErrorMentions(modelLoadError(file), file,
                                 {"compressed LAS file (LAZ)", "laszip -i in.laz -o out.las",
                                  "pdal translate in.laz out.las"});
}

TEST(PointCloud, BrokenLasNamesTheRecordOrTheField) {
    TempDir dir;
    LasOptions options;
    options.format = 1;
    const std::string bytes = lasFile(planeSample(), options);
    const fs::path file = dir / "broken.las";
    // Cut in the middle of record 250.
    writeBytes(file, bytes.substr(0, 227 + 28 * 250 + 10));
    testing::expectErrorMentions(modelLoadError(file), file,
                                 {"LAS point record 250 of 400 is missing"});
    writeBytes(file, bytes.substr(0, 100));
    testing::expectErrorMentions(modelLoadError(file), file, {"not a valid LAS file", "100 bytes"});
    std::string wrong = bytes;
    wrong[104] = 4;  // waveform records
    writeBytes(file, wrong);
    testing::expectErrorMentions(modelLoadError(file), file, {"LAS point format 4", "0-3 and 6-8"});
    wrong = bytes;
    wrong[105] = 20;  // records shorter than format 1's
    writeBytes(file, wrong);
    testing::expectErrorMentions(modelLoadError(file), file, {"records of 20 bytes", "needs 28"});
    wrong = bytes;
    wrong[25] = 9;
    writeBytes(file, wrong);
    testing::expectErrorMentions(modelLoadError(file), file, {"LAS version 1.9"});
    wrong = bytes;
    std::memset(&wrong[131], 0, 8);  // x scale 0
    writeBytes(file, wrong);
    testing::expectErrorMentions(modelLoadError(file), file, {"x scale or offset"});
}

TEST(PointCloud, TheMaxPointsLimitHoldsForEveryFormat) {
    TempDir dir;
    const PointSample sample = planeSample();
    GltfLoadOptions options;
    options.maxPoints = 399;
    writeText(dir / "plane.xyz", xyzText(sample, false, false));
    writeBytes(dir / "plane.ply", plyPoints(sample, false, false));
    writeBytes(dir / "plane.las", lasFile(sample, LasOptions{}));
    std::string obj;
    for (const glm::dvec3& p : sample.positions)
        obj += "v " + std::to_string(p.x) + " 0 " + std::to_string(p.z) + "\n";
    writeText(dir / "plane.obj", obj);
    for (const char* name : {"plane.xyz", "plane.ply", "plane.las", "plane.obj"}) {
        testing::expectErrorMentions(modelLoadError(dir / name, options), dir / name,
                                     {"than the limit maxPoints (399)"});
    }
    options.maxPoints = 400;
    for (const char* name : {"plane.xyz", "plane.ply", "plane.las", "plane.obj"}) {
        EXPECT_EQ(loaded(dir / name, options).pointCount(), 400u) << name;
    }
}

// Every byte of a LAS file and an XYZ file of three points changed one at a time to values at
// the edges: each load either fails as bad input or gives a whole cloud (what
// fuzz_las and fuzz_xyz check at random, here on every header field).
TEST(PointCloud, CorruptedFilesLoadWholeOrFailAsBadInput) {
    TempDir dir;
    PointSample sample = planeSample();
    sample.positions.resize(3);
    sample.colors.resize(3);
    sample.normals.resize(3);
    LasOptions options;
    options.minor = 4;
    options.format = 7;
    const std::string las = lasFile(sample, options);
    const std::string xyz = xyzText(sample, true, true);
    const fs::path lasPath = dir / "mutated.las", xyzPath = dir / "mutated.xyz";
    std::size_t loads = 0, failures = 0;
    for (std::size_t at = 0; at < las.size() + xyz.size(); ++at) {
        for (const unsigned char value : {0x00, 0x7f, 0xff}) {
            const bool inLas = at < las.size();
            std::string bytes = inLas ? las : xyz;
            bytes[inLas ? at : at - las.size()] = char(value);
            const fs::path& file = inLas ? lasPath : xyzPath;
            writeBytes(file, bytes);
            const Expected<Model> model = loadModel(file);
            if (!model) {
                EXPECT_EQ(model.error().kind, Error::Kind::BadInput) << model.error().message;
                EXPECT_EQ(model.error().message.rfind(file.string() + ": ", 0), 0u);
                ++failures;
                continue;
            }
            ++loads;
            for (const TriangleMesh& cloud : model->meshes) {
                ASSERT_EQ(cloud.pointRadii.size(), cloud.positions.size());
                ASSERT_EQ(cloud.normals.size(), cloud.positions.size());
                for (const float radius : cloud.pointRadii) ASSERT_GT(radius, 0.0f);
            }
        }
    }
    EXPECT_GT(loads, 0u);
    EXPECT_GT(failures, 0u);
}

TEST(PointCloudDiscs, EstimatedNormalsFaceAwayFromTheInsideOfASphere) {
    TriangleMesh mesh;
    // A Fibonacci sphere of radius 2 around (1, 2, 3).
    const glm::vec3 centre(1.0f, 2.0f, 3.0f);
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y);
        const double phi = 2.399963229728653 * i;
        mesh.positions.push_back(centre +
                                 2.0f * glm::vec3(r * std::cos(phi), y, r * std::sin(phi)));
    }
    points::estimateDiscs(mesh);
    ASSERT_EQ(mesh.normals.size(), std::size_t(n));
    // The points are about sqrt(4 pi 4 / 2000) = 0.16 apart.
    for (int i = 0; i < n; ++i) {
        const glm::vec3 outward = glm::normalize(mesh.positions[std::size_t(i)] - centre);
        EXPECT_GT(glm::dot(mesh.normals[std::size_t(i)], outward), 0.99f) << i;
        EXPECT_GT(mesh.pointRadii[std::size_t(i)], 0.15f) << i;
        EXPECT_LT(mesh.pointRadii[std::size_t(i)], 0.4f) << i;
    }
}

TEST(PointCloudDiscs, AFlatCloudFacesUpAndAnOutlierGetsATypicalDisc) {
    TriangleMesh mesh;
    for (int i = 0; i < 30; ++i) {
        for (int j = 0; j < 30; ++j) mesh.positions.emplace_back(0.1f * i, 0.0f, 0.1f * j);
    }
    mesh.positions.emplace_back(100.0f, 0.0f, 0.0f);  // a stray return
    mesh.positions.emplace_back(0.0f, 0.0f, 0.0f);    // a repeat of the first point
    points::estimateDiscs(mesh);
    for (std::size_t i = 0; i < 900; ++i) EXPECT_GT(mesh.normals[i].y, 0.999f) << i;
    EXPECT_LE(mesh.pointRadii[900], 4.0f * 0.15f);
    EXPECT_GT(mesh.pointRadii[901], 0.09f);
}

}  // namespace
}  // namespace flypath
