// surge::box2d::Bridge against physics: Archimedes (a body of half the fluid's density floats
// with its centre at the surface, a dense one sinks, a light square turns upright), linear
// and angular momentum exchanged between particles and bodies (an off-centre hit spins the
// body), a falling body slowed by the water it displaces, continuous collision for a
// fast body, no particle escaping at one-second steps (LiquidFun's confinement test) nor
// from a tank stirred by a kinematic paddle, bit-identical results on any thread count, and
// refusal of a non-finite body.
// Expected values come from physics or from the scene's own set-up, never from the code
// under test; measured figures are printed (and recorded as test properties).
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "state_compare.h"
#include "surge/box2d/bridge.h"
#include "surge/error.h"
#include "surge/particle_system.h"
#include "worker_threads.h"

namespace surge::box2d {
namespace {

constexpr float kRadius = 0.05f;
constexpr float kDiameter = 2.0f * kRadius;
constexpr float kTimeStep = 1.0f / 60.0f;
constexpr float kGravity = 10.0f;
constexpr int kParticleIterations = 3;

// A world, a particle system and the bridge joining them.
struct Scene {
  std::unique_ptr<b2World> world;
  std::unique_ptr<ParticleSystem> particles;
  std::unique_ptr<Bridge> bridge;
  b2Body* ground = nullptr;

  void step(float timeStep = kTimeStep, std::int32_t particleIterations = kParticleIterations) {
    bridge->step(timeStep, 8, 3, particleIterations);
  }
};

// Both gravities (world and particles) set to (0, -gravity).
Scene makeScene(float gravity = kGravity, float radius = kRadius, std::int32_t threads = 1) {
  Scene scene;
  scene.world = std::make_unique<b2World>(b2Vec2(0.0f, -gravity));
  b2BodyDef groundDef;
  scene.ground = scene.world->CreateBody(&groundDef);
  ParticleSystemDef def;
  def.radius = radius;
  def.gravity = {0.0f, -gravity};
  def.threadCount = threads;
  scene.particles = std::make_unique<ParticleSystem>(def);
  scene.bridge = std::make_unique<Bridge>(*scene.particles, *scene.world);
  return scene;
}

// LiquidFun's rule: every particle has mass density * (0.75 D)^2.
double particleMass(const ParticleSystem& particles) {
  const double spacing = 1.5 * static_cast<double>(particles.def().radius);
  return static_cast<double>(particles.def().density) * spacing * spacing;
}

// Water filling the world box [lo, hi] on a world-aligned lattice of pitch `stride` (0: the
// default 0.75 D).
void addWater(ParticleSystem& particles, b2Vec2 lo, b2Vec2 hi, float stride = 0.0f) {
  const Shape box =
      Shape::box(0.5f * (hi.x - lo.x), 0.5f * (hi.y - lo.y), {0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y)});
  ParticleGroupDef group;
  group.shape = &box;
  group.stride = stride;
  particles.createGroup(group);
}

enum class Container { kEdges, kChain, kChainCounterClockwise, kPolygons, kCircles };

const char* containerName(Container kind) {
  switch (kind) {
    case Container::kEdges:
      return "edges";
    case Container::kChain:
      return "chain loop";
    case Container::kChainCounterClockwise:
      return "counter-clockwise chain loop";
    case Container::kPolygons:
      return "polygons";
    case Container::kCircles:
      return "circles";
  }
  return "?";
}

// Static walls on `body` whose inner faces are the sides of the box [lo, hi]; `openTop`
// leaves the top side out (edges only). `thickness`: of the polygon walls, and the radius
// of the circles (placed outside the box, touching its sides, at most half a radius apart,
// so the inner envelope bulges out by at most 0.03 radius between two circles).
void addContainer(b2Body* body, Container kind, b2Vec2 lo, b2Vec2 hi, float thickness, bool openTop = false) {
  const b2Vec2 corners[4] = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};  // Counter-clockwise.
  switch (kind) {
    case Container::kEdges:
      for (int k = 0; k < 4; ++k) {
        if (openTop && k == 2) continue;
        b2EdgeShape edge;
        edge.SetTwoSided(corners[k], corners[(k + 1) % 4]);
        body->CreateFixture(&edge, 0.0f);
      }
      return;
    case Container::kChain:
    case Container::kChainCounterClockwise: {
      // Box2D 2.4 chains are one-sided, the normal to the right of each edge: wound
      // clockwise, the front faces the inside. The bridge's contacts treat chain edges as
      // two-sided, its ray casts (b2Fixture::RayCast) as one-sided: counter-clockwise (as in
      // LiquidFun's test) the particles meet the back of every edge.
      const b2Vec2 clockwise[4] = {corners[0], corners[3], corners[2], corners[1]};
      b2ChainShape chain;
      chain.CreateLoop(kind == Container::kChain ? clockwise : corners, 4);
      body->CreateFixture(&chain, 0.0f);
      return;
    }
    case Container::kPolygons: {
      const float t = thickness, w = 0.5f * (hi.x - lo.x), h = 0.5f * (hi.y - lo.y);
      const b2Vec2 c(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
      b2PolygonShape wall;
      wall.SetAsBox(w + t, 0.5f * t, {c.x, lo.y - 0.5f * t}, 0.0f);
      body->CreateFixture(&wall, 0.0f);
      wall.SetAsBox(w + t, 0.5f * t, {c.x, hi.y + 0.5f * t}, 0.0f);
      body->CreateFixture(&wall, 0.0f);
      wall.SetAsBox(0.5f * t, h + t, {lo.x - 0.5f * t, c.y}, 0.0f);
      body->CreateFixture(&wall, 0.0f);
      wall.SetAsBox(0.5f * t, h + t, {hi.x + 0.5f * t, c.y}, 0.0f);
      body->CreateFixture(&wall, 0.0f);
      return;
    }
    case Container::kCircles: {
      const float r = thickness;
      auto circle = [&](float x, float y) {
        b2CircleShape shape;
        shape.m_radius = r;
        shape.m_p.Set(x, y);
        body->CreateFixture(&shape, 0.0f);
      };
      const int nx = static_cast<int>(std::ceil((hi.x - lo.x) / (0.5f * r)));
      const int ny = static_cast<int>(std::ceil((hi.y - lo.y) / (0.5f * r)));
      for (int k = 0; k <= nx; ++k) {
        const float x = lo.x + (hi.x - lo.x) * static_cast<float>(k) / static_cast<float>(nx);
        circle(x, lo.y - r);
        circle(x, hi.y + r);
      }
      for (int k = 0; k <= ny; ++k) {
        const float y = lo.y + (hi.y - lo.y) * static_cast<float>(k) / static_cast<float>(ny);
        circle(lo.x - r, y);
        circle(hi.x + r, y);
      }
      return;
    }
  }
}

b2Body* addBody(b2World& world, b2BodyType type, b2Vec2 position, const b2Shape& shape, float density) {
  b2BodyDef def;
  def.type = type;
  def.position = position;
  b2Body* body = world.CreateBody(&def);
  body->CreateFixture(&shape, density);
  return body;
}

b2PolygonShape boxShape(float halfWidth, float halfHeight) {
  b2PolygonShape box;
  box.SetAsBox(halfWidth, halfHeight);
  return box;
}

b2CircleShape circleShape(float radius) {
  b2CircleShape circle;
  circle.m_radius = radius;
  return circle;
}

// The `fraction` quantile (nearest rank below) of `values`; NaN if empty.
double quantile(std::vector<float> values, double fraction) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto k = static_cast<std::size_t>(fraction * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

// The water surface: the 99th percentile of the height of the particles farther than
// `exclusion` horizontally from x = `awayFrom` (inside [xLo, xHi]).
double surfaceHeight(const ParticleSystem& particles, float awayFrom, float exclusion, float xLo, float xHi) {
  std::vector<float> heights;
  const auto x = particles.positionX(), y = particles.positionY();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i] - awayFrom) > exclusion && x[i] >= xLo && x[i] <= xHi) heights.push_back(y[i]);
  return quantile(std::move(heights), 0.99);
}

