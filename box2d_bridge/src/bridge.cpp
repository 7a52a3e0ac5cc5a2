#include "surge/box2d/bridge.h"

#include <box2d/b2_chain_shape.h>
#include <box2d/b2_circle_shape.h>
#include <box2d/b2_edge_shape.h>
#include <box2d/b2_polygon_shape.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <tuple>

#include "surge/box2d/shape_distance.h"
#include "surge/error.h"
#include "surge/parallel/parallel_for.h"

namespace surge::box2d {
namespace {

[[noreturn]] void fail(const std::string& message) {
  throw Error(ErrorCode::kInvalidArgument, "box2d bridge: " + message);
}

bool finite(b2Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// Box2D's own rule (b2ContactFilter::ShouldCollide).
bool filtersCollide(const b2Filter& a, const b2Filter& b) {
  if (a.groupIndex == b.groupIndex && a.groupIndex != 0) return a.groupIndex > 0;
  return (a.maskBits & b.categoryBits) != 0 && (a.categoryBits & b.maskBits) != 0;
}

// Refuses shapes the distance and ray queries cannot handle (the Debian libbox2d asserts on
// some of them, which would abort the process).
void checkShape(const b2Shape& shape, std::size_t bodyIndex) {
  const std::string where = "body " + std::to_string(bodyIndex) + ": ";
  if (!std::isfinite(shape.m_radius) || shape.m_radius < 0.0f) fail(where + "shape radius must be finite and >= 0");
  switch (shape.GetType()) {
    case b2Shape::e_circle: {
      const auto& circle = static_cast<const b2CircleShape&>(shape);
      if (!(circle.m_radius > 0.0f) || !finite(circle.m_p)) fail(where + "circle needs a finite centre and radius > 0");
      return;
    }
    case b2Shape::e_polygon: {
      const auto& polygon = static_cast<const b2PolygonShape&>(shape);
      if (polygon.m_count < 3 || polygon.m_count > b2_maxPolygonVertices) fail(where + "polygon needs 3 to 8 vertices");
      for (int32 i = 0; i < polygon.m_count; ++i)
        if (!finite(polygon.m_vertices[i]) || !finite(polygon.m_normals[i])) fail(where + "polygon vertex not finite");
      return;
    }
    case b2Shape::e_edge: {
      const auto& edge = static_cast<const b2EdgeShape&>(shape);
      if (!finite(edge.m_vertex1) || !finite(edge.m_vertex2)) fail(where + "edge vertex not finite");
      return;
    }
    case b2Shape::e_chain: {
      const auto& chain = static_cast<const b2ChainShape&>(shape);
      if (chain.m_count < 2 || chain.m_vertices == nullptr) fail(where + "chain needs 2 or more vertices");
      for (int32 i = 0; i < chain.m_count; ++i)
        if (!finite(chain.m_vertices[i])) fail(where + "chain vertex not finite");
      return;
    }
    default:
      fail(where + "unsupported shape type " + std::to_string(static_cast<int>(shape.GetType())));
  }
}

b2AABB childBox(const b2Shape& shape, const b2Transform& xf, int32 child) {
  b2AABB box;
  shape.ComputeAABB(&box, xf, child);
  return box;
}

b2AABB expanded(const b2AABB& box, float margin) {
  b2AABB out;
  out.lowerBound = box.lowerBound - b2Vec2(margin, margin);
  out.upperBound = box.upperBound + b2Vec2(margin, margin);
  return out;
}

bool sameTransform(const b2Transform& a, const b2Transform& b) {
  return a.p.x == b.p.x && a.p.y == b.p.y && a.q.s == b.q.s && a.q.c == b.q.c;
}

Vec2 toSurge(b2Vec2 v) { return {v.x, v.y}; }

// Box2D 2.4 ray casts chains one-sided; contacts measure every edge two-sided, so the
// continuous check must too, or a chain wound the other way would not stop particles.
bool rayCastChild(const b2Fixture& fixture, const b2Transform& xf, int32 child, const b2RayCastInput& input,
                  b2RayCastOutput& output) {
  const b2Shape& shape = *fixture.GetShape();
  if (shape.GetType() != b2Shape::e_chain) return shape.RayCast(&output, input, xf, child);
  b2EdgeShape edge;
  static_cast<const b2ChainShape&>(shape).GetChildEdge(&edge, child);
  edge.m_oneSided = false;
  return edge.RayCast(&output, input, xf, 0);
}

}  // namespace

Bridge::Bridge(ParticleSystem& particles, b2World& world, BridgeOptions options)
    : particles_(particles), world_(world), options_(std::move(options)) {
  particles_.setBodyCoupling(this);
}

Bridge::~Bridge() {
  if (particles_.bodyCoupling() == this) particles_.setBodyCoupling(nullptr);
}

void Bridge::step(float timeStep, std::int32_t velocityIterations, std::int32_t positionIterations,
                  std::int32_t particleIterations) {
  if (world_.IsLocked()) fail("step: the world is locked (called from a Box2D callback?)");
  if (velocityIterations < 1 || positionIterations < 1) fail("step: Box2D iterations must be >= 1");
  listening_ = options_.onBeginContact || options_.onEndContact;
  if (particles_.asleep() && worldSignature() != signatureAsleep_) particles_.wake();
  particles_.step(timeStep, particleIterations);  // Validates the step; calls the BodyCoupling hooks.
  // Transforms before and after the world step; the body list is the same for both.
  recordTransforms(lastMotion_);
  world_.Step(timeStep, velocityIterations, positionIterations);
  std::size_t k = 0;
  for (const b2Body* body = world_.GetBodyList(); body != nullptr && k < lastMotion_.size(); body = body->GetNext())
    lastMotion_[k++].after = body->GetTransform();
  std::sort(lastMotion_.begin(), lastMotion_.end(), [](const Motion& a, const Motion& b) { return a.body < b.body; });
  if (particles_.asleep()) signatureAsleep_ = worldSignature();
  if (listening_) deliverContactEvents();
}

std::uint64_t Bridge::worldSignature() const {
  std::uint64_t hash = 1469598103934665603ull;
  const auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  };
  for (const b2Body* body = world_.GetBodyList(); body != nullptr; body = body->GetNext()) {
    const b2Transform& xf = body->GetTransform();
    const b2BodyType type = body->GetType();
    mix(&body, sizeof body), mix(&type, sizeof type);
    mix(&xf.p.x, sizeof(float)), mix(&xf.p.y, sizeof(float)), mix(&xf.q.s, sizeof(float)), mix(&xf.q.c, sizeof(float));
    for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) {
      const b2Filter& filter = f->GetFilterData();
      const bool sensor = f->IsSensor();
      mix(&f, sizeof f), mix(&sensor, sizeof sensor);
      mix(&filter.categoryBits, sizeof filter.categoryBits), mix(&filter.maskBits, sizeof filter.maskBits);
      mix(&filter.groupIndex, sizeof filter.groupIndex);
    }
  }
  return hash;
}

