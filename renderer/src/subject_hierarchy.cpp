#include "subject_hierarchy.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <utility>

namespace flypath {

namespace {

// A node whose rectangle covers at most this many packets is marked whole: walking further
// down would save at most this many packets of rays.
constexpr long kStopPackets = 6;

struct Box {
    glm::vec3 min{FLT_MAX};
    glm::vec3 max{-FLT_MAX};
    bool empty() const { return min.x > max.x; }
    void extend(const Box& b) {
        min = glm::min(min, b.min);
        max = glm::max(max, b.max);
    }
};

// One grid cell with triangles: its integer position (to split on) and the union of the
// bounds of the triangles whose centroid falls in it.
struct Cell {
    std::array<int, 3> at{};
    std::uint32_t index = 0;
    Box box;
};

}  // namespace

namespace {

// The exact bounds of the triangles' vertices, in parallel (min and max do not depend on the
// order).
Box triangleBounds(const std::vector<TriangleMesh>& meshes) {
    tbb::enumerable_thread_specific<Box> partial;
    for (const TriangleMesh& mesh : meshes) {
        if (mesh.isPointCloud()) {
            Box& box = partial.local();
            for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
                box.min = glm::min(box.min, mesh.positions[i] - mesh.pointRadii[i]);
                box.max = glm::max(box.max, mesh.positions[i] + mesh.pointRadii[i]);
            }
            continue;
        }
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), 1 << 14),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              Box& box = partial.local();
                              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                                  const glm::uvec3 t = mesh.triangles[i];
                                  for (unsigned v : {t.x, t.y, t.z}) {
                                      box.min = glm::min(box.min, mesh.positions[v]);
                                      box.max = glm::max(box.max, mesh.positions[v]);
                                  }
                              }
                          });
    }
    Box bounds;
    for (const Box& box : partial) bounds.extend(box);
    return bounds;
}

// A grid of cubic cells over `bounds`, kGridCells along its longest side.
struct Grid {
    Box bounds;
    float cellSize = 1.0f;
    std::array<int, 3> dims{};
    std::size_t cellCount = 0;

    Grid(const Box& box, int cellsAlongLongest) : bounds(box) {
        const glm::vec3 extent = bounds.max - bounds.min;
        const float longest = std::max({extent.x, extent.y, extent.z});
        cellSize = longest > 0.0f ? longest / float(cellsAlongLongest) : 1.0f;
        for (int a = 0; a < 3; ++a) {
            dims[a] = std::clamp(int(std::ceil(extent[a] / cellSize)), 1, cellsAlongLongest);
        }
        cellCount = std::size_t(dims[0]) * dims[1] * dims[2];
    }
    std::size_t cellOf(const glm::vec3& p) const {
        std::size_t cell = 0;
        for (int axis = 2; axis >= 0; --axis) {
            const int at =
                std::clamp(int((p[axis] - bounds.min[axis]) / cellSize), 0, dims[axis] - 1);
            cell = cell * std::size_t(dims[axis]) + std::size_t(at);
        }
        return cell;
    }
};

// A point cloud's discs, each as the cube around its sphere (a filter sees its centre three
// times), binned by centre.
void binDiscs(const TriangleMesh& mesh, const SubjectHierarchy::TriangleFilter& keep,
              const Grid& grid, tbb::enumerable_thread_specific<std::vector<Box>>& grids) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.positions.size(), 1 << 14),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          std::vector<Box>& cells = grids.local();
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              const glm::vec3 p = mesh.positions[i];
                              if (keep && !keep(p, p, p)) continue;
                              const float radius = mesh.pointRadii[i];
                              Box& box = cells[grid.cellOf(p)];
                              box.min = glm::min(box.min, p - radius);
                              box.max = glm::max(box.max, p + radius);
                          }
                      });
}

