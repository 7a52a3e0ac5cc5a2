// The bridge refuses, with surge::Error (kInvalidArgument) and before anything changes, a
// step from inside a Box2D callback (the world is locked), Box2D iterations below 1, a body
// with a non-finite velocity and each kind of shape its queries cannot handle. After each
// refusal, with the cause put right, the next step gives the same bits as a twin scene that
// was never refused. (A non-finite transform: box2d_bridge_test.)
#include <box2d/box2d.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "surge/box2d/bridge.h"
#include "surge/error.h"
#include "surge/particle_system.h"

namespace surge::box2d {
namespace {

constexpr float kTimeStep = 1.0f / 60.0f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

ParticleSystemDef particleDef() {
  ParticleSystemDef def;
  def.radius = 0.05f;
  return def;
}

// Water on a static floor beside a dynamic box resting on it, and, out of the water's way,
// a static body with one fixture of every shape type for the refusals to spoil.
struct Rig {
  b2World world{b2Vec2(0.0f, -10.0f)};
  ParticleSystem particles{particleDef()};
  Bridge bridge{particles, world};
  b2Body* box = nullptr;
  b2Fixture *circle = nullptr, *polygon = nullptr, *edge = nullptr, *chain = nullptr;

  Rig() {
    b2BodyDef groundDef;
    b2Body* ground = world.CreateBody(&groundDef);
    b2PolygonShape floor;
    floor.SetAsBox(4.0f, 0.1f, {0.0f, -0.1f}, 0.0f);
    ground->CreateFixture(&floor, 0.0f);
    b2BodyDef boxDef;
    boxDef.type = b2_dynamicBody;
    boxDef.position.Set(2.0f, 0.2f);
    box = world.CreateBody(&boxDef);
    b2PolygonShape square;
    square.SetAsBox(0.2f, 0.2f);
    box->CreateFixture(&square, 1.0f);

    b2BodyDef farDef;
    farDef.position.Set(20.0f, 0.0f);
    b2Body* far = world.CreateBody(&farDef);
    b2CircleShape c;
    c.m_radius = 0.3f;
    circle = far->CreateFixture(&c, 0.0f);
    b2PolygonShape p;
    p.SetAsBox(0.3f, 0.3f, {2.0f, 0.0f}, 0.0f);
    polygon = far->CreateFixture(&p, 0.0f);
    b2EdgeShape e;
    e.SetTwoSided({4.0f, 0.0f}, {5.0f, 0.0f});
    edge = far->CreateFixture(&e, 0.0f);
    const b2Vec2 points[3] = {{6.0f, 0.0f}, {7.0f, 0.5f}, {8.0f, 0.0f}};
    b2ChainShape ch;
    ch.CreateChain(points, 3, {5.0f, 0.0f}, {9.0f, 0.0f});
    chain = far->CreateFixture(&ch, 0.0f);

    const Shape water = Shape::box(0.5f, 0.3f, {0.0f, 0.35f});
    ParticleGroupDef group;
    group.shape = &water;
    particles.createGroup(group);
  }