void Bridge::deliverContactEvents() {
  // The last substep's sorted order is the buffers' order after the step.
  std::vector<Touch> now;
  now.reserve(latestTouches_.size());
  for (const auto& [index, c] : latestTouches_) {
    if (c >= children_.size() || index >= particles_.particleCount()) continue;  // Never after a step that ran.
    const ParticleHandle handle = particles_.handleAt(index);
    const Child& child = children_[c];
    now.push_back({handle.slot, handle.generation, child.body, c, child.fixture, child.index});
  }
  const auto key = [](const Touch& t) { return std::tie(t.slot, t.generation, t.fixture, t.childIndex); };
  const auto byKey = [&](const Touch& a, const Touch& b) { return key(a) < key(b); };
  std::sort(now.begin(), now.end(), byKey);
  now.erase(std::unique(now.begin(), now.end(), [&](const Touch& a, const Touch& b) { return key(a) == key(b); }),
            now.end());
  std::vector<Touch> began, ended;
  std::set_difference(now.begin(), now.end(), touching_.begin(), touching_.end(), std::back_inserter(began), byKey);
  std::set_difference(touching_.begin(), touching_.end(), now.begin(), now.end(), std::back_inserter(ended), byKey);
  touching_ = std::move(now);
  // Delivery order: particle slot, then body and child in this step's numbering.
  const auto deliveryOrder = [](const Touch& a, const Touch& b) {
    return std::tie(a.slot, a.body, a.child) < std::tie(b.slot, b.body, b.child);
  };
  std::sort(began.begin(), began.end(), deliveryOrder);
  std::sort(ended.begin(), ended.end(), deliveryOrder);
  auto fixtureStillExists = [&](const Touch& t) {
    return std::any_of(children_.begin(), children_.end(), [&](const Child& c) { return c.fixture == t.fixture; });
  };
  if (options_.onBeginContact)
    for (const Touch& t : began) options_.onBeginContact({{t.slot, t.generation}, t.fixture, t.childIndex});
  if (options_.onEndContact) {
    for (const Touch& t : ended)
      if (fixtureStillExists(t)) options_.onEndContact({{t.slot, t.generation}, t.fixture, t.childIndex});
  }
}