// The fixture's lowest point (its AABB at the body's transform, skin included).
float bottomOf(const b2Body* body) {
  const b2Fixture* fixture = body->GetFixtureList();
  b2AABB box;
  fixture->GetShape()->ComputeAABB(&box, body->GetTransform(), 0);
  return box.lowerBound.y;
}

struct Momentum {
  double x = 0, y = 0;
};

Momentum particleMomentum(const ParticleSystem& particles) {
  const double m = particleMass(particles);
  Momentum p;
  const auto vx = particles.velocityX(), vy = particles.velocityY();
  for (std::size_t i = 0; i < vx.size(); ++i) p.x += m * vx[i], p.y += m * vy[i];
  return p;
}

Momentum bodyMomentum(const b2World& world) {
  Momentum p;
  for (const b2Body* body = world.GetBodyList(); body != nullptr; body = body->GetNext()) {
    p.x += static_cast<double>(body->GetMass()) * body->GetLinearVelocity().x;
    p.y += static_cast<double>(body->GetMass()) * body->GetLinearVelocity().y;
  }
  return p;
}

double kineticEnergy(const ParticleSystem& particles) {
  const double m = particleMass(particles);
  double e = 0;
  const auto vx = particles.velocityX(), vy = particles.velocityY();
  for (std::size_t i = 0; i < vx.size(); ++i) e += 0.5 * m * (double{vx[i]} * vx[i] + double{vy[i]} * vy[i]);
  return e;
}

// Particles whose centre lies more than `tolerance` outside the box [lo, hi].
std::uint32_t countOutside(const ParticleSystem& particles, b2Vec2 lo, b2Vec2 hi, float tolerance) {
  std::uint32_t count = 0;
  const auto x = particles.positionX(), y = particles.positionY();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] >= lo.x - tolerance && x[i] <= hi.x + tolerance && y[i] >= lo.y - tolerance && y[i] <= hi.y + tolerance))
      ++count;
  }
  return count;
}

