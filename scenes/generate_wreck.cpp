// flypath-wreckgen: writes the built-in shipwreck model (scenes/shipwreck/wreck.glb).
//
// The wreck is a WWII "X"-lighter (X127 class): a flat-bottomed steel landing barge with a
// raked bow and a bow ramp, about 15 m long. It lies broken: the stern plating is gone and its
// frames stand bare, the deck aft has collapsed into the hold, plates are dented between the
// frames, and debris lies scattered around. Rust and marine growth are COLOR_0 vertex colours.
//
// Model frame: length along +x (bow at +x), up +y, origin under the middle of the keel line,
// bottom at y = 0. The output is byte-identical for the same seed: all randomness comes from
// the seeded generators in wreck_mesh.h (no std distributions, whose output differs between
// standard libraries), nothing depends on time or on unordered containers.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>
#include <string>
#include <vector>

#include "wreck_mesh.h"

namespace {

using namespace wreckgen;

// ---- Hull dimensions (scene units; one metre is about 1.6 units, as in the paper) ----
constexpr double kSternX = -12.5;          // aft end of the hull
constexpr double kBowX = 12.5;             // forward end of the deck at the bow
constexpr double kBottomHalfWidth = 2.95;  // flat bottom, either side of the keel line
constexpr double kHalfBeam = 3.25;         // at the chine
constexpr double kSideFlare = 0.08;        // the side leans out this much up to the deck edge
constexpr double kChineRise = 0.4;         // bottom edge to chine
constexpr double kDepth = 2.8;             // keel to deck edge amidships
constexpr double kSheerRise = 0.35;        // the deck edge rises this much toward the bow
constexpr double kDeckCamber = 0.12;       // the deck centre is this much above its edges
constexpr double kRakeStartX = 7.5;        // the bottom starts rising toward the bow here
constexpr double kRakeHeight = 1.6;        // height of the bottom at the bow end of the rake
constexpr double kRampSetBack = 0.5;       // the bow ramp leans back this much from deck to foot
constexpr double kFrameSpacing = 1.25;     // frames (ribs) and plate panel length
constexpr double kStrakeHeight = 0.8;      // side plate height
constexpr double kCellSize = 0.26;         // mesh resolution inside a plate panel
constexpr double kFrameDepth = 0.18;       // how far a frame stands in from the plating
constexpr double kFloorDepth = 0.36;       // frames are deeper across the bottom (floors)
constexpr double kFrameThickness = 0.09;

// ---- Damage ----
constexpr double kBreakX = -7.2;          // plating is missing aft of about here
constexpr double kBreakJaggedness = 1.8;  // how far the torn edge wanders in x
constexpr double kBottomBreakX = -10.8;   // the bottom plating survives further aft
constexpr double kPillowDepth = 0.07;     // plates sag inward between frames
constexpr double kPillowVariation = 0.6;  // +- fraction of kPillowDepth per panel
constexpr int kBigDents = 7;              // collision dents in the sides
constexpr double kBigDentRadiusMin = 0.7;
constexpr double kBigDentRadiusMax = 1.6;
constexpr double kBigDentDepthMax = 0.35;
constexpr double kCorrosionHoleThreshold = 0.8;  // noise level above which side plating is holed
constexpr double kCollapseLength = 3.2;      // the deck sags over this length forward of the break
constexpr double kCollapseDepth = 2.0;       // how far the deck falls at the break
constexpr double kBrokenFrameChance = 0.45;  // exposed frames that have lost their upper part
constexpr double kFrameBendMax = 0.45;       // how far exposed frames are bent outward

// ---- Deck fittings ----
struct HatchOpening {
    double xMin, xMax, halfWidth;
};
constexpr HatchOpening kForwardHatch{3.6, 6.6, 1.7};
constexpr HatchOpening kMainHatch{-1.4, 2.6, 1.8};
constexpr double kCoamingHeight = 0.5;
constexpr double kCoamingThickness = 0.1;
constexpr int kHatchBoards = 9;  // cover boards across the main hatch
constexpr double kMissingBoardChance = 0.45;
constexpr double kWheelhouseX = -4.4;
constexpr double kWheelhouseLength = 2.4;
constexpr double kWheelhouseWidth = 2.7;
constexpr double kWheelhouseHeight = 1.9;
constexpr double kWheelhouseTiltDeg = 4.0;  // knocked askew when the stern broke
constexpr double kBollardRadius = 0.14;
constexpr double kBollardHeight = 0.42;
constexpr double kForwardBollardsX = 9.6;  // a pair each side, fore and aft
constexpr double kAftBollardsX = -2.6;
constexpr double kBollardInsetFromEdge = 0.55;
constexpr double kWinchX = -2.4;  // between the main hatch and the wheelhouse
constexpr double kRailHeight = 0.22;
constexpr double kRampOpenDeg = 9.0;  // the bow ramp has dropped open a little

// ---- Debris on the seafloor ----
constexpr int kDebrisPieces = 34;
constexpr double kDebrisFieldHalfWidth = 8.5;
constexpr double kDebrisInsideStern = 0.2;  // fraction lying inside the open stern
constexpr double kDebrisSternBias = 0.6;    // fraction of debris scattered aft of the break
constexpr double kDebrisRestHeight = 0.38;  // above y = 0: the scene buries the hull ~0.5
constexpr double kDebrisTiltMaxDeg = 14.0;

constexpr std::uint64_t kDefaultSeed = 127;  // X127

// ---- The hull's shape ----

// Height of the bottom plating at x: flat, then raked up toward the bow.
double bottomHeight(double x) {
    if (x <= kRakeStartX) return 0.0;
    const double t = (x - kRakeStartX) / (kBowX - kRampSetBack - kRakeStartX);
    return kRakeHeight * std::min(t, 1.0) * (0.75 + 0.25 * std::min(t, 1.0));
}

double deckEdgeHeight(double x) {
    const double t = std::clamp((x - 2.0) / (kBowX - 2.0), 0.0, 1.0);
    return kDepth + kSheerRise * t * t;
}

// The forward end of the hull at height y (the bow ramp leans back toward its foot).
double bowEndX(double y) {
    const double foot = kBowX - kRampSetBack;
    const double t = std::clamp((y - kRakeHeight) / (kDepth + kSheerRise - kRakeHeight), 0.0, 1.0);
    return foot + kRampSetBack * t;
}

// A point on the starboard hull profile at x: v = 0 at the edge of the flat bottom, through
// the chine (v = 1/3) to the deck edge (v = 1). The port side mirrors z.
glm::dvec3 sideProfile(double x, double v) {
    const double bottom = bottomHeight(x);
    const double deck = deckEdgeHeight(x);
    const double chineRise = std::min(kChineRise, 0.5 * (deck - bottom));
    const double kChineV = 1.0 / 3.0;
    if (v <= kChineV) {
        const double t = v / kChineV;
        const double angle = t * glm::half_pi<double>();  // a rounded bilge
        return {x, bottom + chineRise * (1.0 - std::cos(angle)),
                kBottomHalfWidth + (kHalfBeam - kBottomHalfWidth) * std::sin(angle)};
    }
    const double t = (v - kChineV) / (1.0 - kChineV);
    return {x, bottom + chineRise + (deck - bottom - chineRise) * t, kHalfBeam + kSideFlare * t};
}

// Where the torn stern edge lies for a point of the side at height fraction v.
double breakX(const Noise& noise, double v, double side) {
    return kBreakX + kBreakJaggedness * (noise.fbm({v * 2.3, side * 5.0, 0.5}, 3) - 0.5) * 2.0 +
           0.8 * v;  // torn further forward near the deck
}

struct Dent {
    glm::dvec3 centre;
    double radius;
    double depth;
};

class WreckBuilder {
public:
    WreckBuilder(std::uint64_t seed, MeshBuilder& mesh)
        : random_(seed), noise_(seed ^ 0x4e6f697365000001ull), mesh_(mesh) {
        for (int i = 0; i < kBigDents; ++i) {
            const double side = random_.chance(0.5) ? 1.0 : -1.0;
            dents_.push_back(
                {{random_.range(kBreakX, kRakeStartX), random_.range(0.6, 2.4), side * kHalfBeam},
                 random_.range(kBigDentRadiusMin, kBigDentRadiusMax),
                 random_.range(0.3, 1.0) * kBigDentDepthMax});
        }
    }