void Bridge::recordTransforms(std::vector<Motion>& into) const {
  into.clear();
  for (const b2Body* body = world_.GetBodyList(); body != nullptr; body = body->GetNext())
    into.push_back({body, body->GetTransform(), body->GetTransform()});
}

void Bridge::beginStep(float /*timeStep*/, CoupledBodies& bodies) {
  // Check everything first: a refusal must leave the bridge and the particles unchanged.
  std::size_t bodyCount = 0;
  for (const b2Body* body = world_.GetBodyList(); body != nullptr; body = body->GetNext(), ++bodyCount) {
    const b2Transform& xf = body->GetTransform();
    if (!finite(xf.p) || !std::isfinite(xf.q.s) || !std::isfinite(xf.q.c))
      fail("body " + std::to_string(bodyCount) + " has a non-finite transform");
    if (!finite(body->GetLinearVelocity()) || !std::isfinite(body->GetAngularVelocity()))
      fail("body " + std::to_string(bodyCount) + " has a non-finite velocity");
    for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext())
      if (!f->IsSensor()) checkShape(*f->GetShape(), bodyCount);
  }

  bodies_.clear(), current_.clear(), previous_.clear(), startVelocity_.clear(), startAngularVelocity_.clear();
  children_.clear();
  bodies.resize(bodyCount);
  for (b2Body* body = world_.GetBodyList(); body != nullptr; body = body->GetNext()) {
    const auto index = static_cast<std::uint32_t>(bodies_.size());
    bodies_.push_back(body);
    const b2Transform xf = body->GetTransform();
    // The transform before the last world step, if the body is where that step left it.
    b2Transform before = xf;
    const auto found = std::lower_bound(lastMotion_.begin(), lastMotion_.end(), body,
                                        [](const Motion& m, const b2Body* b) { return m.body < b; });
    if (found != lastMotion_.end() && found->body == body && sameTransform(found->after, xf)) before = found->before;
    current_.push_back(xf), previous_.push_back(before);

    const bool dynamic = body->GetType() == b2_dynamicBody;
    const float mass = body->GetMass();
    const b2Vec2 localCenter = body->GetLocalCenter();
    const float centralInertia = body->GetInertia() - mass * b2Dot(localCenter, localCenter);
    const b2Vec2 center = body->GetWorldCenter();
    bodies.centerX[index] = center.x, bodies.centerY[index] = center.y;
    bodies.velocityX[index] = body->GetLinearVelocity().x, bodies.velocityY[index] = body->GetLinearVelocity().y;
    bodies.angularVelocity[index] = body->GetAngularVelocity();
    bodies.inverseMass[index] = dynamic && mass > 0.0f ? 1.0f / mass : 0.0f;
    bodies.inverseInertia[index] =
        dynamic && !body->IsFixedRotation() && centralInertia > 0.0f ? 1.0f / centralInertia : 0.0f;
    startVelocity_.push_back(body->GetLinearVelocity());
    startAngularVelocity_.push_back(body->GetAngularVelocity());

    for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) {
      if (f->IsSensor() || !filtersCollide(f->GetFilterData(), options_.particleFilter)) continue;
      const b2Shape& shape = *f->GetShape();
      for (int32 c = 0; c < shape.GetChildCount(); ++c) {
        Child child;
        child.fixture = f, child.index = c, child.body = index;
        child.box = childBox(shape, xf, c);
        child.sweptBox = child.box;
        child.sweptBox.Combine(childBox(shape, before, c));
        children_.push_back(child);
      }
    }
  }
  if (childRanges_.size() < children_.size()) {
    childRanges_.resize(children_.size());
    childContacts_.resize(children_.size());
    childHits_.resize(children_.size());
  }
}

