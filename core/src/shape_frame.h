#pragma once
// The rigid frame a Transform places a shape in, evaluated in double.

#include <cmath>

#include "surge/math.h"

namespace surge::detail {

// Rigid transform evaluated in double (cos/sin of the float angle in double), so all
// containment decisions use one accurate, consistent frame.
struct Frame {
  double c, s, tx, ty;
  explicit Frame(const Transform& xf)
      : c(std::cos(static_cast<double>(xf.angle))),
        s(std::sin(static_cast<double>(xf.angle))),
        tx(xf.position.x),
        ty(xf.position.y) {}
  void toWorld(double lx, double ly, double& wx, double& wy) const {
    wx = c * lx - s * ly + tx;
    wy = s * lx + c * ly + ty;
  }
  void toLocal(double wx, double wy, double& lx, double& ly) const {
    const double dx = wx - tx, dy = wy - ty;
    lx = c * dx + s * dy;
    ly = -s * dx + c * dy;
  }
};

}  // namespace surge::detail
