// Particle emitters of scene files ("emitters", docs/scene-format.md): every field reaches
// the emitter and its particles; counts follow floor(rate * active time); start, stop and
// maxCount are respected; points lie in the area on a fixed sequence; runs agree bit for bit
// (repeated, 1 and 2 threads); every refusal has its "FILE: PATH: problem" message.
#include "emitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "scene_file.h"
#include "scene_text.h"
#include "state_hash.h"

namespace surge::scenes {
namespace {

using testing::errorOf;
using testing::scene;

// A scene of just `emitters` (JSON array text), no gravity so positions stay put, dt 1/60.
std::string emitterScene(const std::string& emitters, const std::string& more = "") {
  return scene(R"("world": {"gravity": [0, 0], "dt": "1/60", "particleIterations": 1},
                  "particleSystem": {"radius": 0.05)" +
               more + R"(}, "emitters": )" + emitters);
}

void stepUntil(LoadedScene& s, int steps) {
  for (int k = 0; k < steps; ++k) s.step();
}

// ---- Parsing ---------------------------------------------------------------------------

TEST(EmitterParse, EveryFieldReachesTheEmitter) {
  const LoadedScene s = parseScene(scene(R"("parameters": {"r": 40},
    "emitters": [
      {"position": [1, 2], "shape": {"type": "box", "halfWidth": 0.3, "halfHeight": 0.1, "center": [0.5, -0.5],
                                     "angle": 0.25},
       "velocity": [3, -4], "rate": "2 * r", "flags": ["water", "viscous"], "color": [1, 2, 3, 4],
       "lifetime": 1.5, "start": 0.5, "stop": 2.5},
      {"position": [-1, 0], "shape": {"type": "circle", "radius": 0.4, "center": [0.1, 0.2]}, "rate": 10}
    ])"),
                                   "t.json");
  ASSERT_EQ(s.emitters.size(), 2u);
  const EmitterDef& a = s.emitters[0].def();
  EXPECT_EQ(a.position, (Vec2{1, 2}));
  EXPECT_EQ(a.area, EmitterDef::Area::kBox);
  EXPECT_EQ(a.center, (Vec2{0.5f, -0.5f}));
  EXPECT_FLOAT_EQ(a.halfWidth, 0.3f);
  EXPECT_FLOAT_EQ(a.halfHeight, 0.1f);
  EXPECT_FLOAT_EQ(a.angle, 0.25f);
  EXPECT_EQ(a.velocity, (Vec2{3, -4}));
  EXPECT_EQ(a.rate, 80.0);
  EXPECT_EQ(a.flags, kViscousParticle);
  EXPECT_EQ(a.color, (Color{1, 2, 3, 4}));
  EXPECT_FLOAT_EQ(a.lifetime, 1.5f);
  EXPECT_EQ(a.start, 0.5);
  EXPECT_EQ(a.stop, 2.5);

  // Defaults.
  const EmitterDef& b = s.emitters[1].def();
  EXPECT_EQ(b.area, EmitterDef::Area::kCircle);
  EXPECT_FLOAT_EQ(b.radius, 0.4f);
  EXPECT_EQ(b.center, (Vec2{0.1f, 0.2f}));
  EXPECT_EQ(b.velocity, (Vec2{0, 0}));
  EXPECT_EQ(b.flags, 0u);
  EXPECT_EQ(b.color, (Color{}));
  EXPECT_EQ(b.lifetime, 0.0f);
  EXPECT_EQ(b.start, 0.0);
  EXPECT_TRUE(std::isinf(b.stop));
  EXPECT_EQ(s.emitters[0].emitted(), 0u);
  EXPECT_EQ(s.particles->particleCount(), 0u) << "emitters emit when stepped, not at load";
}

TEST(EmitterParse, Refusals) {
  const std::string box = R"("shape": {"type": "box", "halfWidth": 0.1, "halfHeight": 0.1})";
  const auto one = [&](const std::string& fields) { return scene(R"("emitters": [{)" + fields + "}]"); };
  EXPECT_EQ(errorOf(scene(R"("emitters": {})")), "t.json: emitters: must be an array, not an object");
  EXPECT_EQ(errorOf(scene(R"("emitters": [3])")), "t.json: emitters[0]: must be an object, not a number");
  EXPECT_EQ(errorOf(one(box + R"(, "rate": 1)")), "t.json: emitters[0].position: missing required field");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1)")), "t.json: emitters[0].shape: missing required field");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], )" + box)), "t.json: emitters[0].rate: missing required field");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "speed": 2, )" + box)),
            "t.json: emitters[0].speed: unknown field");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 0, )" + box)), "t.json: emitters[0].rate: must be > 0");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": -5, )" + box)), "t.json: emitters[0].rate: must be > 0");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 2e9, )" + box)),
            "t.json: emitters[0].rate: must be at most 1e9 particles per second, not 2e+09");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": "q", )" + box))
                .rfind("t.json: emitters[0].rate: bad expression \"q\": ", 0),
            0u);
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "start": -1, )" + box)),
            "t.json: emitters[0].start: must be >= 0");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "start": 2, "stop": 2, )" + box)),
            "t.json: emitters[0].stop: must be later than start");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "stop": 0, )" + box)),
            "t.json: emitters[0].stop: must be later than start");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "lifetime": -1, )" + box)),
            "t.json: emitters[0].lifetime: must be >= 0");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "velocity": [1], )" + box)),
            "t.json: emitters[0].velocity: must have 2 elements [x, y], not 1");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "color": [1, 2, 3, 300], )" + box)),
            "t.json: emitters[0].color[3]: must be in [0, 255], not 300");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "flags": ["wet"], )" + box))
                .rfind("t.json: emitters[0].flags[0]: unknown particle flag \"wet\" (valid: water, ", 0),
            0u);
  // The area: a box or a circle, checked as a SHAPE.
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1,
                          "shape": {"type": "polygon", "vertices": [[0, 0], [1, 0], [0, 1]]})")),
            "t.json: emitters[0].shape.type: an emitter's area is a box or a circle, not \"polygon\"");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "shape": {"type": "edge", "vertices": [[0, 0], [1, 0]]})")),
            "t.json: emitters[0].shape.type: an emitter's area is a box or a circle, not \"edge\"");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "shape": {"type": "circle", "radius": 0})")),
            "t.json: emitters[0].shape.radius: must be > 0");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "shape": {"type": "circle", "radius": 1, "halfWidth": 1})")),
            "t.json: emitters[0].shape.halfWidth: unknown field");
  EXPECT_EQ(errorOf(one(R"("position": [0, 0], "rate": 1, "shape": {"type": "box", "halfWidth": 1})")),
            "t.json: emitters[0].shape.halfHeight: missing required field");
}

