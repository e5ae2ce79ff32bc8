#pragma once
// Point clouds (docs/own_model.md "Point clouds"): the readers of the formats that hold only
// points (PLY without faces, OBJ with only v lines, XYZ/PTS text, LAS), and what turns their
// points into a TriangleMesh of discs: placed in double, re-centred before float, with a disc
// radius from the local point spacing and normals estimated where the file has none. Private to
// the assets module; model_loader.h is the public entry.
#include <cstdint>
#include <filesystem>
#include <glm/glm.hpp>
#include <string>
#include <vector>

#include "flypath/assets/model_loader.h"

namespace flypath::points {

// Points as a file holds them, before placement.
struct Cloud {
    std::vector<glm::dvec3> positions;
    std::vector<glm::vec3> normals;  // empty when the file has none
    std::vector<glm::vec4> colors;   // linear RGBA; empty when the file has none
    std::vector<std::string> warnings;
};

enum class TextLayout { Xyz, Pts };

// "x y z [intensity] [r g b] [nx ny nz]" lines, their meaning told by how many values the first
// point has (docs/own_model.md "Point clouds"). Errors name the line.
Expected<Cloud> readText(const std::vector<unsigned char>& bytes, TextLayout layout,
                         const std::string& fileLabel, const GltfLoadOptions& options);
// The "v x y z [r g b]" lines of an OBJ without faces, with its "vn" lines as normals when there
// is one for every v.
Expected<Cloud> readObjVertices(const std::vector<unsigned char>& bytes,
                                const std::string& fileLabel, const GltfLoadOptions& options);
// LAS 1.0-1.4, point formats 0-3 and 6-8, uncompressed; LAZ is refused with how to decompress
// it. Errors name the record.
Expected<Cloud> readLas(const std::vector<unsigned char>& bytes, const std::string& fileLabel,
                        const GltfLoadOptions& options);
// Whether the bytes are a LAS file's (its "LASF" signature), compressed or not.
bool isLas(const unsigned char* data, std::size_t size);

// The model of one cloud: its points placed by `worldFromFile` in double, re-centred when the
// options say so (Model::origin), put in a spatial (Morton) order, then given radii and (where
// missing) normals.
Expected<Model> toModel(Cloud&& cloud, const glm::dmat4& worldFromFile,
                        const std::string& fileLabel, const GltfLoadOptions& options);

// The disc radius of each point, from the distances to its nearest neighbours, and unit
// normals where `mesh.normals` is empty (the plane through its neighbours, facing away from
// the cloud's inside). Deterministic on any number of threads.
void estimateDiscs(TriangleMesh& mesh);

// The point-cloud file at `file` (XYZ, PTS or LAS) read whole and made a model.
Expected<Model> loadPointFile(const std::filesystem::path& file, ModelFormat format,
                              const GltfLoadOptions& options, const glm::mat4& placement);

}  // namespace flypath::points
