// Scripted kinematic bodies: expressions of t (muparser, through detail::Expressions).
#include "motion.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "scene_file.h"
#include "scene_reader.h"

namespace surge::scenes {
namespace {

std::string number(double value) {
  if (std::isnan(value)) return "nan";  // printf writes "-nan" for the sign bit set by e.g. sqrt(-1).
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

}  // namespace

struct TimeExpression::Impl {
  detail::Expressions expressions;
  std::string text;
};

TimeExpression::TimeExpression(std::string text, const std::map<std::string, double>& names)
    : impl_(std::make_unique<Impl>()) {
  for (const auto& [name, value] : names) impl_->expressions.define(name, value);
  impl_->expressions.define("t", 0.0);
  impl_->text = std::move(text);
  (void)(*this)(0.0);
}

TimeExpression::~TimeExpression() = default;
TimeExpression::TimeExpression(TimeExpression&&) noexcept = default;
TimeExpression& TimeExpression::operator=(TimeExpression&&) noexcept = default;

const std::string& TimeExpression::text() const { return impl_->text; }

bool TimeExpression::usesTime() const { return impl_->expressions.uses(impl_->text, "t"); }

double TimeExpression::operator()(double t) const {
  impl_->expressions.define("t", t);
  const double value = impl_->expressions.evaluate(impl_->text, /*requireFinite=*/false);
  if (!std::isfinite(value))
    throw std::runtime_error("at t = " + number(t) + ": the value " + number(value) + " is not finite");
  return value;
}

namespace {

float valueAt(const BodyMotion& motion, const TimeExpression& expression, const char* field, double t) {
  const auto fail = [&](const std::string& problem) {
    throw SceneError(motion.where + "." + field + ": bad expression \"" + expression.text() + "\": " + problem);
  };
  double value = 0.0;
  try {
    value = expression(t);
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  if (std::abs(value) > static_cast<double>(std::numeric_limits<float>::max()))
    fail("at t = " + number(t) + ": the value " + number(value) + " is out of the float range");
  return static_cast<float>(value);
}

}  // namespace

MotionVelocity evaluateMotion(const BodyMotion& motion, double t) {
  MotionVelocity v;
  if (motion.linearX && motion.linearY) {
    v.hasLinear = true;
    v.linear.x = valueAt(motion, *motion.linearX, "linearVelocity[0]", t);
    v.linear.y = valueAt(motion, *motion.linearY, "linearVelocity[1]", t);
  }
  if (motion.angular) {
    v.hasAngular = true;
    v.angular = valueAt(motion, *motion.angular, "angularVelocity", t);
  }
  return v;
}

void applyMotion(const BodyMotion& motion, const MotionVelocity& velocity) {
  if (velocity.hasLinear) motion.body->SetLinearVelocity(velocity.linear);
  if (velocity.hasAngular) motion.body->SetAngularVelocity(velocity.angular);
}

}  // namespace surge::scenes
