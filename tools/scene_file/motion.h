#pragma once
/// @file motion.h
/// Scripted kinematic bodies of scene files ("motion" of a body, docs/scene-format.md):
/// linear and angular velocity as muparser expressions of the time t, set on the body
/// before every Box2D step.

#include <box2d/b2_body.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

namespace surge::scenes {

/// An expression of the time `t` (unit: second) over fixed named values (the scene's
/// parameters and derived names), in the scene format's muparser syntax.
class TimeExpression {
 public:
  /// Checks the expression by evaluating it at t = 0. Throws std::runtime_error with the
  /// problem (muparser's message, an assignment, several results, a non-finite value),
  /// which then starts with "at t = 0: " for a non-finite value.
  TimeExpression(std::string text, const std::map<std::string, double>& names);
  ~TimeExpression();
  TimeExpression(TimeExpression&&) noexcept;
  TimeExpression& operator=(TimeExpression&&) noexcept;

  const std::string& text() const;
  /// Whether the expression uses t (false for a constant one such as "A * omega").
  bool usesTime() const;
  /// The value at time t; throws std::runtime_error ("at t = T: the value inf is not finite").
  double operator()(double t) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A kinematic body's scripted velocity. A component without an expression is left as it is.
struct BodyMotion {
  b2Body* body = nullptr;                          ///< Owned by the scene's world.
  std::string where;                               ///< "FILE: bodies[I].motion", the prefix of run-time messages.
  std::optional<TimeExpression> linearX, linearY;  ///< Both or neither (unit: m/s).
  std::optional<TimeExpression> angular;           ///< unit: rad/s.
};

/// A motion's velocities at one time.
struct MotionVelocity {
  bool hasLinear = false, hasAngular = false;
  b2Vec2 linear{0.0f, 0.0f};  ///< unit: m/s.
  float angular = 0.0f;       ///< unit: rad/s.
};

/// The motion's velocities at time `t`. Throws SceneError "FILE: bodies[I].motion.FIELD: bad
/// expression "...": at t = T: ..." if a value is not finite or beyond the float range.
MotionVelocity evaluateMotion(const BodyMotion& motion, double t);

/// Sets the body's scripted velocities (SetLinearVelocity, SetAngularVelocity).
void applyMotion(const BodyMotion& motion, const MotionVelocity& velocity);

}  // namespace surge::scenes