bool Bridge::collides(const Child& child, const SubstepParticles& particles, std::uint32_t index) const {
  if (!(particles.flags[index] & kFixtureContactFilterParticle) || !options_.shouldCollide) return true;
  return options_.shouldCollide(*child.fixture, index);
}

void Bridge::findContacts(const SubstepParticles& particles, const CoupledBodies& bodies, BodyContacts& out) {
  const float diameter = particles.diameter;
  const float inverseDiameter = 1.0f / diameter;
  const float particleInverseMass = 1.0f / particles.particleMass;
  // Each child writes its own list; the lists are joined in child order.
  parallel::forEachTask(children_.size(), [&](std::size_t c) {
    const Child& child = children_[c];
    const b2Shape& shape = *child.fixture->GetShape();
    const b2Transform& xf = current_[child.body];
    const b2AABB box = expanded(child.box, diameter);
    std::vector<IndexRange>& ranges = childRanges_[c];
    BodyContacts& found = childContacts_[c];
    ranges.clear(), found.clear();
    particles.rangesInBox({box.lowerBound.x, box.lowerBound.y}, {box.upperBound.x, box.upperBound.y}, ranges);
    const float invMassBody = bodies.inverseMass[child.body];
    const float invInertiaBody = bodies.inverseInertia[child.body];
    const b2Vec2 center(bodies.centerX[child.body], bodies.centerY[child.body]);
    for (const IndexRange& range : ranges) {
      for (std::uint32_t i = range.begin; i < range.end; ++i) {
        const b2Vec2 p(particles.positionX[i], particles.positionY[i]);
        if (p.x < box.lowerBound.x || p.x > box.upperBound.x || p.y < box.lowerBound.y || p.y > box.upperBound.y)
          continue;
        const ShapeDistance sd = distanceToShape(shape, xf, child.index, p);
        if (!(sd.distance < diameter) || !collides(child, particles, i)) continue;
        const b2Vec2 n = -sd.normal;  // From the particle into the body.
        const float invMassParticle = (particles.flags[i] & kWallParticle) ? 0.0f : particleInverseMass;
        const float rn = b2Cross(p - center, n);
        const float inverse = invMassParticle + invMassBody + invInertiaBody * rn * rn;
        found.push(i, child.body, 1.0f - sd.distance * inverseDiameter, toSurge(n),
                   inverse > 0.0f ? 1.0f / inverse : 0.0f);
      }
    }
  });
  out.clear();
  contactChild_.clear();
  for (std::size_t c = 0; c < children_.size(); ++c) {
    out.append(childContacts_[c]);
    contactChild_.insert(contactChild_.end(), childContacts_[c].size(), static_cast<std::uint32_t>(c));
  }
  // BridgeOptions::strictContactCheck. Surge's distances are exact, so the surface test
  // rarely drops anything; the cap of 4 is what acts.
  if (options_.strictContactCheck) removeSpuriousContacts(particles, out);
  if (listening_) {
    latestTouches_.clear();
    for (std::size_t k = 0; k < out.size(); ++k) {
      const std::uint32_t i = out.particle[k];
      if (particles.flags[i] & kFixtureContactListenerParticle) latestTouches_.emplace_back(i, contactChild_[k]);
    }
  }
}