// The union of the bounds of the kept triangles whose centroid falls in each cell. Each thread
// bins into a grid of its own; merging by min and max gives the same boxes whatever the thread
// count and schedule.
std::vector<Box> binTriangles(const std::vector<TriangleMesh>& meshes,
                              const SubjectHierarchy::TriangleFilter& keep, const Grid& grid) {
    tbb::enumerable_thread_specific<std::vector<Box>> grids(
        [&] { return std::vector<Box>(grid.cellCount); });
    for (const TriangleMesh& mesh : meshes) {
        if (mesh.isPointCloud()) {
            binDiscs(mesh, keep, grid, grids);
            continue;
        }
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), 1 << 14),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              std::vector<Box>& cells = grids.local();
                              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                                  const glm::uvec3 t = mesh.triangles[i];
                                  const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y],
                                                  c = mesh.positions[t.z];
                                  if (keep && !keep(a, b, c)) continue;
                                  Box& box = cells[grid.cellOf((a + b + c) * (1.0f / 3.0f))];
                                  box.min = glm::min(box.min, glm::min(a, glm::min(b, c)));
                                  box.max = glm::max(box.max, glm::max(a, glm::max(b, c)));
                              }
                          });
    }
    std::vector<Box> merged(grid.cellCount);
    for (const std::vector<Box>& cells : grids) {
        for (std::size_t i = 0; i < grid.cellCount; ++i) merged[i].extend(cells[i]);
    }
    return merged;
}

// The cells with triangles, their boxes a little wider than the triangles: single-precision
// rays hit within rounding of them.
std::vector<Cell> occupiedCells(const std::vector<Box>& merged, const Grid& grid) {
    std::vector<Cell> cells;
    const std::array<int, 3>& dims = grid.dims;
    for (std::size_t i = 0; i < merged.size(); ++i) {
        if (merged[i].empty()) continue;
        Cell cell;
        cell.index = std::uint32_t(i);
        cell.at = {int(i % dims[0]), int(i / dims[0] % dims[1]), int(i / dims[0] / dims[1])};
        const glm::vec3 scale = glm::max(glm::abs(merged[i].min), glm::abs(merged[i].max)) +
                                (merged[i].max - merged[i].min);
        const glm::vec3 pad = scale * (8.0f * FLT_EPSILON);
        cell.box = {merged[i].min - pad, merged[i].max + pad};
        cells.push_back(cell);
    }
    return cells;
}

// Median splits on the cells' grid positions, along the widest axis: the tree depends only on
// the set of cells, so it is the same on any machine. Nodes are stored depth-first.
template <class Node>
struct TreeBuilder {
    std::vector<Node>& nodes;
    Box build(Cell* begin, Cell* end) {
        const std::size_t self = nodes.size();
        nodes.emplace_back();
        Box box;
        if (end - begin == 1) {
            box = begin->box;
        } else {
            std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{-1, -1, -1};
            for (const Cell* c = begin; c != end; ++c) {
                for (int a = 0; a < 3; ++a) {
                    lo[a] = std::min(lo[a], c->at[a]);
                    hi[a] = std::max(hi[a], c->at[a]);
                }
            }
            int axis = 0;
            for (int a = 1; a < 3; ++a) {
                if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
            }
            Cell* middle = begin + (end - begin) / 2;
            std::nth_element(begin, middle, end, [axis](const Cell& x, const Cell& y) {
                return x.at[axis] != y.at[axis] ? x.at[axis] < y.at[axis] : x.index < y.index;
            });
            box = build(begin, middle);
            nodes[self].right = std::uint32_t(nodes.size());
            box.extend(build(middle, end));
        }
        for (int a = 0; a < 3; ++a) {
            nodes[self].min[a] = box.min[a];
            nodes[self].max[a] = box.max[a];
        }
        return box;
    }
};

}  // namespace

SubjectHierarchy::SubjectHierarchy(const std::vector<TriangleMesh>& meshes,
                                   const TriangleFilter& keep) {
    const Box bounds = triangleBounds(meshes);
    if (bounds.empty()) return;
    const Grid grid(bounds, kGridCells);
    std::vector<Cell> cells = occupiedCells(binTriangles(meshes, keep, grid), grid);
    // No triangle kept (all filtered out or of zero area): an empty hierarchy, not a tree.
    if (cells.empty()) return;
    nodes_.reserve(2 * cells.size());
    TreeBuilder<Node>{nodes_}.build(cells.data(), cells.data() + cells.size());
    nearDistance_ = std::max(1e-3f * 0.5f * glm::length(bounds.max - bounds.min), 1e-6f);
}

std::size_t SubjectHierarchy::leafCount() const {
    return std::size_t(
        std::count_if(nodes_.begin(), nodes_.end(), [](const Node& n) { return n.right == 0; }));
}