    void build() {
        sides();
        bottom();
        bowRamp();
        frames();
        deck();
        hatches();
        wheelhouse();
        fittings();
        debris();
    }

private:
    // How far plating at p is pushed in by collision dents.
    double dentDepth(const glm::dvec3& p) const {
        double depth = 0.0;
        for (const Dent& dent : dents_) {
            const double d = glm::length(p - dent.centre) / dent.radius;
            if (d < 1.0) depth += dent.depth * (1.0 - d * d) * (1.0 - d * d);
        }
        return depth;
    }

    int cellsFor(double length) const { return std::max(1, int(std::ceil(length / kCellSize))); }

    void sides() {
        const int strakes = int(std::ceil(kDepth / kStrakeHeight));
        const int panelsAlong = int(std::round((kBowX - kSternX) / kFrameSpacing));
        for (double side : {1.0, -1.0}) {
            for (int p = 0; p < panelsAlong; ++p) {
                const double x0 = kSternX + p * kFrameSpacing, x1 = x0 + kFrameSpacing;
                for (int s = 0; s < strakes; ++s) {
                    const double v0 = double(s) / strakes, v1 = double(s + 1) / strakes;
                    const double pillow =
                        kPillowDepth * (1.0 + kPillowVariation * random_.range(-1.0, 1.0));
                    auto surfaceAt = [&, x0, x1, v0, v1, pillow, side](double u, double w) {
                        const double x = x0 + (x1 - x0) * u;
                        const double v = v0 + (v1 - v0) * w;
                        glm::dvec3 point =
                            sideProfile(std::min(x, bowEndX(sideProfile(x, v).y)), v);
                        const double inward = pillow * std::sin(glm::pi<double>() * u) *
                                                  std::sin(glm::pi<double>() * w) +
                                              dentDepth({point.x, point.y, side * point.z});
                        point.z = side * (point.z - inward);
                        return point;
                    };
                    const double halfCell = 0.5 * (x1 - x0) / cellsFor(x1 - x0);
                    auto keep = [&, x0, x1, v0, v1, side, halfCell](double u, double w) {
                        const double x = x0 + (x1 - x0) * u, v = v0 + (v1 - v0) * w;
                        if (x < breakX(noise_, v, side)) return false;
                        // Cells wholly past the bow ramp collapse onto it: drop them.
                        if (x - halfCell > bowEndX(sideProfile(x, v).y)) return false;
                        // Corrosion holes near the break and along the upper strakes.
                        const double holeNoise = noise_.fbm({x * 0.9, v * 4.0, side * 3.0}, 3);
                        const double nearBreak = 1.0 - smoothstep(0.0, 6.0, x - kBreakX);
                        return holeNoise + 0.25 * nearBreak + 0.08 * v <
                               kCorrosionHoleThreshold + 0.2;
                    };
                    const double height = (v1 - v0) * kDepth;
                    const int open = (s == strakes - 1 ? kOpenVMax : 0) | (p == 0 ? kOpenUMin : 0) |
                                     (p == panelsAlong - 1 ? kOpenUMax : 0);
                    mesh_.panel(surfaceAt, cellsFor(x1 - x0), cellsFor(height), side < 0.0,
                                Surface::Outside, Surface::Interior, keep, open);
                }
            }
        }
    }