void report(const std::string& key, double value) {
  std::printf("[ MEASURED ] %s = %.6g\n", key.c_str(), value);
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

// ---- Buoyancy ------------------------------------------------------------------------------

// A still water layer in an edge container; the body is let down onto the surface once the
// water has settled and the surface is measured while the body floats.
struct FloatResult {
  double fluidDensity = 0;  // Mass per area of the settled water (kg/m^2).
  double offset = 0;        // (body centre - surface) / body size, averaged.
  double tilt = 0;          // Final angle (rad).
  double drift = 0;         // Horizontal drift (body sizes).
};

constexpr float kTankWidth = 8.0f;
constexpr float kBodySize = 0.8f;
// The water settles ~40% denser than on the default 0.75 D lattice (1.42 against 1 kg/m^2):
// starting it on a 0.065 m lattice (1.33 kg/m^2) keeps the initial collapse and the
// sloshing it sets off small.
constexpr float kDenseStride = 0.065f;

// Water [0, W] x [0, depth] settled for `settle` seconds; returns its mass per area.
Scene settledTank(float depth, float settleSeconds, double* fluidDensity) {
  Scene scene = makeScene();
  addContainer(scene.ground, Container::kEdges, {0, 0}, {kTankWidth, 2.0f * depth}, 0.0f, /*openTop=*/true);
  addWater(*scene.particles, {kRadius, kRadius}, {kTankWidth - kRadius, depth}, kDenseStride);
  for (int k = 0; k < static_cast<int>(settleSeconds / kTimeStep); ++k) scene.step();
  const double surface = surfaceHeight(*scene.particles, -1e9f, 0.0f, 0.0f, kTankWidth);
  // Mass per area: all the particles over the area below the surface (the particles sit
  // a radius from the side walls and the floor, as they sit a radius below the surface).
  *fluidDensity = particleMass(*scene.particles) * scene.particles->particleCount() / (kTankWidth * surface);
  return scene;
}

// densityRatio: body density / settled fluid density (0 to use `absoluteDensity`).
FloatResult floatBody(bool circle, double densityRatio, float absoluteDensity = 0.0f) {
  FloatResult result;
  Scene scene = settledTank(2.0f, 6.0f, &result.fluidDensity);
  ParticleSystem& particles = *scene.particles;
  const float x0 = 0.5f * kTankWidth;
  const double surface0 = surfaceHeight(particles, x0, 0.0f, 0.0f, kTankWidth);
  const float density = densityRatio > 0 ? static_cast<float>(densityRatio * result.fluidDensity) : absoluteDensity;
  // Bottom a particle radius above the particle centres: touching the water, not in it.
  const b2Vec2 start(x0, static_cast<float>(surface0) + 0.5f * kBodySize + kRadius);
  b2Body* body =
      circle ? addBody(*scene.world, b2_dynamicBody, start, circleShape(0.5f * kBodySize), density)
             : addBody(*scene.world, b2_dynamicBody, start, boxShape(0.5f * kBodySize, 0.5f * kBodySize), density);
  // 4 s to come to rest, then the average over 4 s.
  const int settle = 240, measure = 240;
  double sum = 0;
  for (int k = 0; k < settle + measure; ++k) {
    scene.step();
    if (k < settle) continue;
    const float bx = body->GetPosition().x;
    const double surface = surfaceHeight(particles, bx, 2.0f * kBodySize, 0.0f, kTankWidth);
    sum += (body->GetWorldCenter().y - surface) / kBodySize;
  }
  result.offset = sum / measure;
  result.tilt = body->GetAngle();
  result.drift = (body->GetPosition().x - x0) / kBodySize;
  return result;
}

// Archimedes: how far (in body sizes) the centre of a body floating with `fraction` of its
// area under the waterline stands above it: a square upright, or a circle (whose
// submerged segment below a line h under the centre has area R^2 acos(h/R) - h sqrt(R^2 - h^2)).
double archimedesOffset(bool circle, double fraction) {
  if (!circle) return 0.5 - fraction;
  const double r = 0.5;  // In body sizes.
  double lo = -r, hi = r;
  for (int k = 0; k < 60; ++k) {
    const double h = 0.5 * (lo + hi);
    const double area = r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h);
    (area > fraction * std::numbers::pi * r * r ? lo : hi) = h;
  }
  return 0.5 * (lo + hi);
}

