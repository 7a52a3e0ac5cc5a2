#include "world.h"

#include <algorithm>
#include <deque>
#include <mutex>
#include <string>

#include "checks.h"
#include "errors.h"

namespace surge::capi {
namespace {

struct WorldSlot {
  std::unique_ptr<World> world;
  std::uint32_t generation = 1;
};

// Process-wide; never destroyed, so a world the program did not destroy is left to the
// operating system at exit instead of being torn down after the libraries it uses (TBB).
struct WorldTable {
  std::mutex mutex;
  std::deque<WorldSlot> slots;  // A deque: lookups hold no reference across a resize anyway.
  std::vector<std::uint32_t> free;
};

WorldTable& table() {
  static WorldTable* const instance = new WorldTable;
  return *instance;
}

}  // namespace

surge_world_id addWorld(std::unique_ptr<World> world) {
  WorldTable& t = table();
  const std::lock_guard lock(t.mutex);
  t.free.reserve(t.slots.size() + 1);  // So takeWorld's push_back cannot throw.
  std::uint32_t slot;
  if (!t.free.empty()) {
    slot = t.free.back();
    t.free.pop_back();
  } else {
    slot = static_cast<std::uint32_t>(t.slots.size());
    t.slots.emplace_back();
  }
  t.slots[slot].world = std::move(world);
  return {slot, t.slots[slot].generation};
}

World* findWorld(surge_world_id id) noexcept {
  WorldTable& t = table();
  const std::lock_guard lock(t.mutex);
  if (id.generation == 0 || id.slot >= t.slots.size()) return nullptr;
  const WorldSlot& slot = t.slots[id.slot];
  return slot.generation == id.generation ? slot.world.get() : nullptr;
}

std::unique_ptr<World> takeWorld(surge_world_id id) {
  WorldTable& t = table();
  const std::lock_guard lock(t.mutex);
  if (id.generation == 0 || id.slot >= t.slots.size()) return nullptr;
  WorldSlot& slot = t.slots[id.slot];
  if (slot.generation != id.generation || !slot.world) return nullptr;
  std::unique_ptr<World> world = std::move(slot.world);
  if (++slot.generation == 0) slot.generation = 1;
  t.free.push_back(id.slot);
  return world;
}

World& readable(surge_world_id id) {
  World* world = findWorld(id);
  if (world == nullptr) refuse(SURGE_ERROR_INVALID_HANDLE, "world: null or stale handle (destroyed world?)");
  if (world->activity.load() == Activity::kStepping)
    refuse(SURGE_ERROR_INVALID_STATE,
           "world: is stepping (no call on a world is allowed from inside its step, e.g. from a fixture filter)");
  return *world;
}

World& changeable(surge_world_id id) {
  World& world = readable(id);
  if (world.activity.load() == Activity::kQuerying)
    refuse(SURGE_ERROR_INVALID_STATE,
           "world: is inside a query or ray-cast callback, which may read the world but not change it");
  return world;
}

b2Body& World::body(surge_body_id id, const char* argument) {
  b2Body* body = bodies.find(id.slot, id.generation);
  if (body == nullptr) refuse(SURGE_ERROR_INVALID_HANDLE, std::string(argument) + ": null or stale body handle");
  return *body;
}

b2Fixture& World::fixture(surge_fixture_id id, const char* argument) {
  b2Fixture* fixture = fixtures.find(id.slot, id.generation);
  if (fixture == nullptr) refuse(SURGE_ERROR_INVALID_HANDLE, std::string(argument) + ": null or stale fixture handle");
  return *fixture;
}

void World::registerExistingBodies() {
  // Box2D keeps its lists newest first.
  std::vector<b2Body*> created;
  for (b2Body* b = box2d().GetBodyList(); b != nullptr; b = b->GetNext()) created.push_back(b);
  std::reverse(created.begin(), created.end());
  for (b2Body* b : created) {
    bodies.reserveOne();
    bodies.add(b, 0);
    std::vector<b2Fixture*> attached;
    for (b2Fixture* f = b->GetFixtureList(); f != nullptr; f = f->GetNext()) attached.push_back(f);
    std::reverse(attached.begin(), attached.end());
    for (b2Fixture* f : attached) {
      fixtures.reserveOne();
      fixtures.add(f, 0);
    }
  }
}

void World::attachBridge(box2d::BridgeOptions options) {
  options.onBeginContact = [this](const box2d::FixtureContactEvent& e) {
    pendingBegin.push_back({toC(e.particle), idOf(e.fixture->GetBody()), idOf(e.fixture), e.childIndex});
  };
  options.onEndContact = [this](const box2d::FixtureContactEvent& e) {
    pendingEnd.push_back({toC(e.particle), idOf(e.fixture->GetBody()), idOf(e.fixture), e.childIndex});
  };
  if (fixtureFilter != nullptr) {
    options.shouldCollide = [this](const b2Fixture& fixture, std::uint32_t particleIndex) {
      return fixtureFilter(fixtureFilterContext, idOf(&fixture), particleIndex);
    };
  }
  scene.bridge.reset();  // Detaches the old one from the particle system first.
  scene.bridge = std::make_unique<box2d::Bridge>(*scene.particles, *scene.world, std::move(options));
}

void requireVersion(std::int32_t headerVersion) {
  const std::int32_t major = headerVersion / 1000000, minor = headerVersion / 1000 % 1000;
  // Before 1.0 every minor version may break the ABI; from 1.0 a newer library of the same
  // major version serves programs built against an older minor version.
  const bool ok =
      major == SURGE_VERSION_MAJOR && (major == 0 ? minor == SURGE_VERSION_MINOR : minor <= SURGE_VERSION_MINOR);
  if (!ok)
    refuse(SURGE_ERROR_INVALID_STATE, "header_version: the program was compiled against Surge " +
                                          std::to_string(major) + "." + std::to_string(minor) + "." +
                                          std::to_string(headerVersion % 1000) + " but the library is " +
                                          SURGE_VERSION_STRING + ": rebuild it against this library's header");
}

}  // namespace surge::capi