    void bottom() {
        const int panelsAlong = int(std::round((kBowX - kSternX) / kFrameSpacing));
        const int panelsAcross = 4;
        for (int p = 0; p < panelsAlong; ++p) {
            const double x0 = kSternX + p * kFrameSpacing, x1 = x0 + kFrameSpacing;
            for (int q = 0; q < panelsAcross; ++q) {
                const double z0 = -kBottomHalfWidth + 2.0 * kBottomHalfWidth * q / panelsAcross;
                const double z1 = z0 + 2.0 * kBottomHalfWidth / panelsAcross;
                const double pillow = 0.5 * kPillowDepth * (1.0 + random_.range(-0.5, 0.5));
                auto surfaceAt = [=](double u, double w) {
                    const double x = std::min(x0 + (x1 - x0) * u, bowEndX(0.0));
                    const double z = z0 + (z1 - z0) * w;
                    // The bottom sags inward (up) between frames.
                    const double inward =
                        pillow * std::sin(glm::pi<double>() * u) * std::sin(glm::pi<double>() * w);
                    return glm::dvec3(x, bottomHeight(x) + inward, z);
                };
                auto keep = [&, x0, x1, z0, z1](double u, double w) {
                    const double x = x0 + (x1 - x0) * u, z = z0 + (z1 - z0) * w;
                    if (x > bowEndX(bottomHeight(x))) return false;
                    const double tear =
                        kBottomBreakX + 1.5 * (noise_.fbm({z * 0.8, 7.0, 1.0}, 3) - 0.5);
                    return x > tear;
                };
                // cross(dP/dx, dP/dz) points down: outward for the bottom.
                mesh_.panel(surfaceAt, cellsFor(x1 - x0), cellsFor(z1 - z0), false,
                            Surface::Outside, Surface::Interior, keep, p == 0 ? kOpenUMin : 0);
            }
        }
    }