TEST(Box2DBridge, BuoyancyHalfDensityFloatsHalfSubmerged) {
  // Archimedes: a body of half the fluid's density floats with half its area submerged.
  // For a centrally symmetric body (square at any tilt, circle) the waterline then passes
  // through its centre. The fluid density is the settled water's own mass per area (the
  // particle water is compressible: it settles ~40% denser than ParticleSystemDef::density),
  // taken up to the top particles' centres; the fluid's surface is somewhere between those
  // centres and a radius above them, so the body's centre must be in that band above the
  // waterline Archimedes gives (with 0.02 body sizes to spare). A buoyant force 15% off
  // moves it out of the band.
  const double band = kRadius / kBodySize, spare = 0.02;
  for (bool circle : {false, true}) {
    const char* name = circle ? "circle" : "box";
    SCOPED_TRACE(name);
    const FloatResult half = floatBody(circle, 0.5);
    report(std::string("settled fluid density (kg/m^2)"), half.fluidDensity);
    report(std::string(name) + " density 0.5 * fluid: (centre - surface) / size", half.offset);
    report(std::string(name) + " density 0.5 * fluid: angle (rad)", half.tilt);
    EXPECT_GT(half.fluidDensity, 1.0);  // Denser than the lattice it started on, not thinner.
    EXPECT_GT(half.offset, -spare) << "body centre " << half.offset << " body sizes from the surface";
    EXPECT_LT(half.offset, band + spare) << "body centre " << half.offset << " body sizes from the surface";
    EXPECT_LT(std::abs(half.drift), 1.0) << "the body drifted " << half.drift << " body sizes";

    // The nominal density 0.5 kg/m^2 (half of ParticleSystemDef::density, ~0.35 of the
    // settled water) floats higher (LiquidFun: 0.3 body sizes above in its bodies scene).
    const FloatResult nominal = floatBody(circle, 0.0, 0.5f);
    const double expected = archimedesOffset(circle, 0.5 / nominal.fluidDensity);
    report(std::string(name) + " density 0.5 kg/m^2: (centre - surface) / size", nominal.offset);
    report(std::string(name) + " density 0.5 kg/m^2: Archimedes' (centre - waterline) / size", expected);
    if (circle) {
      EXPECT_GT(nominal.offset, expected - spare);
      EXPECT_LT(nominal.offset, expected + band + spare);
      // Every contact pushes along a normal through a circle's centre: no torque.
      EXPECT_LT(std::abs(half.tilt), 1e-3);
      EXPECT_LT(std::abs(nominal.tilt), 1e-3);
    } else {
      // The square turns (upright it is unstable between density ratios 0.21 and 0.79, see
      // LightBoxTurnsUpright), which changes its waterline: only the rise is bounded.
      EXPECT_GT(nominal.offset - half.offset, 0.5 * expected);
      EXPECT_LT(nominal.offset, 0.5);  // Floats in the water, not on top of it.
    }
  }
}

// Metacentric stability: a floating square of density ratio s is stable upright when its
// metacentre is above its centre of mass, s / 2 + 1 / (12 s) > 1 / 2, that is s below
// (3 - sqrt(3)) / 6 = 0.21 (or above 0.79). At 0.15, let down tilted by 0.3 rad, the
// water turns it back upright; water that could not turn it would leave it at 0.3.
TEST(Box2DBridge, LightBoxTurnsUpright) {
  double fluidDensity = 0;
  Scene scene = settledTank(1.0f, 3.0f, &fluidDensity);
  const float x0 = 0.5f * kTankWidth, tilt = 0.3f;
  const double surface0 = surfaceHeight(*scene.particles, x0, 0.0f, 0.0f, kTankWidth);
  // The lowest corner a particle radius above the particle centres.
  const float corner = 0.5f * kBodySize * (std::cos(tilt) + std::sin(tilt));
  b2Body* body = addBody(*scene.world, b2_dynamicBody, {x0, static_cast<float>(surface0) + corner + kRadius},
                         boxShape(0.5f * kBodySize, 0.5f * kBodySize), static_cast<float>(0.15 * fluidDensity));
  body->SetTransform(body->GetPosition(), tilt);
  for (int k = 0; k < 180; ++k) scene.step();
  report("light box (density 0.15 * fluid), let down at 0.3 rad: angle after 3 s (rad)", body->GetAngle());
  EXPECT_LT(std::abs(body->GetAngle()), 0.5 * tilt);
}

TEST(Box2DBridge, DenseBodySinks) {
  // Twice as dense as the settled water (the same consistent ratio as the buoyancy test).
  double fluidDensity = 0;
  Scene scene = settledTank(1.5f, 3.0f, &fluidDensity);
  const float x0 = 0.5f * kTankWidth, size = 0.5f;
  const double surface0 = surfaceHeight(*scene.particles, x0, 0.0f, 0.0f, kTankWidth);
  b2Body* body = addBody(*scene.world, b2_dynamicBody, {x0, static_cast<float>(surface0) + 0.5f * size + kRadius},
                         boxShape(0.5f * size, 0.5f * size), static_cast<float>(2.0 * fluidDensity));
  ASSERT_GT(bottomOf(body), surface0);
  for (int k = 0; k < 240; ++k) scene.step();
  report("dense box: bottom above the floor (particle diameters)", bottomOf(body) / kDiameter);
  EXPECT_LT(bottomOf(body), 2.0f * kDiameter) << "bottom of the box at y = " << bottomOf(body);
  EXPECT_GT(bottomOf(body), -kRadius);  // And not through the floor.
}

