#pragma once
// A TriangleMesh as an Embree triangle geometry of its own buffers (copies), for tests that
// build a scene by hand. The caller commits, attaches and releases it.
#include <embree3/rtcore.h>

#include "flypath/core/mesh.h"

namespace flypath::testing {

inline RTCGeometry newTriangleGeometry(RTCDevice device, const TriangleMesh& mesh) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.positions[i][k];
    }
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
    }
    return g;
}

}  // namespace flypath::testing