// ---- The sequence and the counts -------------------------------------------------------

TEST(EmitterSequence, PointsFillTheBoxAndTheCircle) {
  EmitterDef box;
  box.position = {2, 1};
  box.center = {0.5f, 0};
  box.halfWidth = 0.4f;
  box.halfHeight = 0.1f;
  EmitterDef circle;
  circle.area = EmitterDef::Area::kCircle;
  circle.position = {-1, -1};
  circle.radius = 0.3f;
  // Point 0 is the centre (u = v = 1/2).
  EXPECT_NEAR(emissionPoint(box, 0).x, 2.5f, 1e-6f);
  EXPECT_NEAR(emissionPoint(box, 0).y, 1.0f, 1e-6f);
  int left = 0, top = 0, inner = 0;
  std::set<std::pair<float, float>> distinct;
  for (std::uint64_t n = 0; n < 1000; ++n) {
    const Vec2 p = emissionPoint(box, n);
    EXPECT_GE(p.x, 2.1f - 1e-6f);
    EXPECT_LE(p.x, 2.9f + 1e-6f);
    EXPECT_GE(p.y, 0.9f - 1e-6f);
    EXPECT_LE(p.y, 1.1f + 1e-6f);
    left += p.x < 2.5f;
    top += p.y > 1.0f;
    distinct.insert({p.x, p.y});
    const Vec2 q = emissionPoint(circle, n);
    EXPECT_LE(std::hypot(q.x + 1.0f, q.y + 1.0f), 0.3f + 1e-6f);
    inner += std::hypot(q.x + 1.0f, q.y + 1.0f) < 0.3f / std::sqrt(2.0f);  // Half the area.
  }
  EXPECT_EQ(distinct.size(), 1000u);
  // Low discrepancy: halves of the area get half the points, within a few.
  EXPECT_NEAR(left, 500, 5);
  EXPECT_NEAR(top, 500, 5);
  EXPECT_NEAR(inner, 500, 5);

  // A rotated box: the sequence turns with it.
  EmitterDef turned = box;
  turned.angle = static_cast<float>(std::acos(-1.0) / 2);
  const Vec2 p = emissionPoint(box, 7), q = emissionPoint(turned, 7);
  EXPECT_NEAR(q.x - 2.5f, -(p.y - 1.0f), 1e-5f);
  EXPECT_NEAR(q.y - 1.0f, p.x - 2.5f, 1e-5f);
}