// ---- Momentum ------------------------------------------------------------------------------

TEST(Box2DBridge, TwoWayMomentumConservedInZeroGravity) {
  Scene scene = makeScene(0.0f);  // No container, no static fixture at all.
  scene.world->DestroyBody(scene.ground);
  ParticleSystem& particles = *scene.particles;
  addWater(particles, {0.0f, 0.0f}, {1.2f, 1.2f});
  const float half = 0.2f;
  b2Body* body = addBody(*scene.world, b2_dynamicBody, {-half - kDiameter, 0.6f}, boxShape(half, half), 1.0f);
  body->SetLinearVelocity({3.0f, 0.2f});
  const Momentum p0 = [&] {
    const Momentum a = particleMomentum(particles), b = bodyMomentum(*scene.world);
    return Momentum{a.x + b.x, a.y + b.y};
  }();
  const double scale = std::hypot(p0.x, p0.y);
  const double bodyMomentum0 = body->GetMass() * body->GetLinearVelocity().x;
  double worst = 0;
  for (int k = 0; k < 60; ++k) {
    scene.step();
    const Momentum a = particleMomentum(particles), b = bodyMomentum(*scene.world);
    const double error = std::hypot(a.x + b.x - p0.x, a.y + b.y - p0.y) / scale;
    worst = std::max(worst, error);
    ASSERT_LT(error, 1e-4) << "step " << k + 1 << ": particles (" << a.x << ", " << a.y << "), body (" << b.x << ", "
                           << b.y << "), start (" << p0.x << ", " << p0.y << ")";
  }
  const double bodyShare = body->GetMass() * body->GetLinearVelocity().x / bodyMomentum0;
  const double particleShare = particleMomentum(particles).x / p0.x;
  report("momentum: worst relative error over 60 steps", worst);
  report("momentum: body x momentum / initial", bodyShare);
  report("momentum: particle x momentum / initial total", particleShare);
  // Without the coupling the body would keep all of it; a perfectly inelastic
  // collision would leave it M / (M + m_water) = 0.1.
  EXPECT_LT(bodyShare, 0.4);      // The body did slow down ...
  EXPECT_GT(particleShare, 0.6);  // ... and the water took it up.
}

// An off-centre hit: a block of water moving at 3 m/s along +x strikes a free box above
// (below) its centre, so the impulses at the contact points turn the box clockwise
// (counter-clockwise), the two alike, and a centred hit barely at all. Angular momentum
// about any point (no gravity, no static body) is conserved: the box's plus the particles'.
TEST(Box2DBridge, OffCentreHitSpinsTheBodyAndConservesAngularMomentum) {
  const float offsets[] = {0.15f, 0.0f, -0.15f};
  double spin[3];
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(offsets[k]);
    Scene scene = makeScene(0.0f);
    scene.world->DestroyBody(scene.ground);
    ParticleSystem& particles = *scene.particles;
    b2Body* body = addBody(*scene.world, b2_dynamicBody, {0.0f, 0.0f}, boxShape(0.2f, 0.2f), 1.0f);
    const Shape block = Shape::box(0.15f, 0.1f);
    ParticleGroupDef group;
    group.shape = &block;
    group.position = {-0.5f, offsets[k]};
    group.linearVelocity = {3.0f, 0.0f};
    particles.createGroup(group);
    const double m = particleMass(particles);
    auto angularMomentum = [&] {
      double l = 0;
      const auto x = particles.positionX(), y = particles.positionY();
      const auto vx = particles.velocityX(), vy = particles.velocityY();
      for (std::size_t i = 0; i < x.size(); ++i) l += m * (double{x[i]} * vy[i] - double{y[i]} * vx[i]);
      const b2Vec2 c = body->GetWorldCenter(), v = body->GetLinearVelocity();
      return l + body->GetInertia() * body->GetAngularVelocity() +
             body->GetMass() * (double{c.x} * v.y - double{c.y} * v.x);
    };
    // Scale: the block's momentum times the box's half size.
    const double scale = particleMomentum(particles).x * 0.2, l0 = angularMomentum();
    double worst = 0;
    for (int step = 0; step < 30; ++step) {
      scene.step();
      worst = std::max(worst, std::abs(angularMomentum() - l0) / scale);
    }
    spin[k] = body->GetAngularVelocity();
    report("off-centre hit at " + std::to_string(offsets[k]) + " m: angular velocity (rad/s)", spin[k]);
    report("off-centre hit at " + std::to_string(offsets[k]) + " m: worst angular momentum error / scale", worst);
    EXPECT_LT(worst, 1e-4);
    EXPECT_GT(body->GetLinearVelocity().x, 0.5f) << "the water did not hit the box";
  }
  EXPECT_LT(spin[0], -1.0) << "a hit above the centre turns the box clockwise";
  EXPECT_GT(spin[2], 1.0) << "a hit below the centre turns it counter-clockwise";
  EXPECT_NEAR(spin[2], -spin[0], 0.1 * std::abs(spin[0]));
  EXPECT_LT(std::abs(spin[1]), 0.05 * std::abs(spin[0]));
}