    // The bow ramp: a stiffened plate across the bow, hinged at its foot, dropped open a little.
    void bowRamp() {
        const double footY = kRakeHeight, topY = deckEdgeHeight(kBowX);
        const glm::dvec3 foot{bowEndX(footY), footY, 0.0};
        const glm::dvec3 top{bowEndX(topY), topY, 0.0};
        const glm::dmat3 open = rotationAbout({0, 0, 1}, -kRampOpenDeg);
        const glm::dvec3 up = open * glm::normalize(top - foot);
        const double length = glm::length(top - foot);
        const glm::dvec3 out = glm::normalize(glm::cross(up, glm::dvec3(0, 0, 1)));
        const glm::dmat3 axes(out, up, glm::dvec3(0, 0, 1));
        const double halfWidth = kHalfBeam - 0.05;
        mesh_.box({foot + 0.5 * length * up + 0.5 * kPlateThickness * out, axes},
                  {0.06, 0.5 * length, halfWidth});
        // Horizontal stiffeners on the outside of the ramp.
        for (int i = 1; i <= 3; ++i) {
            const glm::dvec3 centre = foot + (i / 4.0) * length * up + 0.14 * out;
            mesh_.box({centre, axes}, {0.08, 0.06, halfWidth - 0.15});
        }
        // Hinge knuckles along the foot.
        for (int i = 0; i < 5; ++i) {
            const double z = -halfWidth + 0.4 + i * (2.0 * halfWidth - 0.8) / 4.0;
            Placement hinge{
                foot + glm::dvec3(0.0, 0.0, z),
                glm::dmat3(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0))};
            mesh_.cylinder(hinge, 0.1, 0.35, 8);
        }
    }

    // Ribs: U-shaped frames inside the plating at every frame station. Aft of the break they
    // stand bare, some broken off and bent.
    void frames() {
        const int stations = int(std::round((kBowX - kSternX) / kFrameSpacing));
        for (int k = 0; k <= stations; ++k) {
            const double x = kSternX + k * kFrameSpacing + 0.5 * kFrameThickness;
            if (x > kBowX - kRampSetBack - 0.2) break;
            const bool exposed = x < kBreakX + kBreakJaggedness;
            for (double side : {1.0, -1.0}) {
                double topV = 1.0;
                if (exposed && random_.chance(kBrokenFrameChance)) topV = random_.range(0.35, 0.85);
                const double bend = exposed ? random_.range(0.0, kFrameBendMax) : 0.0;
                constexpr int kSegments = 9;
                glm::dvec3 previous{};
                for (int s = 0; s <= kSegments; ++s) {
                    const double v = topV * s / kSegments;
                    glm::dvec3 p = sideProfile(x, v);
                    p.z -= kPlateThickness + kFrameDepth * 0.5;  // stand inside the plating
                    p.z += bend * v * v;                         // bent outward, most at the top
                    p.z *= side;
                    if (s > 0) {
                        mesh_.beam(previous, p, 0.5 * kFrameThickness, 0.5 * kFrameDepth, {1, 0, 0},
                                   Surface::Interior);
                    }
                    previous = p;
                }
            }
            // The floor across the bottom, deeper than the side frames.
            const double y = bottomHeight(x) + kPlateThickness + 0.5 * kFloorDepth;
            if (x < kBottomBreakX - 0.8) continue;
            mesh_.beam({x, y, -kBottomHalfWidth}, {x, y, kBottomHalfWidth}, 0.5 * kFloorDepth,
                       0.5 * kFrameThickness, {0, 1, 0}, Surface::Interior);
        }
        // A keelson along the centre line.
        mesh_.beam({kBottomBreakX, 0.3, 0.0}, {kRakeStartX, 0.3, 0.0}, 0.22, 0.08, {0, 1, 0},
                   Surface::Interior);
    }

    // How far the deck has fallen at (x, z): nothing forward, most at the break, less at the
    // edges where the sides still hold it.
    double deckSag(double x, double z) const {
        const double t = 1.0 - smoothstep(kBreakX, kBreakX + kCollapseLength, x);
        const double edgeHold = 1.0 - 0.55 * (z / kHalfBeam) * (z / kHalfBeam);
        const double crumple = 0.25 * (noise_.fbm({x * 0.7, 3.0, z * 0.7}, 3) - 0.5);
        return kCollapseDepth * t * t * edgeHold + t * crumple;
    }

    bool inHatch(double x, double z) const {
        for (const HatchOpening& h : {kForwardHatch, kMainHatch}) {
            if (x > h.xMin && x < h.xMax && std::fabs(z) < h.halfWidth) return true;
        }
        return false;
    }