TEST(EmitterSequence, DueCountIsFloorOfRateTimesActiveTime) {
  EmitterDef def;
  def.rate = 90;
  EXPECT_EQ(particlesDue(def, 0.0), 0u);
  EXPECT_EQ(particlesDue(def, 1.0 / 60.0), 1u);  // 1.5
  EXPECT_EQ(particlesDue(def, 2.0 / 60.0), 3u);
  EXPECT_EQ(particlesDue(def, 2.0), 180u);
  def.rate = 60;
  EXPECT_EQ(particlesDue(def, 60 * double{1.0f / 60.0f}), 60u) << "round-off does not lose a particle";
  def.start = 0.5;
  def.stop = 1.5;
  EXPECT_EQ(particlesDue(def, 0.4), 0u);
  EXPECT_EQ(particlesDue(def, 1.0), 30u);
  EXPECT_EQ(particlesDue(def, 1.5), 60u);
  EXPECT_EQ(particlesDue(def, 100.0), 60u);
}

TEST(EmitterSequence, DueTimesAndCreationPositions) {
  EmitterDef def;
  def.halfWidth = def.halfHeight = 0.1f;
  def.rate = 4;
  def.start = 1;
  def.velocity = {2, -1};
  EXPECT_EQ(dueTime(def, 0), 1.25);
  EXPECT_EQ(dueTime(def, 3), 2.0);
  // Due exactly by its due time, not before.
  EXPECT_EQ(particlesDue(def, dueTime(def, 3)), 4u);
  EXPECT_EQ(particlesDue(def, dueTime(def, 3) - 0.01), 3u);
  // Created 0.25 s before it is due: 0.25 x velocity upstream; once due, at its point.
  const Vec2 point = emissionPoint(def, 0);
  EXPECT_FLOAT_EQ(creationPosition(def, 0, 1.0).x, point.x - 0.5f);
  EXPECT_FLOAT_EQ(creationPosition(def, 0, 1.0).y, point.y + 0.25f);
  EXPECT_EQ(creationPosition(def, 0, 1.25), point);
  EXPECT_EQ(creationPosition(def, 0, 3.0), point);
}

TEST(EmitterRun, ParticlesCarryTheEmittersFlagsColourVelocityAndLifetime) {
  ParticleSystemDef sd;
  sd.radius = 0.05f;
  ParticleSystem system(sd);
  EmitterDef def;
  def.position = {1, 1};
  def.halfWidth = 0.5f;
  def.halfHeight = 0.5f;
  def.velocity = {0.5f, -2};
  def.rate = 30;
  def.flags = kPowderParticle;
  def.color = {9, 8, 7, 6};
  def.lifetime = 2.0f;
  Emitter emitter(def);
  EXPECT_EQ(emitter.emit(system, 0.0, 0.5), 15u);
  EXPECT_EQ(emitter.emit(system, 0.5, 0.5), 0u) << "nothing more is due";
  EXPECT_EQ(emitter.emit(system, 0.5, 1.0), 15u);
  ASSERT_EQ(system.particleCount(), 30u);
  EXPECT_EQ(emitter.emitted(), 30u);
  for (std::uint32_t i = 0; i < 30; ++i) {
    // Not stepped: index order is creation order, the n-th point of the sequence, upstream
    // by velocity x (due time - creation time).
    const double now = i < 15 ? 0.0 : 0.5;
    EXPECT_EQ(system.positionX()[i], creationPosition(def, i, now).x);
    EXPECT_EQ(system.positionY()[i], creationPosition(def, i, now).y);
    EXPECT_NEAR(system.positionX()[i], emissionPoint(def, i).x - 0.5 * (dueTime(def, i) - now), 1e-5);
    EXPECT_NEAR(system.positionY()[i], emissionPoint(def, i).y + 2.0 * (dueTime(def, i) - now), 1e-5);
    EXPECT_EQ(system.velocityX()[i], 0.5f);
    EXPECT_EQ(system.velocityY()[i], -2.0f);
    EXPECT_EQ(system.flags()[i], kPowderParticle);
    EXPECT_EQ(system.colors()[i], (Color{9, 8, 7, 6}));
    EXPECT_NEAR(system.lifetime(system.handleAt(i)), 2.0f, 0.02f);
    EXPECT_LT(system.groupSlots()[i], 0);
  }
}