// ---- A body dropped into water -------------------------------------------------------------

TEST(Box2DBridge, DroppedBoxSlowsAndWaterRises) {
  // Two copies of the same settled tank (bit-identical until the box is added); the one
  // without the box is the reference for the water's own motion.
  double fluidDensity = 0;
  Scene scene = settledTank(1.5f, 3.0f, &fluidDensity);
  Scene reference = settledTank(1.5f, 3.0f, &fluidDensity);
  const float x0 = 0.5f * kTankWidth, size = 0.5f, dropHeight = 1.0f;
  const double surface0 = surfaceHeight(*scene.particles, x0, 0.0f, 0.0f, kTankWidth);
  // Water beside the box: between half a body size (plus a diameter) and 3 body sizes from
  // its centre line: the 99th percentile height and the upward momentum.
  struct Beside {
    double surface = 0, momentum = 0;
  };
  auto beside = [&](const ParticleSystem& particles) {
    std::vector<float> heights;
    double momentum = 0;
    const auto x = particles.positionX(), y = particles.positionY(), vy = particles.velocityY();
    for (std::size_t i = 0; i < x.size(); ++i) {
      const float d = std::abs(x[i] - x0);
      if (d > 0.5f * size + kDiameter && d < 3.0f * size) heights.push_back(y[i]), momentum += vy[i];
    }
    return Beside{quantile(std::move(heights), 0.99), momentum * particleMass(particles)};
  };
  b2Body* body = addBody(*scene.world, b2_dynamicBody, {x0, static_cast<float>(surface0) + dropHeight + 0.5f * size},
                         boxShape(0.5f * size, 0.5f * size), static_cast<float>(2.0 * fluidDensity));
  int entered = -1;
  double ratio = 0, rise = 0, push = 0;
  for (int k = 1; k <= 90; ++k) {
    scene.step();
    reference.step();
    if (entered < 0 && bottomOf(body) < surface0) entered = k;
    const Beside with = beside(*scene.particles), without = beside(*reference.particles);
    rise = std::max(rise, with.surface - without.surface);
    push = std::max(push, with.momentum - without.momentum);
    if (entered > 0 && k == entered + 10) {
      // Box2D's free fall from rest: v_k = -g k dt exactly (semi-implicit Euler, no damping).
      const double freeFall = kGravity * kTimeStep * k;
      ratio = -body->GetLinearVelocity().y / freeFall;
    }
  }
  ASSERT_GT(entered, 0) << "the box never reached the water";
  const double bodyMomentum = body->GetMass() * std::sqrt(2.0 * kGravity * dropHeight);
  report("dropped box: speed / free-fall speed, 10 steps after entry", ratio);
  report("dropped box: highest rise of the water beside it, over the undisturbed tank (diameters)", rise / kDiameter);
  report("dropped box: largest extra upward momentum of the water beside it / box momentum at entry",
         push / bodyMomentum);
  // Without the coupling: ratio 1, no rise, no push. The bounds sit half-way between that
  // and the effect seen (about 0.44, 1.4 D and 0.7).
  EXPECT_LT(ratio, 0.7);
  // The box's 0.25 m^2 spread over the 3 m of water beside it would lift it 0.8 diameters.
  EXPECT_GT(rise, 0.7 * kDiameter);
  EXPECT_GT(push, 0.35 * bodyMomentum);
}

// ---- Continuous collision ------------------------------------------------------------------

TEST(Box2DBridge, FastCircleLeavesNoParticleInside) {
  for (b2BodyType type : {b2_kinematicBody, b2_dynamicBody}) {
    SCOPED_TRACE(type == b2_kinematicBody ? "kinematic" : "dynamic");
    Scene scene = makeScene(0.0f);
    ParticleSystem& particles = *scene.particles;
    addWater(particles, {0.0f, 0.0f}, {2.0f, 1.0f});
    const float radius = 0.25f, speed = 50.0f;
    b2Body* body = addBody(*scene.world, type, {-1.0f, 0.5f}, circleShape(radius), 5.0f);
    body->SetLinearVelocity({speed, 0.0f});
    std::uint32_t inside = 0;
    double closest = INFINITY;
    int crossing = 0;
    for (int k = 0; k < 12; ++k) {
      // The particles are resolved against the body where it is at the start of the step;
      // b2World::Step then moves it on (and the next step sweeps them over that motion).
      const b2Vec2 c = body->GetWorldCenter();
      scene.step();
      if (c.x > -radius && c.x < 2.0f + radius) ++crossing;
      const auto x = particles.positionX(), y = particles.positionY();
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double d = std::hypot(double{x[i]} - c.x, double{y[i]} - c.y);
        closest = std::min(closest, d);
        if (d < radius - 0.5 * kRadius) ++inside;
      }
    }
    report(std::string(type == b2_kinematicBody ? "kinematic" : "dynamic") +
               " 50 m/s circle: closest particle centre / circle radius",
           closest / radius);
    EXPECT_GE(crossing, 2);  // The circle was in the block for a few steps.
    EXPECT_EQ(inside, 0u);
    EXPECT_GT(body->GetPosition().x, 2.0f);  // It went through.
  }
}

