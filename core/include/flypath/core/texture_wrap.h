#pragma once
// Repeat wrapping of texture coordinates, shared by the bilinear lookup (Texture::sample) and
// the renderer's mip-mapped one, so both repeat a texture the same way.
#include <cmath>

namespace flypath {

// Wraps a texture coordinate into [0, 1) in double precision, so huge or negative
// coordinates repeat exactly and never overflow the integer texel index.
inline double wrapUnit(float coordinate) {
    if (!std::isfinite(coordinate)) return 0.0;
    const double c = coordinate;
    const double wrapped = c - std::floor(c);
    return wrapped < 1.0 ? wrapped : 0.0;
}

// A texel index wrapped into [0, size).
inline int wrapIndex(long long index, int size) {
    const long long wrapped = index % size;
    return static_cast<int>(wrapped < 0 ? wrapped + size : wrapped);
}

}  // namespace flypath
