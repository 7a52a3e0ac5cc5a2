// Scripted kinematic bodies ("motion" of a body, docs/scene-format.md): the expressions of t
// set the body's velocities before each step (checked against the expression at the step's
// start time), components left out stay as they are, the body moves by the integral, and
// every refusal has its "FILE: PATH: problem" message, at load or at the step that fails.
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scene_file.h"
#include "scene_text.h"

namespace surge::scenes {
namespace {

using testing::errorOf;
using testing::scene;

// One body of `type` with `fields` (JSON members) and a small box fixture.
std::string bodyScene(const std::string& type, const std::string& fields, const std::string& top = "") {
  return scene(top + R"("bodies": [{"type": ")" + type + "\", " + fields +
               R"(, "fixtures": [{"shape": {"type": "box", "halfWidth": 0.2, "halfHeight": 0.2}}]}])");
}

TEST(SceneMotion, ExpressionsOfTheStepStartTimeDriveTheBody) {
  LoadedScene s = parseScene(bodyScene("kinematic", R"J("position": [1, 2],
      "motion": {"linearVelocity": ["A * sin(w * t)", "t - 1"], "angularVelocity": "0.5 + t^2"})J",
                                       R"("parameters": {"A": 2}, "derived": {"w": "3 * _pi"}, )"),
                             "t.json");
  ASSERT_EQ(s.motions.size(), 1u);
  b2Body* body = s.world->GetBodyList();
  EXPECT_EQ(s.motions[0].body, body);
  EXPECT_EQ(s.motions[0].linearX->text(), "A * sin(w * t)");
  double x = 1.0, y = 2.0, angle = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double t = s.particles->time();
    s.step();
    const double vx = 2.0 * std::sin(3.0 * std::acos(-1.0) * t), vy = t - 1.0, omega = 0.5 + t * t;
    EXPECT_FLOAT_EQ(body->GetLinearVelocity().x, static_cast<float>(vx)) << "step " << k;
    EXPECT_FLOAT_EQ(body->GetLinearVelocity().y, static_cast<float>(vy)) << "step " << k;
    EXPECT_FLOAT_EQ(body->GetAngularVelocity(), static_cast<float>(omega)) << "step " << k;
    x += vx * s.dt, y += vy * s.dt, angle += omega * s.dt;
  }
  // The body moved by the integral of its velocities.
  EXPECT_NEAR(body->GetPosition().x, x, 1e-4);
  EXPECT_NEAR(body->GetPosition().y, y, 1e-4);
  EXPECT_NEAR(body->GetAngle(), angle, 1e-4);
}

TEST(SceneMotion, NumbersAndComponentsLeftOut) {
  // Only the angular velocity is scripted: the linear one stays as the body's own.
  LoadedScene s = parseScene(
      bodyScene("kinematic", R"("linearVelocity": [0.5, 0.25], "motion": {"angularVelocity": -1.5})"), "t.json");
  const b2Body* body = s.world->GetBodyList();
  for (int k = 0; k < 5; ++k) s.step();
  EXPECT_EQ(body->GetLinearVelocity().x, 0.5f);
  EXPECT_EQ(body->GetLinearVelocity().y, 0.25f);
  EXPECT_EQ(body->GetAngularVelocity(), -1.5f);

  // Only the linear one, as numbers: the angular velocity stays as the body's own.
  s = parseScene(bodyScene("kinematic", R"("angularVelocity": 0.75, "motion": {"linearVelocity": [1.5, -0.25]})"),
                 "t.json");
  for (int k = 0; k < 5; ++k) s.step();
  EXPECT_EQ(s.world->GetBodyList()->GetLinearVelocity().x, 1.5f);
  EXPECT_EQ(s.world->GetBodyList()->GetLinearVelocity().y, -0.25f);
  EXPECT_EQ(s.world->GetBodyList()->GetAngularVelocity(), 0.75f);
  ASSERT_EQ(s.motions.size(), 1u);
  EXPECT_FALSE(s.motions[0].angular.has_value());

  // An empty motion changes nothing; bodies without one have no entry.
  s = parseScene(bodyScene("kinematic", R"("linearVelocity": [2, 0], "motion": {})"), "t.json");
  s.step();
  EXPECT_EQ(s.world->GetBodyList()->GetLinearVelocity().x, 2.0f);
  EXPECT_EQ(parseScene(bodyScene("kinematic", R"("position": [0, 0])"), "t.json").motions.size(), 0u);
}

TEST(SceneMotion, AKinematicPaddlePushesTheWater) {
  // The motion reaches the bridge: a paddle moving right through a water block gives the
  // water momentum to the right; the same scene with a resting paddle does not.
  const auto momentumX = [](const std::string& vx) {
    LoadedScene s = parseScene(
        bodyScene("kinematic", R"("position": [-0.45, 0.3], "motion": {"linearVelocity": [")" + vx + R"(", 0]})",
                  R"("world": {"gravity": [0, 0], "particleIterations": 2}, "particleSystem": {"radius": 0.05},
                     "groups": [{"shape": {"type": "box", "halfWidth": 0.3, "halfHeight": 0.3, "center": [0.2, 0.3]}}], )"),
        "t.json");
    for (int k = 0; k < 20; ++k) s.step();
    double sum = 0.0;
    for (float v : s.particles->velocityX()) sum += v;
    return sum;
  };
  const double resting = momentumX("0");
  EXPECT_GT(momentumX("min(t, 0.1) * 20"), resting + 20.0);  // 2 m/s from t = 0.1 s.
}

