#pragma once
// A generated closed model for the large-model benchmarks and tests: a bumpy torus of
// 300 x 200 quads (120,000 triangles), midpoint-subdivided `subdivisions` times (each time
// 4x the triangles, the same surface: 1.92M at 2, 7.68M at 3). Nothing is committed; the
// benchmarks write it as .glb into a temporary folder so it loads through the real loader.
#include <filesystem>
#include <string>

#include "flypath/core/mesh.h"

namespace flypath {

Model closedModel(int subdivisions, int quadsU = 300, int quadsV = 200);

// Writes the model's meshes as one binary glTF (POSITION, NORMAL, 32-bit indices); false with
// the reason in `error` when the file cannot be written.
bool writeGlb(const Model& model, const std::filesystem::path& file, std::string& error);
// The same as binary little-endian PLY (float x y z nx ny nz; faces as uchar-counted int lists)
// and as OBJ text (v, vn, f a//a b//b c//c), for the format comparison of BM_LoadModel.
bool writePly(const Model& model, const std::filesystem::path& file, std::string& error);
bool writeObj(const Model& model, const std::filesystem::path& file, std::string& error);

}  // namespace flypath
