#pragma once
// A validated filled shape placed in the world with a tolerance: the single inside test
// shared by shapeContains and fillShape, plus the analytic row intervals fillShape uses to
// avoid testing every lattice point.

#include "shape_frame.h"
#include "surge/math.h"
#include "surge/shapes.h"

namespace surge::detail {

class Region {
 public:
  /// `shape` must be a validated circle or polygon and outlive the Region.
  Region(const Shape& shape, const Transform& xf, double tol);

  /// The inside test, world point in double.
  bool contains(double wx, double wy) const;

  /// World bounding box of every point contains() can accept (approximately; callers add
  /// one lattice step of slack).
  void worldBounds(double& minX, double& maxX, double& minY, double& maxY) const;

  /// The x interval of the horizontal world line at `wy` inside the region (up to
  /// rounding; contains() has the final word). Empty when xLo > xHi.
  void rowInterval(double wy, double& xLo, double& xHi) const;

 private:
  const Shape& shape_;
  Frame frame_;
  double tol_;
  bool circle_;
  double rt_ = 0, wcx_ = 0, wcy_ = 0;                 // circle: radius + tol, world centre
  double minX_ = 0, maxX_ = 0, minY_ = 0, maxY_ = 0;  // polygon: local box grown by tol
};

}  // namespace surge::detail