    void deck() {
        const double deckEnd = bowEndX(deckEdgeHeight(kBowX));
        const double halfWidth = kHalfBeam + kSideFlare;
        const int panelsAlong = int(std::ceil((deckEnd - kSternX) / kFrameSpacing));
        const int panelsAcross = 5;
        for (int p = 0; p < panelsAlong; ++p) {
            const double x0 = kSternX + p * kFrameSpacing;
            const double x1 = std::min(x0 + kFrameSpacing, deckEnd);
            for (int q = 0; q < panelsAcross; ++q) {
                const double z0 = -halfWidth + 2.0 * halfWidth * q / panelsAcross;
                const double z1 = z0 + 2.0 * halfWidth / panelsAcross;
                auto surfaceAt = [&, x0, x1, z0, z1](double u, double w) {
                    const double x = x0 + (x1 - x0) * u, z = z0 + (z1 - z0) * w;
                    const double camber = kDeckCamber * (1.0 - (z / halfWidth) * (z / halfWidth));
                    return glm::dvec3(x, deckEdgeHeight(x) + camber - deckSag(x, z), z);
                };
                auto keep = [&, x0, x1, z0, z1](double u, double w) {
                    const double x = x0 + (x1 - x0) * u, z = z0 + (z1 - z0) * w;
                    if (inHatch(x, z)) return false;
                    // Torn away at the break, raggedly.
                    const double tear =
                        kBreakX + 0.9 + 2.0 * (noise_.fbm({z * 0.9, 1.0, 9.0}, 3) - 0.5);
                    return x > tear;
                };
                // cross(dP/dx, dP/dz) points down; flip for an upward deck.
                const int open = (q == 0 ? kOpenVMin : 0) |
                                 (q == panelsAcross - 1 ? kOpenVMax : 0) |
                                 (p == 0 ? kOpenUMin : 0) | (p == panelsAlong - 1 ? kOpenUMax : 0);
                mesh_.panel(surfaceAt, cellsFor(x1 - x0), cellsFor(z1 - z0), true, Surface::Outside,
                            Surface::Interior, keep, open);
            }
        }
        // Deck beams under the deck at every frame, fallen with the deck aft.
        for (double x = kSternX + kFrameSpacing; x < deckEnd - 0.5; x += kFrameSpacing) {
            if (x < kBreakX + 0.6) continue;
            const int pieces = 6;
            for (int i = 0; i < pieces; ++i) {
                const double za = -kHalfBeam + 2.0 * kHalfBeam * i / pieces;
                const double zb = za + 2.0 * kHalfBeam / pieces;
                auto under = [&](double z) {
                    const double camber = kDeckCamber * (1.0 - (z / halfWidth) * (z / halfWidth));
                    return glm::dvec3(x, deckEdgeHeight(x) + camber - deckSag(x, z) - 0.16, z);
                };
                if (inHatch(x, za) || inHatch(x, zb)) continue;
                mesh_.beam(under(za), under(zb), 0.1, 0.05, {0, 1, 0}, Surface::Interior);
            }
        }
    }

    void hatches() {
        for (const HatchOpening& h : {kForwardHatch, kMainHatch}) {
            const double y = deckEdgeHeight(h.xMin) + kDeckCamber * 0.7;
            const double cy = y + 0.5 * kCoamingHeight - 0.15;
            const double halfH = 0.5 * kCoamingHeight + 0.15;
            const double t = 0.5 * kCoamingThickness;
            const double midX = 0.5 * (h.xMin + h.xMax), halfX = 0.5 * (h.xMax - h.xMin);
            mesh_.box({{midX, cy, h.halfWidth + t}}, {halfX + 2 * t, halfH, t});
            mesh_.box({{midX, cy, -h.halfWidth - t}}, {halfX + 2 * t, halfH, t});
            mesh_.box({{h.xMin - t, cy, 0.0}}, {t, halfH, h.halfWidth});
            mesh_.box({{h.xMax + t, cy, 0.0}}, {t, halfH, h.halfWidth});
            // A lip around the top of the coaming.
            mesh_.box({{midX, cy + halfH, h.halfWidth + 2 * t}}, {halfX + 3 * t, 0.03, 2 * t});
            mesh_.box({{midX, cy + halfH, -h.halfWidth - 2 * t}}, {halfX + 3 * t, 0.03, 2 * t});
        }
        // Cover boards on the main hatch: some gone, one fallen into the hold.
        const HatchOpening& h = kMainHatch;
        const double boardY = deckEdgeHeight(h.xMin) + kDeckCamber * 0.7 + kCoamingHeight - 0.08;
        const double boardHalf = 0.5 * (h.xMax - h.xMin) / kHatchBoards;
        for (int i = 0; i < kHatchBoards; ++i) {
            const double x = h.xMin + (2 * i + 1) * boardHalf;
            if (random_.chance(kMissingBoardChance)) {
                if (random_.chance(0.5)) {
                    const glm::dmat3 fallen = rotationAbout({1, 0.2, 0}, random_.range(20, 50));
                    const double y = 1.0 + random_.range(0.0, 0.5);
                    const double z = random_.range(-0.8, 0.8);
                    mesh_.box({{x, y, z}, fallen}, {boardHalf * 0.9, 0.05, h.halfWidth * 0.9});
                }
                continue;
            }
            const glm::dmat3 askew = rotationAbout({0, 1, 0}, random_.range(-3.0, 3.0));
            mesh_.box({{x, boardY, 0.0}, askew}, {boardHalf * 0.92, 0.05, h.halfWidth + 0.08});
        }
    }

