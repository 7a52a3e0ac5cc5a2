#pragma once
// 2D Delaunay triangulation, by Qhull (the reentrant libqhull_r), for the elastic triads
// made at group creation. Qhull is an implementation detail of this file's .cpp: nothing
// else includes its headers, and it is linked PRIVATE to surge_core.
//
// Qhull lifts the points onto the paraboloid z = x^2 + y^2 and takes the lower convex hull
// ("qhull d"). Options: Qt triangulates the facets merged from co-circular points (four
// per cell of a square lattice), Qbb scales the lifted coordinate, Qz adds a point at
// infinity for co-circular input. No joggle (QJ) and no random rotation (QR), so the same
// input gives the same output. Qhull's errors come back as exit codes; its messages go to
// an in-memory stream that is discarded, so nothing is printed and nothing aborts.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace surge::detail {

enum class DelaunayStatus {
  kOk,           ///< Triangulated (possibly zero triangles, e.g. all points duplicates of one).
  kDegenerate,   ///< Fewer than 3 distinct finite points, or all of them on one line: no triangles.
  kQhullError,   ///< Qhull failed otherwise (precision, memory): no triangles.
};

/// Delaunay triangles of the points (x[i], y[i]), i < min(x.size(), y.size()), as indices
/// into those spans. Each triangle is counter-clockwise with its smallest index first; the
/// list is sorted by the triangles' sorted vertex triples, so the order is canonical and does
/// not depend on Qhull's internals. Non-finite points are left out. Of duplicated points one
/// is a vertex and the others are in no triangle. Triangles of zero area are dropped.
/// Thread safe (one Qhull instance per call). `status`, when given, says how it went.
std::vector<std::array<std::uint32_t, 3>> delaunayTriangles(std::span<const float> x, std::span<const float> y,
                                                            DelaunayStatus* status = nullptr);

}  // namespace surge::detail
