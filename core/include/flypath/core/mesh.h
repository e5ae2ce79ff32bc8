#pragma once
// The renderer's view of a loaded model: flattened world-space triangle meshes with their
// materials. Built by the glTF loader (or by code, in tests and the scene generators).
#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace flypath {

struct Bounds {
    glm::vec3 min{1e30f};
    glm::vec3 max{-1e30f};

    bool empty() const { return min.x > max.x; }
    void extend(const glm::vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void extend(const Bounds& b) {
        if (!b.empty()) {
            extend(b.min);
            extend(b.max);
        }
    }
    glm::vec3 centre() const { return 0.5f * (min + max); }
    glm::vec3 size() const { return max - min; }
    float radius() const { return 0.5f * glm::length(max - min); }
};

// An RGBA image, 8 bits a channel as image files store them (colour sRGB-encoded, alpha linear:
// flypath/core/texel.h), sampled in linear colour, bilinearly with repeat wrapping.
struct Texture {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4, row 0 at the top (v = 0)

    // Texel `index` (row-major) in linear colour.
    glm::vec4 texel(std::size_t index) const;
    glm::vec4 sample(glm::vec2 uv) const;
};

// How a material's alpha (base colour factor times texture alpha) covers what lies behind it:
// not at all, cut out below a threshold, or as a share of the rays that reach it.
enum class AlphaMode : std::uint8_t { Opaque, Mask, Blend };

struct Material {
    glm::vec4 baseColorFactor{1.0f};  // linear
    int baseColorTexture = -1;        // index into Model::textures, -1 for none
    // glTF's metallic-roughness, its defaults too: roughness 1 is a surface without a highlight.
    float metallicFactor = 1.0f;
    float roughnessFactor = 1.0f;
    glm::vec3 emissiveFactor{0.0f};  // linear, added to the lit colour
    int emissiveTexture = -1;        // index into Model::textures; read with TEXCOORD_0
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;  // AlphaMode::Mask: alpha below this is cut out
    // The base colour is shown as it is, without light or shadow (KHR_materials_unlit: a scan
    // whose texture already holds the light it was captured under).
    bool unlit = false;
};

struct TriangleMesh {
    std::vector<glm::vec3> positions;  // world space (node transforms applied)
    std::vector<glm::vec3> normals;    // world space, unit; same size as positions
    std::vector<glm::vec2> uvs;        // TEXCOORD_0, empty when absent
    std::vector<glm::vec4> colors;     // COLOR_0 (linear RGBA), empty when absent
    std::vector<glm::uvec3> triangles;
    // A point cloud instead of triangles (docs/own_model.md "Point clouds"): each vertex is a
    // disc of this radius, facing its normal. Empty for a triangle mesh; a cloud has no
    // triangles and as many radii as positions.
    std::vector<float> pointRadii;
    int material = -1;  // index into Model::materials, -1 for the default material
    int subject = 0;    // which of the scene's subjects (0-based) the mesh belongs to

    bool isPointCloud() const { return !pointRadii.empty(); }
};

// A named glTF node's origin in world space (placement applied): where a point of interest
// that names the node sits.
struct NamedNode {
    std::string name;
    glm::vec3 origin{0.0f};
};

struct Model {
    std::vector<TriangleMesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<std::string> warnings;  // non-fatal problems (material mistakes), for stderr
    std::vector<NamedNode> nodes;       // glTF nodes with a name, in traversal order
    // What was taken off every position in double before it became float: a position plus
    // `origin` is where the loader's placement put it. Zero unless the model was re-centred.
    glm::dvec3 origin{0.0};

    Bounds bounds() const;
    std::size_t triangleCount() const;
    std::size_t pointCount() const;
};

}  // namespace flypath