    void wheelhouse() {
        const double deckY =
            deckEdgeHeight(kWheelhouseX) + kDeckCamber - deckSag(kWheelhouseX, 0.0);
        // Tipped aft, toward the collapsed deck, and a little to port.
        const glm::dmat3 tilt = rotationAbout({0.3, 0, 1}, kWheelhouseTiltDeg);
        const glm::dvec3 base{kWheelhouseX, deckY - 0.1, 0.0};
        auto at = [&](const glm::dvec3& local) { return Placement{base + tilt * local, tilt}; };
        const double hx = 0.5 * kWheelhouseLength, hz = 0.5 * kWheelhouseWidth;
        const double hh = 0.5 * kWheelhouseHeight, wall = 0.07;
        // Four walls and a roof, so the inside reads as a dark room through the windows.
        mesh_.box(at({hx - wall, hh, 0.0}), {wall, hh, hz});
        mesh_.box(at({-hx + wall, hh, 0.0}), {wall, hh, hz});
        mesh_.box(at({0.0, hh, hz - wall}), {hx, hh, wall});
        mesh_.box(at({0.0, hh, -hz + wall}), {hx, hh, wall});
        mesh_.box(at({0.0, 2.0 * hh + 0.05, 0.0}), {hx + 0.15, 0.05, hz + 0.15});
        mesh_.box(at({0.0, 0.03, 0.0}), {hx, 0.03, hz}, Surface::Interior);
        // Windows: dark panes set into the front wall and the sides; a doorway aft.
        for (int i = -1; i <= 1; ++i) {
            mesh_.box(at({hx + 0.005, 1.45 * hh, i * 0.75}), {0.01, 0.22, 0.28}, Surface::Window);
        }
        for (double side : {1.0, -1.0}) {
            mesh_.box(at({0.3, 1.45 * hh, side * (hz + 0.005)}), {0.35, 0.22, 0.01},
                      Surface::Window);
        }
        mesh_.box(at({-hx - 0.005, 0.85 * hh, 0.6}), {0.01, 0.8 * hh, 0.32}, Surface::Window);
        // A mast stump and a vent on the roof.
        mesh_.cylinder(at({-0.4, 2.0 * hh + 0.4, -0.5}), 0.07, 0.7, 8);
        mesh_.cylinder(at({0.5, 2.0 * hh + 0.25, 0.6}), 0.16, 0.4, 12);
    }

    void bollardPair(const glm::dvec3& centre) {
        mesh_.box({centre + glm::dvec3(0, 0.03, 0)}, {0.55, 0.03, 0.2});
        for (double dx : {-0.3, 0.3}) {
            const glm::dvec3 post = centre + glm::dvec3(dx, 0.06 + 0.5 * kBollardHeight, 0.0);
            mesh_.cylinder({post}, kBollardRadius, kBollardHeight, 12);
            mesh_.cylinder({post + glm::dvec3(0, 0.5 * kBollardHeight, 0)}, kBollardRadius * 1.3,
                           0.05, 12);
        }
    }