void Bridge::removeSpuriousContacts(const SubstepParticles& particles, BodyContacts& contacts) {
  constexpr std::size_t kMaxContactsPerParticle = 4;  // LiquidFun keeps its 3 + 1 nearest.
  const std::size_t n = contacts.size();
  contactOrder_.resize(n);
  for (std::size_t k = 0; k < n; ++k) contactOrder_[k] = static_cast<std::uint32_t>(k);
  // By particle, nearest (highest weight) first; ties in list order, so the result is fixed.
  std::sort(contactOrder_.begin(), contactOrder_.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (contacts.particle[a] != contacts.particle[b]) return contacts.particle[a] < contacts.particle[b];
    if (contacts.weight[a] != contacts.weight[b]) return contacts.weight[a] > contacts.weight[b];
    return a < b;
  });
  keepContact_.assign(n, 0);
  std::size_t rank = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t c = contactOrder_[k];
    rank = (k > 0 && contacts.particle[contactOrder_[k - 1]] == contacts.particle[c]) ? rank + 1 : 0;
    if (rank >= kMaxContactsPerParticle) continue;
    const std::uint32_t i = contacts.particle[c];
    const float distance = particles.diameter * (1.0f - contacts.weight[c]);
    const b2Vec2 surface(particles.positionX[i] + distance * contacts.normalX[c],
                         particles.positionY[i] + distance * contacts.normalY[c]);
    const Child& child = children_[contactChild_[c]];
    const b2Shape& shape = *child.fixture->GetShape();
    for (int32 j = 0; j < shape.GetChildCount(); ++j) {
      if (distanceToShape(shape, current_[child.body], j, surface).distance < b2_linearSlop) {
        keepContact_[c] = 1;
        break;
      }
    }
  }
  strictScratch_.clear();
  std::size_t kept = 0;
  for (std::size_t c = 0; c < n; ++c) {
    if (!keepContact_[c]) continue;
    contactChild_[kept++] = contactChild_[c];
    strictScratch_.push(contacts.particle[c], contacts.body[c], contacts.weight[c],
                        {contacts.normalX[c], contacts.normalY[c]}, contacts.mass[c]);
  }
  contactChild_.resize(kept);
  std::swap(contacts, strictScratch_);
}

