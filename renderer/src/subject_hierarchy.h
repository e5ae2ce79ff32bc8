#pragma once
// The subject's screen footprint at a cost that does not grow with the model: the subject's
// triangles binned by centroid into a grid of at most kGridCells cells a side, each cell's box
// the union of its triangles' bounds, and a binary tree of those boxes built once with the
// scene. A view walks the tree and marks the packets under the projected boxes
// (RenderOptions::subjectOnly, docs/architecture.md "Subject-only evaluations").
#include <cstdint>
#include <functional>
#include <vector>

#include "flypath/core/camera.h"
#include "flypath/core/mesh.h"

namespace flypath {

// Which packets (blocks of packetWidth x packetHeight pixels) of an image may show the subject.
struct PacketMask {
    int columns = 0;
    int packetWidth = 1;
    int packetHeight = 1;
    std::vector<std::uint8_t> marks;  // row-major, columns per row; 1 = trace
    bool traced(int x, int y) const {
        return marks[std::size_t(y / packetHeight) * columns + x / packetWidth] != 0;
    }
};

class SubjectHierarchy {
public:
    // Cells along the subject's longest side; the other sides in proportion.
    static constexpr int kGridCells = 64;

    SubjectHierarchy() = default;
    // Keeps a triangle (its three corners) or leaves it out of the boxes.
    using TriangleFilter =
        std::function<bool(const glm::vec3&, const glm::vec3&, const glm::vec3&)>;

    // Deterministic: the same tree for any thread count (TBB). With a filter, only the
    // triangles it keeps are boxed (thread-safe filters only).
    explicit SubjectHierarchy(const std::vector<TriangleMesh>& meshes,
                              const TriangleFilter& keep = {});

    // Marks every packet whose pixels' primary rays can hit the subject: those under the
    // screen rectangle (a pixel wider) of a box, clipped to the part in front of the camera.
    // Returns false (trace everything) when the camera is inside or next to a leaf box, where
    // the projection is unbounded.
    bool markPackets(const CameraPose& pose, int width, int height, PacketMask& mask) const;

    // The bounding rectangle of the projections of the leaf boxes (clipped to the front of the
    // camera plane) in a width x height image, not clipped to it: the subject's screen extent,
    // for the framing term. Empty when the whole subject is behind the camera, unbounded when a
    // leaf box reaches within a hair of the camera plane.
    ScreenRect screenRect(const CameraPose& pose, int width, int height) const;
    // The same for the part of the subject between the frame's left and right edges (and in
    // front of the near plane): where a subject longer than the frame meets its top and bottom
    // (the framing term on a footprint track, docs/camera_track.md). Never unbounded.
    ScreenRect screenRectBetweenSides(const CameraPose& pose, int width, int height) const;

    std::size_t nodeCount() const { return nodes_.size(); }
    std::size_t leafCount() const;
    bool empty() const { return nodes_.empty(); }

private:
    struct Node {
        float min[3];
        float max[3];
        // The right child (the left one follows the node), or 0 for a leaf.
        std::uint32_t right = 0;
    };
    std::vector<Node> nodes_;  // depth-first
    struct NodeView;           // a node as one view sees it
    template <class Visitor>
    bool walk(const CameraPose& pose, int width, int height, Visitor&& visit) const;
    float nearDistance_ = 0.0f;
};

}  // namespace flypath