    void fittings() {
        // Bollards in pairs near the deck edges, fore and aft.
        const double edge = kHalfBeam - kBollardInsetFromEdge;
        for (double x : {kForwardBollardsX, kAftBollardsX}) {
            for (double side : {1.0, -1.0}) {
                const double y = deckEdgeHeight(x) + 0.02 - deckSag(x, side * edge);
                bollardPair({x, y, side * edge});
            }
        }
        // The winch between the main hatch and the wheelhouse.
        const double deckY = deckEdgeHeight(kWinchX) + kDeckCamber;
        mesh_.box({{kWinchX, deckY + 0.1, 0.0}}, {0.45, 0.1, 0.8});
        for (double z : {-0.7, 0.7}) mesh_.box({{kWinchX, deckY + 0.55, z}}, {0.35, 0.4, 0.05});
        const glm::dmat3 horizontal(glm::dvec3(1, 0, 0), glm::dvec3(0, 0, 1), glm::dvec3(0, -1, 0));
        mesh_.cylinder({{kWinchX, deckY + 0.6, 0.0}, horizontal}, 0.24, 1.3, 16);
        mesh_.cylinder({{kWinchX, deckY + 0.6, 0.0}, horizontal}, 0.06, 1.6, 8);
        for (double z : {-0.55, 0.55}) {
            mesh_.cylinder({{kWinchX, deckY + 0.6, z}, horizontal}, 0.36, 0.05, 16);
        }
        // Toe rails along the deck edges and a rubbing strake down each side.
        const double railEnd = bowEndX(deckEdgeHeight(kBowX)) - 0.1;
        for (double side : {1.0, -1.0}) {
            const double z = side * (kHalfBeam + kSideFlare - 0.04);
            double start = kBreakX + 1.6 + random_.range(0.0, 1.0);
            for (double x = start; x < railEnd - 1e-6; x += kFrameSpacing) {
                const double x1 = std::min(x + kFrameSpacing, railEnd);
                const glm::dvec3 a{x, deckEdgeHeight(x) + 0.5 * kRailHeight - deckSag(x, z), z};
                const glm::dvec3 b{x1, deckEdgeHeight(x1) + 0.5 * kRailHeight - deckSag(x1, z), z};
                mesh_.beam(a, b, 0.5 * kRailHeight, 0.04, {0, 1, 0});
            }
            start = breakX(noise_, 0.8, side) + 1.0;
            for (double x = start; x < railEnd - 0.2 - 1e-6; x += kFrameSpacing) {
                const double x1 = std::min(x + kFrameSpacing, railEnd - 0.2);
                const double y0 = deckEdgeHeight(x) - 0.35, y1 = deckEdgeHeight(x1) - 0.35;
                const double z0 = side * (kHalfBeam + kSideFlare * 0.85 + 0.06);
                mesh_.beam({x, y0, z0}, {x1, y1, z0}, 0.09, 0.07, {0, 1, 0});
            }
        }
    }

    // A torn plate, bent along its middle.
    void bentPlate(const Placement& at, double halfLength, double halfWidth, double bendDeg) {
        const glm::dmat3 bend = rotationAbout({0, 0, 1}, bendDeg);
        mesh_.box({at.point({-0.5 * halfLength, 0, 0}), at.axes},
                  {0.5 * halfLength, 0.5 * kPlateThickness, halfWidth});
        mesh_.box({at.point(bend * glm::dvec3(0.5 * halfLength, 0, 0)), at.axes * bend},
                  {0.5 * halfLength, 0.5 * kPlateThickness, halfWidth});
    }

    // An I-section beam along local x.
    void girder(const Placement& at, double halfLength) {
        const double halfDepth = 0.16, flange = 0.12, thickness = 0.025;
        mesh_.box(at, {halfLength, halfDepth, thickness});
        mesh_.box({at.point({0, halfDepth, 0}), at.axes}, {halfLength, thickness, flange});
        mesh_.box({at.point({0, -halfDepth, 0}), at.axes}, {halfLength, thickness, flange});
    }