void Bridge::collide(SubstepParticles& particles, CoupledBodies& bodies) {
  const float dt = particles.dt;
  const bool firstSubstep = particles.substep == 0;
  // Ray from where the particle was relative to the body (the body's previous transform on
  // the first substep) to where its velocity takes it.
  auto rayOf = [&](const Child& child, std::uint32_t i) {
    const b2Vec2 p(particles.positionX[i], particles.positionY[i]);
    const b2Vec2 v(particles.velocityX[i], particles.velocityY[i]);
    b2RayCastInput input;
    input.p1 = firstSubstep ? b2Mul(current_[child.body], b2MulT(previous_[child.body], p)) : p;
    input.p2 = p + dt * v;
    input.maxFraction = 1.0f;
    return input;
  };
  auto castRay = [&](const Child& child, std::uint32_t i, Hit& hit) {
    const b2RayCastInput input = rayOf(child, i);
    if (input.p1.x == input.p2.x && input.p1.y == input.p2.y) return false;
    b2RayCastOutput output;
    if (!rayCastChild(*child.fixture, current_[child.body], child.index, input, output)) return false;
    hit.particle = i;
    hit.point = (1.0f - output.fraction) * input.p1 + output.fraction * input.p2 + b2_linearSlop * output.normal;
    return true;
  };

  // Rays in parallel, one list per child.
  parallel::forEachTask(children_.size(), [&](std::size_t c) {
    const Child& child = children_[c];
    const b2AABB box = expanded(firstSubstep ? child.sweptBox : child.box, particles.diameter);
    std::vector<IndexRange>& ranges = childRanges_[c];
    std::vector<Hit>& hits = childHits_[c];
    ranges.clear(), hits.clear();
    particles.rangesInBox({box.lowerBound.x, box.lowerBound.y}, {box.upperBound.x, box.upperBound.y}, ranges);
    for (const IndexRange& range : ranges) {
      for (std::uint32_t i = range.begin; i < range.end; ++i) {
        if (particles.flags[i] & kWallParticle) continue;
        const float x = particles.positionX[i], y = particles.positionY[i];
        if (x < box.lowerBound.x || x > box.upperBound.x || y < box.lowerBound.y || y > box.upperBound.y) continue;
        Hit hit;
        if (castRay(child, i, hit) && collides(child, particles, i)) hits.push_back(hit);
      }
    }
  });

  // Applied in child order. A particle stopped by an earlier child has a new velocity, so
  // its ray against a later child is cast again from it.
  const float particleMass = particles.particleMass;
  auto stop = [&](const Child& child, const Hit& hit) {
    const std::uint32_t i = hit.particle;
    const b2Vec2 p(particles.positionX[i], particles.positionY[i]);
    const b2Vec2 v(particles.velocityX[i], particles.velocityY[i]);
    const b2Vec2 stopped = (1.0f / dt) * (hit.point - p);
    particles.velocityX[i] = stopped.x, particles.velocityY[i] = stopped.y;
    // The particle's lost momentum goes to the body, at the contact point.
    bodies.applyImpulse(child.body, {particleMass * (v.x - stopped.x), particleMass * (v.y - stopped.y)},
                        toSurge(hit.point));
  };
  if (stopped_.size() < particles.flags.size()) stopped_.resize(particles.flags.size(), 0);
  stoppedList_.clear();
  for (std::size_t c = 0; c < children_.size(); ++c) {
    for (Hit hit : childHits_[c]) {
      const std::uint32_t i = hit.particle;
      if (stopped_[i] && !castRay(children_[c], i, hit)) continue;
      if (!stopped_[i]) stopped_[i] = 1, stoppedList_.push_back(i);
      stop(children_[c], hit);
    }
  }
  // A stopped particle has a new velocity, which may cross a fixture its first ray missed
  // (a moving body pushing it toward a wall): check the stopped ones again against every
  // fixture near them, a few rounds, the last against static bodies only, so that whatever
  // squeezes a particle, it does not pass through the world's static geometry.
  constexpr int kRounds = 4;
  for (int round = 0; round < kRounds; ++round) {
    const bool staticOnly = round == kRounds - 1;
    bool changed = false;
    for (std::uint32_t i : stoppedList_) {
      const float x = particles.positionX[i], y = particles.positionY[i];
      for (const Child& child : children_) {
        if (staticOnly && bodies_[child.body]->GetType() != b2_staticBody) continue;
        const b2AABB box = expanded(firstSubstep ? child.sweptBox : child.box, particles.diameter);
        if (x < box.lowerBound.x || x > box.upperBound.x || y < box.lowerBound.y || y > box.upperBound.y) continue;
        Hit hit;
        if (!castRay(child, i, hit) || !collides(child, particles, i)) continue;
        stop(child, hit);
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (std::uint32_t i : stoppedList_) stopped_[i] = 0;
}

void Bridge::endStep(const CoupledBodies& bodies) {
  for (std::size_t k = 0; k < bodies_.size(); ++k) {
    b2Body* body = bodies_[k];
    if (body->GetType() != b2_dynamicBody) continue;
    const b2Vec2 v(bodies.velocityX[k], bodies.velocityY[k]);
    const float w = bodies.angularVelocity[k];
    if (v.x == startVelocity_[k].x && v.y == startVelocity_[k].y && w == startAngularVelocity_[k]) continue;
    body->SetAwake(true);
    body->SetLinearVelocity(v);
    body->SetAngularVelocity(w);
  }
}

}  // namespace surge::box2d