TEST(Box2DBridge, KinematicPaddleStirsWithoutLeaks) {
  Scene scene = makeScene();
  ParticleSystem& particles = *scene.particles;
  const b2Vec2 lo(0.0f, 0.0f), hi(4.0f, 2.0f);
  addContainer(scene.ground, Container::kPolygons, lo, hi, 0.2f);
  addWater(particles, {kRadius, kRadius}, {hi.x - kRadius, 0.9f}, kDenseStride);
  b2Body* paddle = addBody(*scene.world, b2_kinematicBody, {2.0f, 0.6f}, boxShape(0.05f, 0.35f), 0.0f);
  for (int k = 0; k < 120; ++k) scene.step();  // Settle with the paddle at rest.
  const double stillEnergy = kineticEnergy(particles);
  // Back and forth across the tank: the paddle's faces come within half a particle
  // diameter of the side walls, squeezing the water against them.
  const double amplitude = 1.9, omega = 2.0 * std::numbers::pi / 3.0;
  std::uint32_t worstOutside = 0;
  double meanEnergy = 0;
  const int steps = 240;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kTimeStep;
    paddle->SetLinearVelocity({static_cast<float>(amplitude * omega * std::cos(omega * t)), 0.0f});
    scene.step();
    worstOutside = std::max(worstOutside, countOutside(particles, lo, hi, kRadius));
    meanEnergy += kineticEnergy(particles) / steps;
  }
  report("paddle: kinetic energy at rest (J)", stillEnergy);
  report("paddle: mean kinetic energy while stirring (J)", meanEnergy);
  EXPECT_EQ(worstOutside, 0u) << "particles left the tank";
  EXPECT_EQ(countOutside(particles, lo, hi, kRadius), 0u);
  // Peak paddle speed ~4 m/s: the tank's 4.8 kg of water moving as the paddle does would
  // hold 0.5 m <v^2> = 19 J on average; a paddle passing through it, what it had at rest.
  EXPECT_GT(meanEnergy, 100.0 * stillEnergy);
  EXPECT_GT(meanEnergy, 8.0);
}

// ---- Determinism ---------------------------------------------------------------------------

// ~5,300 particles (3 tiles) in an edge tank, two dynamic bodies sitting in the surface, one
// falling onto it, and a kinematic paddle turning in the water.
Scene deterministicScene(std::int32_t threads) {
  Scene scene = makeScene(kGravity, kRadius, threads);
  addContainer(scene.ground, Container::kEdges, {0, 0}, {10.0f, 6.0f}, 0.0f);
  addWater(*scene.particles, {kRadius, kRadius}, {10.0f - kRadius, 3.0f});
  b2World& world = *scene.world;
  addBody(world, b2_dynamicBody, {2.0f, 2.9f}, boxShape(0.3f, 0.2f), 0.5f)->SetAngularVelocity(1.0f);
  addBody(world, b2_dynamicBody, {5.0f, 3.0f}, circleShape(0.3f), 0.8f);
  b2PolygonShape triangle;
  const b2Vec2 vertices[3] = {{-0.3f, -0.2f}, {0.3f, -0.2f}, {0.0f, 0.35f}};
  triangle.Set(vertices, 3);
  addBody(world, b2_dynamicBody, {7.0f, 3.5f}, triangle, 1.5f);
  b2Body* paddle = addBody(world, b2_kinematicBody, {8.5f, 1.5f}, boxShape(0.6f, 0.05f), 0.0f);
  paddle->SetAngularVelocity(2.0f);
  return scene;
}

// Empty when both scenes hold the same bits (state_compare.h), else the first difference.
std::string compareScenes(const Scene& a, const Scene& b) {
  const std::string particles = testing::firstStateDifference(*a.particles, *b.particles);
  return particles.empty() ? testing::firstBodyDifference(*a.world, *b.world) : particles;
}