TEST(SceneMotion, OnlyKinematicBodiesMayHaveOne) {
  EXPECT_EQ(errorOf(bodyScene("dynamic", R"("motion": {"angularVelocity": "t"})")),
            "t.json: bodies[0].motion: only a kinematic body can have a motion (this body is dynamic)");
  EXPECT_EQ(errorOf(bodyScene("static", R"("motion": {"angularVelocity": 1})")),
            "t.json: bodies[0].motion: only a kinematic body can have a motion (this body is static)");
  EXPECT_EQ(errorOf(scene(R"("bodies": [{"motion": {}}])")),
            "t.json: bodies[0].motion: only a kinematic body can have a motion (this body is static)");
}

TEST(SceneMotion, Refusals) {
  const auto motion = [](const std::string& m, const std::string& top = "") {
    return errorOf(bodyScene("kinematic", R"("motion": )" + m, top));
  };
  EXPECT_EQ(motion("[]"), "t.json: bodies[0].motion: must be an object, not an array");
  EXPECT_EQ(motion(R"({"velocity": [1, 0]})"), "t.json: bodies[0].motion.velocity: unknown field");
  EXPECT_EQ(motion(R"({"linearVelocity": "t"})"),
            "t.json: bodies[0].motion.linearVelocity: must be an array [x, y], not a string");
  EXPECT_EQ(motion(R"({"linearVelocity": ["t"]})"),
            "t.json: bodies[0].motion.linearVelocity: must have 2 elements [x, y], not 1");
  EXPECT_EQ(motion(R"({"linearVelocity": ["t", true]})"),
            "t.json: bodies[0].motion.linearVelocity[1]: must be a number or an expression string, not a boolean");
  const std::string unknown = motion(R"J({"angularVelocity": "sin(q * t)"})J");
  EXPECT_EQ(unknown.rfind("t.json: bodies[0].motion.angularVelocity: bad expression \"sin(q * t)\": ", 0), 0u)
      << unknown;
  const std::string syntax = motion(R"({"linearVelocity": [0, "(1 + t"]})");
  EXPECT_EQ(syntax.rfind("t.json: bodies[0].motion.linearVelocity[1]: bad expression \"(1 + t\": ", 0), 0u) << syntax;
  EXPECT_EQ(motion(R"({"angularVelocity": "t = 1"})"),
            "t.json: bodies[0].motion.angularVelocity: bad expression \"t = 1\": assignments are not allowed");
  EXPECT_EQ(motion(R"({"linearVelocity": ["1 / t", 0]})"),
            "t.json: bodies[0].motion.linearVelocity[0]: bad expression \"1 / t\": at t = 0: the value inf is not "
            "finite");
  EXPECT_EQ(motion(R"({"angularVelocity": "1e39 + t"})"),
            "t.json: bodies[0].motion.angularVelocity: bad expression \"1e39 + t\": at t = 0: the value 1e+39 is out "
            "of the float range");
  EXPECT_EQ(motion(R"({"angularVelocity": "t"})", R"("parameters": {"t": 1}, )"),
            "t.json: bodies[0].motion: \"t\" is the time in motion expressions: the scene must not define a "
            "parameter or derived name \"t\"");
  EXPECT_EQ(motion(R"({"angularVelocity": 1})", R"("derived": {"t": 1}, )"),
            "t.json: bodies[0].motion: \"t\" is the time in motion expressions: the scene must not define a "
            "parameter or derived name \"t\"");
  // Without a motion, "t" is an ordinary name.
  EXPECT_EQ(errorOf(bodyScene("kinematic", R"("position": ["t", 0])", R"("parameters": {"t": 1}, )")), "no error");
}

TEST(SceneMotion, AValueThatStopsBeingFiniteFailsItsStepAndChangesNothing) {
  LoadedScene s = parseScene(bodyScene("kinematic", R"J("motion": {"angularVelocity": "sqrt(0.1 - t)"})J"), "t.json");
  for (int k = 0; k < 6; ++k) s.step();  // Starting at t = 0 .. 5/60.
  const b2Body* body = s.world->GetBodyList();
  const double time = s.particles->time();  // 6 x float(1/60), just above 0.1.
  const float angle = body->GetAngle();
  ASSERT_GT(angle, 0.0f);
  try {
    s.step();
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()),
              "t.json: bodies[0].motion.angularVelocity: bad expression \"sqrt(0.1 - t)\": at t = 0.100000005: the "
              "value nan is not finite");
  }
  EXPECT_EQ(s.particles->time(), time) << "a failing step does not step";
  EXPECT_EQ(body->GetAngle(), angle);
}

}  // namespace
}  // namespace surge::scenes
