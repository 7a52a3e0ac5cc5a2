#pragma once
/// @file shapes.h
/// Shapes used to create particle groups (filled with a lattice of particles) and to
/// destroy particles inside a region. Units: metres for lengths and coordinates, radians
/// for angles. Shapes are plain value types in local coordinates; a Transform places them
/// in the world (rotation about the local origin, then translation).

#include <cstddef>
#include <vector>

#include "surge/export.h"
#include "surge/math.h"

namespace surge {

/// The kind of a Shape.
enum class ShapeType {
  kCircle,   ///< Filled disc: `center`, `radius`.
  kPolygon,  ///< Filled convex polygon: `vertices` (>= 3, counter-clockwise).
  kEdge,     ///< Line segment: `vertices` (exactly 2). Not filled.
  kChain,    ///< Polyline: `vertices` (>= 2), optionally closed (`loop`). Not filled.
};

/// A shape in local coordinates (metres). Value type. Build it with the factories, which
/// validate and normalise; a Shape built by hand (aggregate initialisation) can be checked
/// with validateShape(). Fields not used by `type` are ignored.
struct SURGE_API Shape {
  ShapeType type = ShapeType::kCircle;  ///< Which of the fields below are meaningful.
  Vec2 center;                          ///< Circle centre (metre).
  float radius = 0;                     ///< Circle radius (metre), > 0.
  /// Polygon (convex, counter-clockwise, >= 3), edge (exactly 2) or chain (>= 2) vertices
  /// (metre). A loop chain does not repeat its first vertex at the end.
  std::vector<Vec2> vertices;
  bool loop = false;  ///< Chain only: the last vertex connects back to the first.

  /// A disc of `radius` (metre, finite, > 0) centred at `center` (metre, finite).
  /// @throws Error(kInvalidShape) on a non-finite value or a non-positive radius.
  static Shape circle(Vec2 center, float radius);

  /// A rectangle as a 4-vertex polygon: half extents `halfWidth` x `halfHeight` (metre,
  /// finite, > 0), rotated by `angle` (radian) about its centre, centred at `center`.
  /// @throws Error(kInvalidShape) on non-finite input, a non-positive half extent, or a
  ///         box too thin to be representable (see polygon()).
  static Shape box(float halfWidth, float halfHeight, Vec2 center = {}, float angle = 0.0f);

  /// A convex polygon (metre). Either winding is accepted; the result is stored
  /// counter-clockwise. Collinear intermediate vertices are allowed. No vertex-count limit
  /// other than >= 3.
  /// @throws Error(kInvalidShape) on fewer than 3 vertices, non-finite coordinates,
  ///         duplicate (or nearly coincident) consecutive vertices, zero or near-zero area
  ///         (all collinear), a non-convex outline or a self-intersecting one.
  static Shape polygon(std::vector<Vec2> vertices);

  /// The segment from `a` to `b` (metre).
  /// @throws Error(kInvalidShape) on non-finite coordinates or a zero-length edge.
  static Shape edge(Vec2 a, Vec2 b);