namespace {

// A view of the hierarchy: eye space, and eye space to pixel coordinates (x right, y down) as
// the primary rays are generated.
struct ViewProjection {
    glm::dmat3 eye;
    glm::dvec3 origin;
    double tanHalf, aspect;
    double fx, fy, cx, cy;
    double nearZ;  // boxes are clipped to z <= -nearZ before they are projected
    // Points of the view frustum nearer than nearZ to the camera plane lie in this ball.
    double nearBall;

    ViewProjection(const CameraPose& pose, int width, int height, double near)
        : eye(eyeFromWorld(pose)),
          origin(pose.position),
          tanHalf(std::tan(glm::radians(pose.fovDeg) * 0.5)),
          aspect(double(width) / double(height)),
          fx(0.5 * width / (tanHalf * aspect)),
          fy(0.5 * height / tanHalf),
          cx(0.5 * width),
          cy(0.5 * height),
          nearZ(near),
          nearBall(1.01 * nearZ * std::sqrt(1.0 + tanHalf * tanHalf * (1.0 + aspect * aspect))) {}
};

// The bounding rectangle of projected points, in pixels.
struct PixelRect {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    void add(const ViewProjection& view, const glm::dvec3& e) {
        const double inv = -1.0 / e.z;
        const double x = view.cx + view.fx * e.x * inv, y = view.cy - view.fy * e.y * inv;
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
    }
};

// The planes of the frame's left and right edges and the near plane in eye space, as
// (normal, offset): a point p is between them when dot(normal, p) + offset >= 0 for all three.
std::array<glm::dvec4, 3> sidePlanes(const ViewProjection& view) {
    const double t = view.tanHalf * view.aspect;
    return {glm::dvec4(1.0, 0.0, -t, 0.0), glm::dvec4(-1.0, 0.0, -t, 0.0),
            glm::dvec4(0.0, 0.0, -1.0, -view.nearZ)};
}

double planeSide(const glm::dvec4& plane, const glm::dvec3& p) {
    return plane.x * p.x + plane.y * p.y + plane.z * p.z + plane.w;
}

// Adds to `rect` the projection of the part of the box (its eye-space corners, corner k taking
// the high end on the axes of its bits) between the planes: each face clipped in turn.
void addClippedBox(const std::array<glm::dvec3, 8>& corner, const std::array<glm::dvec4, 3>& planes,
                   const ViewProjection& view, PixelRect& rect) {
    for (int axis = 0; axis < 3; ++axis) {
        const int b = axis == 0 ? 2 : 1, c = axis == 2 ? 2 : 4;
        for (int high = 0; high < 2; ++high) {
            const int base = high ? (1 << axis) : 0;
            // A quad clipped by three planes has at most 4 + 3 corners.
            std::array<glm::dvec3, 8> polygon{corner[base], corner[base | b], corner[base | b | c],
                                              corner[base | c]};
            std::size_t count = 4;
            for (const glm::dvec4& plane : planes) {
                std::array<glm::dvec3, 8> kept;
                std::size_t keptCount = 0;
                for (std::size_t i = 0; i < count; ++i) {
                    const glm::dvec3 &p = polygon[i], &q = polygon[(i + 1) % count];
                    const double sp = planeSide(plane, p), sq = planeSide(plane, q);
                    if (sp >= 0.0) kept[keptCount++] = p;
                    if ((sp >= 0.0) != (sq >= 0.0))
                        kept[keptCount++] = p + sp / (sp - sq) * (q - p);
                }
                polygon = kept;
                count = keptCount;
                if (count == 0) break;
            }
            for (std::size_t i = 0; i < count; ++i) {
                glm::dvec3 p = polygon[i];
                p.z = std::min(p.z, -view.nearZ);  // rounding at the near plane
                rect.add(view, p);
            }
        }
    }
}

// What a visitor of SubjectHierarchy::walk tells it to do with the node it was shown.
enum class Step { skip, descend, stop };

}  // namespace

// One node as a view sees it.
struct SubjectHierarchy::NodeView {
    glm::dvec3 lo, hi;                 // the box, world space
    std::array<glm::dvec3, 8> corner;  // eye space; corner k takes hi on the axes of its bits
    bool leaf = false;
    bool canDescend = false;  // an inner node, with room for its children on the stack
    bool allFront = true;     // every corner at z <= -nearZ
    bool anyFront = false;    // some corner at z <= -nearZ
    bool allBehind = true;    // every corner at z >= 0 (behind the camera plane)