TEST(EmitterRun, EmitsRateTimesTimeOverSteps) {
  LoadedScene s = parseScene(emitterScene(R"([{"position": [0, 0], "rate": 90,
      "shape": {"type": "box", "halfWidth": 1, "halfHeight": 1}}])"),
                             "t.json");
  stepUntil(s, 30);  // 0.5 s
  EXPECT_NEAR(double(s.particles->particleCount()), 90 * 0.5, 1.0);
  stepUntil(s, 90);  // 2 s
  EXPECT_NEAR(double(s.particles->particleCount()), 90 * s.particles->time(), 1.0);
  EXPECT_EQ(s.emitters[0].emitted(), s.particles->particleCount());
  EXPECT_EQ(s.emitters[0].dropped(), 0u);
}

TEST(EmitterRun, StartAndStopAreRespected) {
  LoadedScene s = parseScene(emitterScene(R"([{"position": [0, 0], "rate": 60, "start": 0.5, "stop": 1.5,
      "shape": {"type": "circle", "radius": 1}}])"),
                             "t.json");
  stepUntil(s, 24);  // t = 0.4
  EXPECT_EQ(s.particles->particleCount(), 0u);
  stepUntil(s, 36);  // t = 1.0
  EXPECT_NEAR(double(s.particles->particleCount()), 30.0, 1.0);
  stepUntil(s, 30);  // t = 1.5
  EXPECT_NEAR(double(s.particles->particleCount()), 60.0, 1.0);
  const std::uint32_t atStop = s.particles->particleCount();
  stepUntil(s, 60);  // t = 2.5
  EXPECT_EQ(s.particles->particleCount(), atStop);
}

TEST(EmitterRun, AFullSystemStopsEmissionWithoutAnError) {
  LoadedScene s = parseScene(emitterScene(R"([{"position": [0, 0], "rate": 600,
      "shape": {"type": "box", "halfWidth": 2, "halfHeight": 2}}])",
                                          R"(, "maxCount": 50)"),
                             "t.json");
  EXPECT_NO_THROW(stepUntil(s, 60));
  EXPECT_EQ(s.particles->particleCount(), 50u);
  EXPECT_EQ(s.emitters[0].emitted(), 50u);
  EXPECT_NEAR(double(s.emitters[0].dropped()), 600 - 50, 1.0);
}

TEST(EmitterRun, RoomMadeByLifetimesIsFilledAgain) {
  // 60/s with a lifetime of 0.5 s under maxCount 20: full after 1/3 s, then particles expire
  // and the emitter goes on (what does not fit is dropped, not queued).
  LoadedScene s = parseScene(emitterScene(R"([{"position": [0, 0], "rate": 60, "lifetime": 0.5,
      "shape": {"type": "box", "halfWidth": 2, "halfHeight": 2}}])",
                                          R"(, "maxCount": 20)"),
                             "t.json");
  stepUntil(s, 120);
  EXPECT_GT(s.emitters[0].emitted(), 40u);  // About 20 + 40/s x 1.5 s.
  EXPECT_GT(s.emitters[0].dropped(), 0u);
  EXPECT_LE(s.particles->particleCount(), 20u);
  EXPECT_EQ(s.emitters[0].emitted() + s.emitters[0].dropped(), 120u);
}

TEST(EmitterRun, IdenticalAcrossRunsAndThreadCounts) {
  // Two emitters with gravity and a floor, so the particles interact.
  const std::string json = scene(R"("world": {"dt": "1/60", "particleIterations": 2},
    "particleSystem": {"radius": 0.05},
    "emitters": [
      {"position": [0, 1], "shape": {"type": "box", "halfWidth": 0.3, "halfHeight": 0.05}, "velocity": [1, -2],
       "rate": 300},
      {"position": [1, 1], "shape": {"type": "circle", "radius": 0.2}, "velocity": [-1, -2], "rate": 200,
       "flags": ["viscous"], "start": 0.1}],
    "bodies": [{"fixtures": [{"shape": {"type": "edge", "vertices": [[-3, 0], [3, 0]]}}]}])");
  const auto run = [&](int threads) {
    LoadedScene s = parseScene(json, "t.json", {}, threads);
    stepUntil(s, 45);
    EXPECT_GT(s.particles->particleCount(), 300u);
    return sceneStateHash(*s.particles, *s.world);
  };
  const std::uint64_t first = run(1);
  EXPECT_EQ(run(1), first);
  EXPECT_EQ(run(2), first);
}

}  // namespace
}  // namespace surge::scenes
