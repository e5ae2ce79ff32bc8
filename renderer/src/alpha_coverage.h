#pragma once
// Cut-out (alphaMode MASK) and partly covering (BLEND, MTL `d`) materials on Embree: filter
// functions that let a ray through where the material's alpha does not cover its hit, so that
// primary, shadow and evaluation rays all see the same holes (docs/rendering.md "Materials").
#include <embree3/rtcore.h>

#include <optional>

#include "flypath/core/mesh.h"

namespace flypath {

struct AlphaCoverage {
    const TriangleMesh* mesh = nullptr;
    float factor = 1.0f;               // the base colour factor's alpha
    const Texture* texture = nullptr;  // the base colour texture, whose alpha multiplies it
    AlphaMode mode = AlphaMode::Opaque;
    float cutoff = 0.5f;

    // The coverage of `mesh` under its material in `model`; nothing where every ray stops.
    static std::optional<AlphaCoverage> of(const Model& model, const TriangleMesh& mesh);
    // The alpha at barycentric (u, v) of triangle `prim`.
    float alpha(unsigned prim, float u, float v) const;
    // Whether the ray from `origin` along `direction` stops at the hit: MASK where alpha reaches
    // the cut-off; BLEND for a share alpha of rays, chosen by a hash of the ray and triangle,
    // so that a pixel's samples average to the coverage and every run agrees.
    bool stops(unsigned prim, float u, float v, const float origin[3],
               const float direction[3]) const;
};

// Installs the intersection and occlusion filters of `coverage` (which must outlive the
// geometry) on `g`, before it is committed.
void setAlphaFilter(RTCGeometry g, const AlphaCoverage& coverage);

}  // namespace flypath