  void step() { bridge.step(kTimeStep, 8, 3, 3); }
};

// Every particle's and body's state, as bits.
std::vector<std::uint32_t> stateBits(Rig& rig) {
  std::vector<float> values;
  for (auto span :
       {rig.particles.positionX(), rig.particles.positionY(), rig.particles.velocityX(), rig.particles.velocityY()})
    values.insert(values.end(), span.begin(), span.end());
  for (const b2Body* body = rig.world.GetBodyList(); body != nullptr; body = body->GetNext()) {
    const float fields[] = {body->GetPosition().x,       body->GetPosition().y,       body->GetAngle(),
                            body->GetLinearVelocity().x, body->GetLinearVelocity().y, body->GetAngularVelocity()};
    values.insert(values.end(), std::begin(fields), std::end(fields));
  }
  values.push_back(static_cast<float>(rig.particles.time()));
  std::vector<std::uint32_t> bits(values.size());
  std::memcpy(bits.data(), values.data(), values.size() * sizeof(float));
  return bits;
}

void expectRefused(const std::function<void()>& call, const std::string& what) {
  try {
    call();
    ADD_FAILURE() << what << " was accepted";
  } catch (const Error& error) {
    EXPECT_EQ(error.code(), ErrorCode::kInvalidArgument) << what << ": " << error.what();
  }
}

// A cause of refusal: `spoil` brings it about, `repair` puts it right.
struct Refusal {
  std::string name;
  std::function<void(Rig&)> spoil, repair;
};

std::vector<Refusal> refusals() {
  auto circleShape = [](Rig& r) { return static_cast<b2CircleShape*>(r.circle->GetShape()); };
  auto polygonShape = [](Rig& r) { return static_cast<b2PolygonShape*>(r.polygon->GetShape()); };
  auto edgeShape = [](Rig& r) { return static_cast<b2EdgeShape*>(r.edge->GetShape()); };
  auto chainShape = [](Rig& r) { return static_cast<b2ChainShape*>(r.chain->GetShape()); };
  // Keeps the spoiled value's old contents for its repair.
  auto saved = std::make_shared<std::vector<float>>();
  auto spoilFloat = [saved](float* value, float bad) { saved->push_back(*value), *value = bad; };
  auto repairFloat = [saved](float* value) { *value = saved->back(), saved->pop_back(); };
  std::vector<Refusal> list;
  list.push_back({"body velocity NaN",
                  [saved](Rig& r) {
                    saved->push_back(r.box->GetLinearVelocity().x);
                    r.box->SetLinearVelocity({kNaN, r.box->GetLinearVelocity().y});
                  },
                  [saved](Rig& r) {
                    r.box->SetLinearVelocity({saved->back(), r.box->GetLinearVelocity().y});
                    saved->pop_back();
                  }});
  list.push_back({"body angular velocity infinite",
                  [saved](Rig& r) {
                    saved->push_back(r.box->GetAngularVelocity());
                    r.box->SetAngularVelocity(kInf);
                  },
                  [saved](Rig& r) {
                    r.box->SetAngularVelocity(saved->back());
                    saved->pop_back();
                  }});
  list.push_back({"circle radius 0", [=](Rig& r) { spoilFloat(&circleShape(r)->m_radius, 0.0f); },
                  [=](Rig& r) { repairFloat(&circleShape(r)->m_radius); }});
  list.push_back({"circle radius NaN", [=](Rig& r) { spoilFloat(&circleShape(r)->m_radius, kNaN); },
                  [=](Rig& r) { repairFloat(&circleShape(r)->m_radius); }});
  list.push_back({"circle centre infinite", [=](Rig& r) { spoilFloat(&circleShape(r)->m_p.x, kInf); },
                  [=](Rig& r) { repairFloat(&circleShape(r)->m_p.x); }});
  list.push_back({"polygon radius negative", [=](Rig& r) { spoilFloat(&polygonShape(r)->m_radius, -0.1f); },
                  [=](Rig& r) { repairFloat(&polygonShape(r)->m_radius); }});
  list.push_back({"polygon of 2 vertices", [=](Rig& r) { polygonShape(r)->m_count = 2; },
                  [=](Rig& r) { polygonShape(r)->m_count = 4; }});
  list.push_back({"polygon vertex NaN", [=](Rig& r) { spoilFloat(&polygonShape(r)->m_vertices[1].y, kNaN); },
                  [=](Rig& r) { repairFloat(&polygonShape(r)->m_vertices[1].y); }});
  list.push_back({"polygon normal NaN", [=](Rig& r) { spoilFloat(&polygonShape(r)->m_normals[2].x, kNaN); },
                  [=](Rig& r) { repairFloat(&polygonShape(r)->m_normals[2].x); }});
  list.push_back({"edge vertex NaN", [=](Rig& r) { spoilFloat(&edgeShape(r)->m_vertex2.x, kNaN); },
                  [=](Rig& r) { repairFloat(&edgeShape(r)->m_vertex2.x); }});
  list.push_back(
      {"chain of 1 vertex", [=](Rig& r) { chainShape(r)->m_count = 1; }, [=](Rig& r) { chainShape(r)->m_count = 3; }});
  list.push_back({"chain vertex infinite", [=](Rig& r) { spoilFloat(&chainShape(r)->m_vertices[1].y, -kInf); },
                  [=](Rig& r) { repairFloat(&chainShape(r)->m_vertices[1].y); }});
  return list;
}

TEST(Box2DBridgeRefusals, BadBodiesAndShapesAreRefusedBeforeAnythingChanges) {
  for (const Refusal& refusal : refusals()) {
    SCOPED_TRACE(refusal.name);
    Rig rig, twin;
    for (int k = 0; k < 5; ++k) rig.step(), twin.step();
    const std::vector<std::uint32_t> before = stateBits(rig);
    refusal.spoil(rig);
    expectRefused([&] { rig.step(); }, refusal.name);
    refusal.repair(rig);
    EXPECT_EQ(stateBits(rig), before) << "the refused step changed the scene";
    EXPECT_NO_THROW(rig.step());
    twin.step();
    EXPECT_EQ(stateBits(rig), stateBits(twin)) << "the refusal changed what the next step does";
    EXPECT_GT(rig.particles.profile().bodyContactCount, 0u);  // The step did couple the bodies.
  }
}

TEST(Box2DBridgeRefusals, IterationsBelowOneAreRefused) {
  Rig rig, twin;
  for (int k = 0; k < 5; ++k) rig.step(), twin.step();
  const std::vector<std::uint32_t> before = stateBits(rig);
  for (const std::pair<int, int>& iterations : {std::pair{0, 3}, std::pair{8, 0}, std::pair{-1, 3}, std::pair{8, -2}}) {
    const int velocity = iterations.first, position = iterations.second;  // Lambdas capture these.
    expectRefused([&] { rig.bridge.step(kTimeStep, velocity, position, 3); },
                  "iterations " + std::to_string(velocity) + ", " + std::to_string(position));
  }
  EXPECT_EQ(stateBits(rig), before);
  rig.step(), twin.step();
  EXPECT_EQ(stateBits(rig), stateBits(twin));
}

// Box2D calls its contact listener from inside b2World::Step, with the world locked.
class StepsFromBeginContact : public b2ContactListener {
 public:
  explicit StepsFromBeginContact(Bridge& bridge) : bridge_(bridge) {}
  void BeginContact(b2Contact*) override {
    ++calls;
    expectRefused([&] { bridge_.step(kTimeStep, 8, 3, 3); }, "a step while the world is locked");
  }
  int calls = 0;

 private:
  Bridge& bridge_;
};

TEST(Box2DBridgeRefusals, AStepFromInsideABox2DCallbackIsRefused) {
  Rig rig;
  StepsFromBeginContact listener(rig.bridge);
  rig.world.SetContactListener(&listener);
  const double time = rig.particles.time();
  const std::vector<float> x(rig.particles.positionX().begin(), rig.particles.positionX().end());
  rig.world.Step(kTimeStep, 8, 3);  // The box touches the floor: a contact begins.
  ASSERT_GT(listener.calls, 0) << "no contact began, so nothing was tried";
  EXPECT_EQ(rig.particles.time(), time);
  EXPECT_EQ(std::memcmp(x.data(), rig.particles.positionX().data(), x.size() * sizeof(float)), 0);
  rig.world.SetContactListener(nullptr);
  EXPECT_NO_THROW(rig.step());
  EXPECT_GT(rig.particles.time(), time);
}

}  // namespace
}  // namespace surge::box2d