    void debris() {
        for (int i = 0; i < kDebrisPieces; ++i) {
            // Most debris fell from the broken stern: inside it, on the sand behind it, or along
            // the sides. Pieces stay within the hull's length so the model's bounds stay the
            // hull's (the orbit centres on them).
            glm::dvec3 p;
            const double zone = random_.uniform();
            if (zone < kDebrisInsideStern) {
                p = {random_.range(kSternX + 0.8, kBreakX - 0.5), kFloorDepth + kPlateThickness,
                     random_.range(-1.0, 1.0) * (kBottomHalfWidth - 0.8)};
            } else {
                do {
                    if (zone < kDebrisInsideStern + kDebrisSternBias) {
                        p = {random_.range(kSternX - 1.0, kBreakX + 2.0), kDebrisRestHeight,
                             random_.range(-kDebrisFieldHalfWidth, kDebrisFieldHalfWidth)};
                    } else {
                        p = {random_.range(kSternX, kBowX - 1.0), kDebrisRestHeight,
                             random_.range(-kDebrisFieldHalfWidth, kDebrisFieldHalfWidth)};
                    }
                } while (p.x > kSternX - 0.6 && std::fabs(p.z) < kHalfBeam + 0.9);
            }
            const glm::dmat3 yaw = rotationAbout({0, 1, 0}, random_.range(0.0, 360.0));
            // Separate statements: argument evaluation order is unspecified in C++.
            const double tiltAxisZ = random_.range(-1.0, 1.0);
            const double tiltDeg = random_.range(-kDebrisTiltMaxDeg, kDebrisTiltMaxDeg);
            const glm::dmat3 tilt = rotationAbout({1, 0, tiltAxisZ}, tiltDeg);
            const glm::dmat3 axes = yaw * tilt;
            const double kind = random_.uniform();
            if (kind < 0.5) {
                const double halfLength = random_.range(0.5, 1.3);
                p.y += 0.1;
                const double halfWidth = random_.range(0.3, 0.8);
                const double bendDeg = random_.range(-35.0, 35.0);
                bentPlate({p, axes}, halfLength, halfWidth, bendDeg);
            } else if (kind < 0.75) {
                p.y += 0.16;
                girder({p, axes}, random_.range(0.6, 1.6));
            } else if (kind < 0.92) {
                // A piece of frame: two lengths of flat bar at an angle.
                p.y += 0.05;
                const glm::dvec3 a = p, b = p + axes * glm::dvec3(random_.range(0.8, 1.8), 0, 0);
                const glm::dvec3 c = b + axes * glm::dvec3(0.3, 0.0, random_.range(0.6, 1.4));
                mesh_.beam(a, b, 0.05, 0.09, axes[1]);
                mesh_.beam(b, c, 0.05, 0.09, axes[1]);
            } else {
                // A drum or canister.
                p.y += 0.3;
                const glm::dmat3 lying = axes * rotationAbout({1, 0, 0}, 90.0);
                mesh_.cylinder({p, lying}, 0.3, 0.9, 14);
            }
        }
        // A large section of side plating that fell away from the stern, leaning on the hull.
        const glm::dmat3 lean = rotationAbout({1, 0, 0}, -62.0);
        mesh_.box({{kSternX + 3.0, 1.0, -(kHalfBeam + 1.1)}, lean}, {1.6, 1.2, kPlateThickness});
        mesh_.beam({kSternX + 1.8, 0.5, -(kHalfBeam + 0.7)},
                   {kSternX + 4.4, 1.6, -(kHalfBeam + 1.4)}, 0.05, 0.09, {0, 0, 1});
    }

    Random random_;
    Noise noise_;
    MeshBuilder& mesh_;
    std::vector<Dent> dents_;
};

void printUsage(std::FILE* out) {
    std::fprintf(out,
                 "usage: flypath-wreckgen [--seed N] -o FILE.glb\n"
                 "Writes the built-in shipwreck model, byte-identical for the same seed "
                 "(default %llu).\n",
                 static_cast<unsigned long long>(kDefaultSeed));
}

bool parseSeed(const std::string& text, std::uint64_t& seed) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
    char* end = nullptr;
    errno = 0;
    seed = std::strtoull(text.c_str(), &end, 10);
    return errno == 0 && *end == '\0';
}

}  // namespace

int main(int argc, char** argv) {
    std::uint64_t seed = kDefaultSeed;
    std::string output;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            printUsage(stdout);
            return 0;
        }
        if ((arg == "--seed" || arg == "-o" || arg == "--output") && i + 1 >= argc) {
            std::fprintf(stderr, "flypath-wreckgen: %s needs a value\n", arg.c_str());
            return 2;
        }
        if (arg == "--seed") {
            if (!parseSeed(argv[++i], seed)) {
                std::fprintf(stderr, "flypath-wreckgen: --seed: expected an integer >= 0, got %s\n",
                             argv[i]);
                return 2;
            }
        } else if (arg == "-o" || arg == "--output") {
            output = argv[++i];
        } else {
            std::fprintf(stderr, "flypath-wreckgen: unknown argument %s\n", arg.c_str());
            printUsage(stderr);
            return 2;
        }
    }
    if (output.empty()) {
        printUsage(stderr);
        return 2;
    }

    const Weathering weathering(seed);
    MeshBuilder mesh(weathering);
    WreckBuilder(seed, mesh).build();
    if (!writeGlb(mesh, seed, output)) {
        std::fprintf(stderr, "flypath-wreckgen: %s: could not write the file\n", output.c_str());
        return 1;
    }
    std::printf("%s: %zu triangles, %zu vertices\n", output.c_str(), mesh.indices().size() / 3,
                mesh.positions().size());
    return 0;
}