TEST(Box2DBridge, DeterministicAcrossThreadCounts) {
  const auto control = testing::allowThreads(3);
  std::vector<Scene> scenes;
  for (std::int32_t threads : {1, 2, 3}) scenes.push_back(deterministicScene(threads));
  ASSERT_GT(scenes[0].particles->particleCount(), 5000u);
  for (int step = 1; step <= 60; ++step) {
    for (Scene& scene : scenes) scene.step();
    for (std::size_t k = 1; k < scenes.size(); ++k) {
      const std::string diff = compareScenes(scenes[0], scenes[k]);
      ASSERT_TRUE(diff.empty()) << k + 1 << " threads diverge from 1 thread at step " << step << ": " << diff;
    }
  }
  // The bodies really exchanged impulses with the water in the run.
  EXPECT_GT(scenes[0].particles->profile().bodyContactCount, 0u);
  EXPECT_GE(scenes[0].particles->profile().tileCount, 2u);  // Several tiles: the parallel paths ran.
  const b2Body* falling = scenes[0].world->GetBodyList();   // Newest first: the paddle, then the triangle.
  falling = falling->GetNext();
  EXPECT_LT(falling->GetPosition().y, 3.2f);  // The triangle has landed in the water.
}

// ---- Confinement at one-second steps -------------------------------------------------------

// LiquidFun's ConfinementTests: a 20 m x 20 m block of particles (radius 1, LiquidFun's
// default) filling a 20 m x 20 m container, gravity -10, 210 steps of 1 s with the
// recommended particle iterations. No particle may leave, whatever the walls are made of.
TEST(Box2DBridge, ConfinementAtOneSecondSteps) {
  for (Container kind : {Container::kEdges, Container::kChain, Container::kChainCounterClockwise, Container::kPolygons,
                         Container::kCircles}) {
    SCOPED_TRACE(containerName(kind));
    const float radius = 1.0f, halfSize = 10.0f;
    Scene scene = makeScene(kGravity, radius);
    const b2Vec2 lo(-halfSize, -halfSize), hi(halfSize, halfSize);
    // Polygon walls a quarter of a diameter thick; circles of radius 2 (one diameter).
    addContainer(scene.ground, kind, lo, hi, kind == Container::kCircles ? 2.0f * radius : 0.5f * radius);
    addWater(*scene.particles, lo, hi);
    const std::uint32_t count = scene.particles->particleCount();
    ASSERT_GT(count, 100u);
    std::uint32_t worst = 0;
    int firstLeak = -1;
    for (int k = 1; k <= 210; ++k) {
      scene.step(1.0f, 0);
      const std::uint32_t outside = countOutside(*scene.particles, lo, hi, radius);
      if (outside > 0 && firstLeak < 0) firstLeak = k;
      worst = std::max(worst, outside);
    }
    report(std::string("confinement (") + containerName(kind) + "): most particles outside at once", worst);
    EXPECT_EQ(worst, 0u) << worst << " of " << count << " particles outside, first at step " << firstLeak;
    EXPECT_EQ(scene.particles->particleCount(), count);
    // The block did move under gravity: the top row came down.
    std::vector<float> y(scene.particles->positionY().begin(), scene.particles->positionY().end());
    EXPECT_LT(quantile(y, 1.0), hi.y - 2.0f * radius);
  }
}

// ---- Invalid bodies ------------------------------------------------------------------------

TEST(Box2DBridge, RejectsNonFiniteBodyTransform) {
  Scene scene = makeScene();
  ParticleSystem& particles = *scene.particles;
  addContainer(scene.ground, Container::kEdges, {0, 0}, {2.0f, 2.0f}, 0.0f);
  addWater(particles, {kRadius, kRadius}, {2.0f - kRadius, 0.6f});
  b2Body* body = addBody(*scene.world, b2_dynamicBody, {1.0f, 0.8f}, boxShape(0.2f, 0.2f), 0.5f);
  for (int k = 0; k < 10; ++k) scene.step();

  const std::vector<float> x(particles.positionX().begin(), particles.positionX().end());
  const std::vector<float> y(particles.positionY().begin(), particles.positionY().end());
  const std::vector<float> vx(particles.velocityX().begin(), particles.velocityX().end());
  const std::vector<float> vy(particles.velocityY().begin(), particles.velocityY().end());
  const double time = particles.time();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  body->SetTransform({nan, nan}, 0.0f);

  try {
    scene.step();
    ADD_FAILURE() << "a body at NaN was accepted";
  } catch (const Error& error) {
    EXPECT_EQ(error.code(), ErrorCode::kInvalidArgument) << error.what();
  }
  auto same = [](const std::vector<float>& before, std::span<const float> after) {
    return before.size() == after.size() && std::memcmp(before.data(), after.data(), after.size_bytes()) == 0;
  };
  EXPECT_TRUE(same(x, particles.positionX()));
  EXPECT_TRUE(same(y, particles.positionY()));
  EXPECT_TRUE(same(vx, particles.velocityX()));
  EXPECT_TRUE(same(vy, particles.velocityY()));
  EXPECT_EQ(particles.time(), time);

  // Put back where it can be coupled, the same world steps on.
  body->SetTransform({1.0f, 0.8f}, 0.0f);
  EXPECT_NO_THROW(scene.step());
  EXPECT_GT(particles.time(), time);
}

}  // namespace
}  // namespace surge::box2d