    NodeView(const Node& node, const ViewProjection& view)
        : lo(node.min[0], node.min[1], node.min[2]),
          hi(node.max[0], node.max[1], node.max[2]),
          leaf(node.right == 0) {
        const glm::dvec3 base = view.eye * (lo - view.origin);
        const glm::dvec3 step[3] = {view.eye[0] * (hi.x - lo.x), view.eye[1] * (hi.y - lo.y),
                                    view.eye[2] * (hi.z - lo.z)};
        for (int k = 0; k < 8; ++k) {
            corner[k] = base + ((k & 1) ? step[0] : glm::dvec3(0.0)) +
                        ((k & 2) ? step[1] : glm::dvec3(0.0)) +
                        ((k & 4) ? step[2] : glm::dvec3(0.0));
            const bool front = corner[k].z <= -view.nearZ;
            allFront = allFront && front;
            anyFront = anyFront || front;
            allBehind = allBehind && corner[k].z >= 0.0;
        }
    }

    // The projection of the whole box (allFront).
    PixelRect project(const ViewProjection& view) const {
        PixelRect rect;
        for (const glm::dvec3& e : corner) rect.add(view, e);
        return rect;
    }
    // The projection of the box clipped to z <= -nearZ: its corners there, and where its edges
    // cross the plane.
    PixelRect projectClipped(const ViewProjection& view) const {
        PixelRect rect;
        const double nearZ = view.nearZ;
        for (int k = 0; k < 8; ++k) {
            if (corner[k].z <= -nearZ) rect.add(view, corner[k]);
            for (int bit = 1; bit < 8; bit <<= 1) {
                if (k & bit) continue;
                const glm::dvec3 &a = corner[k], &b = corner[k | bit];
                if ((a.z <= -nearZ) == (b.z <= -nearZ)) continue;
                const double s = (-nearZ - a.z) / (b.z - a.z);
                glm::dvec3 p = a + s * (b - a);
                p.z = -nearZ;
                rect.add(view, p);
            }
        }
        return rect;
    }
};

// Depth first from the root, left child first, `visit(const NodeView&, const ViewProjection&)`
// saying what to do with each node shown; false when a visitor stopped the walk. Inlined into
// markPackets and screenRect, so that the visitor's captured state stays in registers.
template <class Visitor>
[[gnu::always_inline]] inline bool SubjectHierarchy::walk(const CameraPose& pose, int width,
                                                          int height, Visitor&& visit) const {
    const ViewProjection view(pose, width, height, nearDistance_);
    std::array<std::uint32_t, 128> stack{};
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const std::uint32_t index = stack[--top];
        const Node& node = nodes_[index];
        NodeView seen(node, view);
        seen.canDescend = !seen.leaf && top + 2 <= int(stack.size());
        switch (visit(std::as_const(seen), view)) {
            case Step::skip:
                break;
            case Step::stop:
                return false;
            case Step::descend:
                stack[top++] = node.right;
                stack[top++] = index + 1;
                break;
        }
    }
    return true;
}

bool SubjectHierarchy::markPackets(const CameraPose& pose, int width, int height,
                                   PacketMask& mask) const {
    const int columns = (width + mask.packetWidth - 1) / mask.packetWidth;
    const int rows = (height + mask.packetHeight - 1) / mask.packetHeight;
    mask.columns = columns;
    mask.marks.assign(std::size_t(columns) * rows, 0);
    if (nodes_.empty()) return true;

    return walk(pose, width, height, [&](const NodeView& node, const ViewProjection& view) {
        // Primary rays leave the camera forward (eye z < 0).
        if (node.allBehind) return Step::skip;
        PixelRect r;
        if (node.allFront) {
            r = node.project(view);
        } else {
            // Part of the box is nearer than the near plane (or behind the camera), which rays
            // reach only inside nearBall of the camera: a leaf there makes the view trace all.
            const glm::dvec3 nearest = glm::clamp(view.origin, node.lo, node.hi);
            if (glm::length(nearest - view.origin) <= view.nearBall) {
                return node.canDescend ? Step::descend : Step::stop;
            }
            if (!node.anyFront) return Step::skip;  // nothing in front of the plane
            r = node.projectClipped(view);
        }
        // One pixel of margin for rounding; pixels are covered by their sample positions.
        r.x0 -= 1.0;
        r.y0 -= 1.0;
        r.x1 += 1.0;
        r.y1 += 1.0;
        if (!(r.x1 >= 0.0 && r.y1 >= 0.0 && r.x0 < width && r.y0 < height)) return Step::skip;
        const int px0 = int(std::max(0.0, r.x0)) / mask.packetWidth;
        const int px1 = int(std::min(double(width - 1), r.x1)) / mask.packetWidth;
        const int py0 = int(std::max(0.0, r.y0)) / mask.packetHeight;
        const int py1 = int(std::min(double(height - 1), r.y1)) / mask.packetHeight;
        const long packets = long(px1 - px0 + 1) * long(py1 - py0 + 1);
        if (!node.canDescend || packets <= kStopPackets) {
            for (int py = py0; py <= py1; ++py) {
                std::uint8_t* row = &mask.marks[std::size_t(py) * columns];
                std::fill(row + px0, row + px1 + 1, std::uint8_t(1));
            }
            return Step::skip;
        }
        return Step::descend;
    });
}