  /// A polyline through `vertices` (metre); `loop` closes it from the last vertex back to
  /// the first (do not repeat the first vertex).
  /// @throws Error(kInvalidShape) on fewer than 2 vertices (3 for a loop), non-finite
  ///         coordinates or a zero-length segment (including the closing one).
  static Shape chain(std::vector<Vec2> vertices, bool loop);
};

/// An axis-aligned bounding box in world coordinates (metre); lower <= upper.
struct Aabb {
  Vec2 lower;  ///< Minimum corner (metre).
  Vec2 upper;  ///< Maximum corner (metre).
};

/// Boundary tolerance of fillShape(), relative to the stride: a lattice point whose
/// distance outside the shape is at most kFillToleranceFactor * stride still counts as
/// inside. Large enough to absorb float rounding of coordinates, small enough to never
/// add a lattice row or column that is really outside.
inline constexpr float kFillToleranceFactor = 1e-4f;

/// Default boundary tolerance of shapeContains() (metre). It equals fillTolerance(0.1f),
/// i.e. the fill tolerance for a typical 0.1 m particle spacing; pass
/// fillTolerance(stride) to get exactly the inside/outside decisions of fillShape().
inline constexpr float kDefaultContainsTolerance = 1e-5f;

/// fillShape() refuses (Error kInvalidArgument) to produce more points than this (2^28).
inline constexpr std::size_t kMaxFillPoints = std::size_t{1} << 28;

/// fillShape() refuses (Error kInvalidArgument) lattice indices |i| or |j| above this
/// (2^22): beyond it, float coordinates i * stride are too coarse to stay distinct.
inline constexpr double kMaxLatticeIndex = 4194304.0;

/// The boundary tolerance (metre) that fillShape() uses for `stride` (metre):
/// kFillToleranceFactor * stride.
SURGE_API float fillTolerance(float stride);

/// Checks every invariant the factories establish (see their documentation); for a
/// polygon also that it is stored counter-clockwise.
/// @throws Error(kInvalidShape) with a message naming the problem.
SURGE_API void validateShape(const Shape& shape);

/// True for shapes that enclose an area (circle, polygon); false for edges and chains.
SURGE_API bool isFilled(const Shape& shape);

/// The tight world-space bounding box (metre) of `shape` placed by `xf`. Rounded outwards
/// to float, so it always contains the exact transformed shape.
/// @throws Error(kInvalidShape) if the shape is invalid, Error(kInvalidArgument) if `xf`
///         is not finite.
SURGE_API Aabb shapeAabb(const Shape& shape, const Transform& xf);

/// Whether `worldPoint` (metre) lies in `shape` placed by `xf`, boundary included: points
/// at most `tolerance` (metre, finite, >= 0) outside still count (for a polygon: at most
/// `tolerance` outside every edge line and outside its local bounding box). Computed in
/// double precision. Always false for edges and chains (they have no interior) and for a
/// non-finite point. With tolerance == fillTolerance(stride) this is exactly the test
/// fillShape() applies to each lattice point.
/// @throws Error(kInvalidShape) if the shape is invalid, Error(kInvalidArgument) if `xf`
///         is not finite or `tolerance` is negative or not finite.
SURGE_API bool shapeContains(const Shape& shape, const Transform& xf, Vec2 worldPoint,
                             float tolerance = kDefaultContainsTolerance);

/// Appends particle positions (world, metre) for `shape` placed by `xf` to `out`.
///
/// Filled shapes (circle, polygon): every point of the world-aligned lattice
/// {(i * stride, j * stride) : i, j integers} for which
/// shapeContains(shape, xf, p, fillTolerance(stride)) holds, i.e. inside the transformed
/// shape with the boundary included up to 1e-4 * stride. Coordinates are computed from
/// the integer indices (never accumulated). Order: row-major, j (y) ascending, then i (x)
/// ascending.
///
/// Edges and chains are stroked: each segment of length L gets
/// n = max(1, ceil(L / stride - 1e-4)) evenly spaced intervals (spacing L / n, at most
/// stride up to the same 1e-4 relative tolerance), both ends included, a vertex shared by
/// two segments emitted once and, for a loop, the first vertex not repeated. Points run
/// from the first vertex along the chain.
///
/// `stride` is the lattice spacing / maximum stroke spacing (metre, finite, > 0).
/// On error `out` is left unchanged.
/// @throws Error(kInvalidShape) if the shape is invalid; Error(kInvalidArgument) if
///         `stride` or `xf` is not finite, stride <= 0, a lattice index would exceed
///         kMaxLatticeIndex, or more than kMaxFillPoints points would be produced.
SURGE_API void fillShape(const Shape& shape, const Transform& xf, float stride, std::vector<Vec2>& out);

}  // namespace surge
