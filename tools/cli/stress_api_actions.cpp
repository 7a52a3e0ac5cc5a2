#include "stress_api_actions.h"

#include <box2d/box2d.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "surge/error.h"
#include "surge/limits.h"
#include "surge/particle_system.h"

namespace surge::cli {
namespace {

// `call` must throw surge::Error (with `code`, unless kAnyCode); anything else is the failure.
constexpr int kAnyCode = -1;

template <class Call>
void expectRefused(ApiActionTally& tally, const std::string& what, int code, Call call) {
  ++tally.calls;
  std::string failure;
  try {
    call();
    failure = what + " was accepted";
  } catch (const Error& e) {
    if (code == kAnyCode || static_cast<int>(e.code()) == code) {
      ++tally.refused;
      return;
    }
    failure = what + " was refused with another code: " + e.what();
  } catch (const std::exception& e) {
    failure = what + " threw something other than surge::Error: " + e.what();
  }
  if (tally.failure.empty()) tally.failure = failure;
}

ParticleDef particleAt(Vec2 position, Vec2 velocity = {}, GroupHandle group = {}) {
  ParticleDef d;
  d.position = position, d.velocity = velocity, d.group = group;
  return d;
}

ParticleBatchDef batchAt(std::span<const Vec2> positions) {
  ParticleBatchDef b;
  b.positions = positions;
  return b;
}

ParticleGroupDef groupAt(const Shape& shape, Vec2 position) {
  ParticleGroupDef g;
  g.shape = &shape, g.position = position;
  return g;
}

// Inside the stress tank (tools/scenes/stress/tank.json: a 4 x 3 m box), above the water.
Vec2 inAir(float u, float v) { return {0.2f + 3.6f * u, 2.0f + 0.8f * v}; }

void nanEverywhere(scenes::LoadedScene& scene, long step, ApiActionTally& tally) {
  ParticleSystem& p = *scene.particles;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float values[] = {std::numeric_limits<float>::quiet_NaN(), kInf, -kInf, 3e38f};
  const float bad = values[step % 4];
  const bool finite = std::isfinite(bad);
  const ParticleHandle live = p.handleAt(0);
  const Vec2 livePosition = p.position(live);
  const std::uint32_t count = p.particleCount();
  const ParticleSystemDef def = p.def();
  const int invalid = static_cast<int>(ErrorCode::kInvalidArgument);

  expectRefused(tally, "createParticle(position)", invalid, [&] { p.createParticle(particleAt({bad, 1.0f})); });
  expectRefused(tally, "createParticle(velocity)", invalid, [&] { p.createParticle(particleAt(inAir(0.5f, 0.5f), {0.0f, bad})); });
  const Vec2 batch[] = {inAir(0.5f, 0.5f), {bad, bad}};
  expectRefused(tally, "createParticles", invalid, [&] { p.createParticles(batchAt(batch)); });
  const Shape box = Shape::box(0.1f, 0.1f);
  expectRefused(tally, "createGroup(position)", invalid,
                [&] { p.createGroup(groupAt(box, {bad, 1.0f})); });
  expectRefused(tally, "createGroup(angularVelocity)", invalid,
                [&] {
                  ParticleGroupDef g = groupAt(box, inAir(0.5f, 0.5f));
                  g.angularVelocity = bad;
                  p.createGroup(g);
                });
  expectRefused(tally, "createGroup(strength)", invalid,
                [&] {
                  ParticleGroupDef g = groupAt(box, inAir(0.5f, 0.5f));
                  g.strength = bad;
                  p.createGroup(g);
                });
  expectRefused(tally, "Shape::circle", kAnyCode, [&] { p.createGroup(groupAt(Shape::circle({}, bad), inAir(0.5f, 0.5f))); });
  expectRefused(tally, "setPosition", invalid, [&] { p.setPosition(live, {bad, 0.0f}); });
  expectRefused(tally, "setVelocity", invalid, [&] { p.setVelocity(live, {0.0f, bad}); });
  expectRefused(tally, "applyForce", invalid, [&] { p.applyForce(live, {bad, 0.0f}); });
  expectRefused(tally, "applyLinearImpulse", invalid, [&] { p.applyLinearImpulse(live, {0.0f, bad}); });
  expectRefused(tally, "setGravity", invalid, [&] { p.setGravity({0.0f, bad}); });
  expectRefused(tally, "setGravityScale", invalid, [&] { p.setGravityScale(bad); });
  expectRefused(tally, "setRadius", invalid, [&] { p.setRadius(bad); });
  expectRefused(tally, "setDamping", invalid, [&] { p.setDamping(bad); });
  expectRefused(tally, "ParticleSystem::step", invalid, [&] { p.step(bad, 3); });
  expectRefused(tally, "Bridge::step", invalid,
                [&] { scene.bridge->step(bad, scene.velocityIterations, scene.positionIterations, 3); });
  if (!finite) {  // A huge finite transform is allowed: it holds no particle.
    expectRefused(tally, "destroyParticlesInShape", invalid,
                  [&] { p.destroyParticlesInShape(box, Transform{{bad, 0.0f}, 0.0f}); });
  }
  // Refusals change nothing.
  const ParticleSystemDef after = p.def();
  if (p.particleCount() != count || p.position(live).x != livePosition.x || p.position(live).y != livePosition.y ||
      after.radius != def.radius || after.gravity.y != def.gravity.y || after.gravityScale != def.gravityScale ||
      after.dampingStrength != def.dampingStrength) {
    if (tally.failure.empty()) tally.failure = "a refused call changed the system";
  }
}

struct StaleHandles {
  ParticleHandle particle;
  GroupHandle group;
};

void staleHandles(StaleHandles& held, scenes::LoadedScene& scene, long step, ApiActionTally& tally) {
  ParticleSystem& p = *scene.particles;
  const int invalidHandle = static_cast<int>(ErrorCode::kInvalidHandle);
  const Shape box = Shape::box(0.1f, 0.1f);
  switch (step % 3) {
    case 0:
      held.particle = p.createParticle(particleAt(inAir(0.3f, 0.5f)));
      held.group = p.createGroup(groupAt(box, inAir(0.7f, 0.5f)));
      break;
    case 1:
      p.destroyParticle(held.particle);
      p.destroyGroup(held.group);
      break;
    default: {  // A step has removed them: every use is refused.
      const ParticleHandle stale = held.particle, madeUp{0xFFFFFFF0u, 7u};
      for (const ParticleHandle h : {stale, madeUp}) {
        expectRefused(tally, "position", invalidHandle, [&] { p.position(h); });
        expectRefused(tally, "velocity", invalidHandle, [&] { p.velocity(h); });
        expectRefused(tally, "setPosition", invalidHandle, [&] { p.setPosition(h, inAir(0.5f, 0.5f)); });
        expectRefused(tally, "setVelocity", invalidHandle, [&] { p.setVelocity(h, {0.0f, 0.0f}); });
        expectRefused(tally, "setFlags", invalidHandle, [&] { p.setFlags(h, 0); });
        expectRefused(tally, "lifetime", invalidHandle, [&] { p.lifetime(h); });
        expectRefused(tally, "destroyParticle", invalidHandle, [&] { p.destroyParticle(h); });
        if (p.isValid(h) && tally.failure.empty()) tally.failure = "isValid is true for a stale handle";
      }
      for (const GroupHandle g : {held.group, GroupHandle{0xFFFFFFF0u, 7u}}) {
        expectRefused(tally, "groupInfo", invalidHandle, [&] { p.groupInfo(g); });
        expectRefused(tally, "groupParticles", invalidHandle, [&] { p.groupParticles(g); });
        expectRefused(tally, "destroyGroup", invalidHandle, [&] { p.destroyGroup(g); });
        expectRefused(tally, "createParticle(group)", invalidHandle,
                      [&] { p.createParticle(particleAt(inAir(0.5f, 0.5f), {}, g)); });
      }
    }
  }
}

// 10,000 particles and a group made and destroyed: 20,002 calls before each step.
constexpr int kChurnColumns = 125, kChurnRows = 80;

void churn(std::vector<ParticleHandle>& handles, scenes::LoadedScene& scene, ApiActionTally& tally) {
  ParticleSystem& p = *scene.particles;
  std::vector<Vec2> positions;
  positions.reserve(kChurnColumns * kChurnRows);
  for (int r = 0; r < kChurnRows; ++r)
    for (int c = 0; c < kChurnColumns; ++c)
      positions.push_back(inAir((c + 0.5f) / kChurnColumns, (r + 0.5f) / kChurnRows));
  handles.resize(positions.size());
  const std::uint32_t before = p.particleCount();
  p.createParticles(batchAt(positions), handles);
  for (const ParticleHandle h : handles) p.destroyParticle(h);
  const Shape box = Shape::box(0.2f, 0.1f);
  p.destroyGroup(p.createGroup(groupAt(box, inAir(0.5f, 0.5f))));
  tally.calls += 2 * handles.size() + 2;
  // Destroyed particles stay, flagged, until the step removes them first thing.
  if (p.particleCount() != before + handles.size() && tally.failure.empty())
    tally.failure = "particles destroyed between steps were not kept until the step";
}

void threadsAndRadius(float baseRadius, scenes::LoadedScene& scene, long step, ApiActionTally& tally) {
  ParticleSystem& p = *scene.particles;
  p.setThreadCount(static_cast<std::int32_t>(1 + step % 3));
  p.setRadius(baseRadius * (1.0f + 0.05f * std::sin(0.7f * static_cast<float>(step))));
  tally.calls += 2;
}

void destroyInUse(GroupHandle& solid, scenes::LoadedScene& scene, long step, ApiActionTally& tally) {
  ParticleSystem& p = *scene.particles;
  b2World& world = *scene.world;
  if (step % 20 == 0) {
    // A solid elastic block in the water, where the flow presses on it.
    const Shape box = Shape::box(0.2f, 0.2f);
    ParticleGroupDef g = groupAt(box, {1.0f, 0.9f});
    g.flags = kElasticParticle, g.groupFlags = kSolidParticleGroup;
    solid = p.createGroup(g);
    ++tally.calls;
  } else if (step % 20 == 5) {
    p.destroyGroup(solid);
    ++tally.calls;
  } else if (step % 20 == 10) {
    // The dynamic body the water pushes, destroyed and made again where it was.
    for (b2Body* body = world.GetBodyList(); body != nullptr; body = body->GetNext()) {
      if (body->GetType() != b2_dynamicBody || body->GetFixtureList() == nullptr) continue;
      b2BodyDef def;
      def.type = b2_dynamicBody;
      def.position = body->GetPosition();
      def.angle = body->GetAngle();
      b2PolygonShape shape;
      shape.SetAsBox(0.15f, 0.15f);
      const float density = body->GetFixtureList()->GetDensity();
      world.DestroyBody(body);
      world.CreateBody(&def)->CreateFixture(&shape, density);
      tally.calls += 2;
      break;
    }
  }
}

}  // namespace

ApiAction apiAction(const std::string& name) {
  if (name == "nan_everywhere") return nanEverywhere;
  if (name == "stale_handles") {
    auto held = std::make_shared<StaleHandles>();
    return [held](scenes::LoadedScene& s, long k, ApiActionTally& t) { staleHandles(*held, s, k, t); };
  }
  if (name == "churn") {
    auto handles = std::make_shared<std::vector<ParticleHandle>>();
    return [handles](scenes::LoadedScene& s, long, ApiActionTally& t) { churn(*handles, s, t); };
  }
  if (name == "threads_and_radius") {
    auto baseRadius = std::make_shared<float>(0.0f);
    return [baseRadius](scenes::LoadedScene& s, long k, ApiActionTally& t) {
      if (k == 0) *baseRadius = s.particles->def().radius;
      threadsAndRadius(*baseRadius, s, k, t);
    };
  }
  if (name == "destroy_in_use") {
    auto solid = std::make_shared<GroupHandle>();
    return [solid](scenes::LoadedScene& s, long k, ApiActionTally& t) { destroyInUse(*solid, s, k, t); };
  }
  throw std::runtime_error("unknown api action '" + name +
                           "' (nan_everywhere, stale_handles, churn, threads_and_radius, destroy_in_use)");
}

}  // namespace surge::cli