ScreenRect SubjectHierarchy::screenRect(const CameraPose& pose, int width, int height) const {
    ScreenRect rect;
    rect.x0 = rect.y0 = INFINITY;
    rect.x1 = rect.y1 = -INFINITY;
    if (!nodes_.empty() && width > 0 && height > 0) {
        const bool bounded =
            walk(pose, width, height, [&rect](const NodeView& node, const ViewProjection& view) {
                if (!node.anyFront) return Step::skip;  // wholly behind the near plane: not in view
                if (!node.allFront) {
                    // Crosses the camera plane: its children may not. A leaf across it: the subject
                    // reaches beside the camera.
                    return node.canDescend ? Step::descend : Step::stop;
                }
                const PixelRect r = node.project(view);
                // Inside what is already covered: nothing below this node can widen the rectangle.
                if (r.x0 >= rect.x0 && r.x1 <= rect.x1 && r.y0 >= rect.y0 && r.y1 <= rect.y1) {
                    return Step::skip;
                }
                if (node.canDescend) return Step::descend;
                rect.x0 = std::min(rect.x0, r.x0);
                rect.x1 = std::max(rect.x1, r.x1);
                rect.y0 = std::min(rect.y0, r.y0);
                rect.y1 = std::max(rect.y1, r.y1);
                return Step::skip;
            });
        if (!bounded) {
            rect.bounded = false;
            return rect;
        }
    }
    if (!(rect.x1 >= rect.x0 && rect.y1 >= rect.y0)) rect.x0 = rect.y0 = rect.x1 = rect.y1 = 0;
    return rect;
}

ScreenRect SubjectHierarchy::screenRectBetweenSides(const CameraPose& pose, int width,
                                                    int height) const {
    PixelRect found;
    if (!nodes_.empty() && width > 0 && height > 0) {
        walk(pose, width, height, [&found](const NodeView& node, const ViewProjection& view) {
            const std::array<glm::dvec4, 3> planes = sidePlanes(view);
            bool inside = true;
            for (const glm::dvec4& plane : planes) {
                int in = 0;
                for (const glm::dvec3& e : node.corner) in += planeSide(plane, e) >= 0.0 ? 1 : 0;
                if (in == 0) return Step::skip;  // wholly beside the frame or behind the camera
                inside = inside && in == 8;
            }
            if (node.allFront) {
                // Clipping only shrinks a box's projection: inside what is covered, skip it.
                const PixelRect r = node.project(view);
                if (r.x0 >= found.x0 && r.x1 <= found.x1 && r.y0 >= found.y0 && r.y1 <= found.y1)
                    return Step::skip;
                if (inside && !node.canDescend) {
                    found.x0 = std::min(found.x0, r.x0);
                    found.x1 = std::max(found.x1, r.x1);
                    found.y0 = std::min(found.y0, r.y0);
                    found.y1 = std::max(found.y1, r.y1);
                    return Step::skip;
                }
            }
            if (node.canDescend) return Step::descend;
            addClippedBox(node.corner, planes, view, found);
            return Step::skip;
        });
    }
    ScreenRect rect;
    if (found.x1 >= found.x0 && found.y1 >= found.y0)
        rect = {found.x0, found.y0, found.x1, found.y1, true};
    return rect;
}

}  // namespace flypath
