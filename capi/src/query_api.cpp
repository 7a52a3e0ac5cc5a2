// Contact events and queries (particles in a box, fixtures in a box, ray casts). While a
// query callback runs, the world is marked as querying: reads are allowed, changes refused.
#include <box2d/b2_fixture.h>
#include <box2d/b2_world.h>
#include <box2d/b2_world_callbacks.h>

#include <cmath>
#include <string>

#include "checks.h"
#include "errors.h"
#include "world.h"

using namespace surge;
using namespace surge::capi;

namespace {

void requireBox(surge_aabb aabb) {
  requireFinite(aabb.lower, "aabb.lower");
  requireFinite(aabb.upper, "aabb.upper");
  if (!(aabb.lower.x <= aabb.upper.x && aabb.lower.y <= aabb.upper.y))
    refuse(SURGE_ERROR_INVALID_ARGUMENT,
           "aabb: lower " + describe(aabb.lower) + " is not <= upper " + describe(aabb.upper));
}

class FixtureQuery final : public b2QueryCallback {
 public:
  FixtureQuery(const World& world, surge_fixture_query_fn* fn, void* context)
      : world_(world), fn_(fn), context_(context) {}
  bool ReportFixture(b2Fixture* fixture) override { return fn_(context_, world_.idOf(fixture)); }

 private:
  const World& world_;
  surge_fixture_query_fn* fn_;
  void* context_;
};

class RayCast final : public b2RayCastCallback {
 public:
  RayCast(const World& world, surge_ray_cast_fn* fn, void* context) : world_(world), fn_(fn), context_(context) {}
  float ReportFixture(b2Fixture* fixture, const b2Vec2& point, const b2Vec2& normal, float fraction) override {
    const float answer = fn_(context_, world_.idOf(fixture), capi::toC(point), capi::toC(normal), fraction);
    return std::isnan(answer) ? 1.0f : answer;  // A NaN answer is treated as "go on".
  }

 private:
  const World& world_;
  surge_ray_cast_fn* fn_;
  void* context_;
};

}  // namespace

extern "C" {

surge_status surge_world_get_contact_events(surge_world_id world, surge_contact_events* out) {
  return guard("surge_world_get_contact_events", [&] {
    const World& w = readable(world);
    requirePointer(out, "out");
    *out = {w.beginEvents.empty() ? nullptr : w.beginEvents.data(), static_cast<uint32_t>(w.beginEvents.size()),
            w.endEvents.empty() ? nullptr : w.endEvents.data(), static_cast<uint32_t>(w.endEvents.size())};
  });
}

surge_status surge_world_take_destruction_events(surge_world_id world, const surge_destruction_event** events,
                                                uint32_t* count) {
  return guard("surge_world_take_destruction_events", [&] {
    World& w = changeable(world);
    requirePointer(events, "events");
    requirePointer(count, "count");
    w.destructionEvents.clear();
    for (const ParticleSystem::DestructionEvent& e : w.particles().takeDestructionEvents())
      w.destructionEvents.push_back({capi::toC(e.particle), e.userData, {e.position.x, e.position.y}});
    *events = w.destructionEvents.empty() ? nullptr : w.destructionEvents.data();
    *count = static_cast<uint32_t>(w.destructionEvents.size());
  });
}

surge_status surge_world_query_particles(surge_world_id world, surge_aabb aabb, surge_particle_query_fn* fn,
                                         void* context) {
  return guard("surge_world_query_particles", [&] {
    World& w = readable(world);
    requireBox(aabb);
    requirePointer(fn, "fn");
    const ParticleSystem& system = w.particles();
    // The grid's query is strict; grown a little, then held to the inclusive box here.
    const float grow = system.def().radius;
    const std::vector<std::uint32_t> near = system.queryAabb(
        Aabb{{aabb.lower.x - grow, aabb.lower.y - grow}, {aabb.upper.x + grow, aabb.upper.y + grow}});
    const ActivityScope querying(w, Activity::kQuerying);
    const std::span<const float> x = system.positionX(), y = system.positionY();
    for (const std::uint32_t i : near) {
      if (x[i] >= aabb.lower.x && x[i] <= aabb.upper.x && y[i] >= aabb.lower.y && y[i] <= aabb.upper.y)
        if (!fn(context, capi::toC(system.handleAt(i)), i)) return;
    }
  });
}

surge_status surge_world_query_fixtures(surge_world_id world, surge_aabb aabb, surge_fixture_query_fn* fn,
                                        void* context) {
  return guard("surge_world_query_fixtures", [&] {
    World& w = readable(world);
    requireBox(aabb);
    requirePointer(fn, "fn");
    const ActivityScope querying(w, Activity::kQuerying);
    FixtureQuery query(w, fn, context);
    b2AABB box;
    box.lowerBound = toBox2D(aabb.lower);
    box.upperBound = toBox2D(aabb.upper);
    w.box2d().QueryAABB(&query, box);
  });
}

surge_status surge_world_ray_cast(surge_world_id world, surge_vec2 p1, surge_vec2 p2, surge_ray_cast_fn* fn,
                                  void* context) {
  return guard("surge_world_ray_cast", [&] {
    World& w = readable(world);
    requireFinite(p1, "p1");
    requireFinite(p2, "p2");
    requirePointer(fn, "fn");
    // b2DynamicTree::RayCast asserts a ray of positive length (and normalises it).
    const b2Vec2 d = toBox2D(p2) - toBox2D(p1);
    if (!(d.LengthSquared() > 0.0f) || !std::isfinite(d.LengthSquared()))
      refuse(SURGE_ERROR_INVALID_ARGUMENT,
             "p2: must differ from p1 by a finite, non-zero length (p1 " + describe(p1) + ", p2 " + describe(p2) + ")");
    const ActivityScope querying(w, Activity::kQuerying);
    RayCast cast(w, fn, context);
    w.box2d().RayCast(&cast, toBox2D(p1), toBox2D(p2));
  });
}

}  // extern "C"
