#pragma once
// surge_shape to the shapes Surge and Box2D use. Every check runs before Box2D sees the
// shape: the Debian libbox2d keeps its asserts, and an assert would abort the caller.

#include <box2d/b2_body.h>
#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_polygon_shape.h>

#include <string>

#include "surge/shapes.h"
#include "surge/surge.h"

namespace surge::capi {

/// A particle shape (groups, destroying in a region); refusals name `argument`
/// ("def.shape.radius: ...").
Shape toParticleShape(const surge_shape* shape, const std::string& argument);

/// A Box2D shape for a fixture, built only from input Box2D accepts without asserting.
class FixtureShape {
 public:
  /// Checks `shape` and builds it; refusals (INVALID_SHAPE, INVALID_ARGUMENT) name `argument`.
  FixtureShape(const surge_shape* shape, const std::string& argument);
  FixtureShape(const FixtureShape&) = delete;
  FixtureShape& operator=(const FixtureShape&) = delete;
  const b2Shape& shape() const { return *shape_; }

 private:
  b2PolygonShape polygon_;
  b2CircleShape circle_;
  b2EdgeShape edge_;
  b2ChainShape chain_;
  const b2Shape* shape_ = nullptr;
};

/// Refuses (INVALID_SHAPE, naming `argument`) a fixture change after which Box2D's
/// b2Body::ResetMassData would assert: a dynamic body's rotational inertia about its centre
/// of mass not positive after rounding. `added` (density `density`) is about to be attached,
/// `removed` about to be destroyed; either may be null.
void requireMassResettable(const b2Body& body, const b2Shape* added, float density, const b2Fixture* removed,
                           const std::string& argument);

}  // namespace surge::capi
