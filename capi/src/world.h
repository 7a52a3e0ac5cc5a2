#pragma once
// A C API world: a scene (particle system, b2World and the bridge joining them, plus a scene
// file's emitters and motions) and the tables that give its bodies and fixtures handles.
// Worlds live in a process-wide table so that a stale or foreign surge_world_id is caught.

#include <box2d/b2_body.h>
#include <box2d/b2_fixture.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "scene_file.h"
#include "surge/surge.h"

namespace surge::capi {

/// What a world is doing now; calls check it (see Activity guards below).
enum class Activity : int {
  kIdle,      ///< Anything may be called.
  kStepping,  ///< Inside surge_world_step: nothing may be called on it.
  kQuerying,  ///< Inside a query callback: reads only.
};

/// Handles for objects the world does not number itself (Box2D bodies and fixtures). The
/// object's Box2D user data holds slot + 1, so events and queries map a pointer back.
template <class Object>
class HandleTable {
 public:
  struct Slot {
    Object* object = nullptr;
    std::uint32_t generation = 1;
    std::uintptr_t userData = 0;
  };

  /// Makes room so that add() cannot throw (call before creating the Box2D object).
  void reserveOne() {
    if (free_.empty()) slots_.reserve(slots_.size() + 1);
  }
  /// Registers `object` (after reserveOne). Returns {slot, generation}.
  std::pair<std::uint32_t, std::uint32_t> add(Object* object, std::uintptr_t userData) noexcept {
    std::uint32_t slot;
    if (!free_.empty()) {
      slot = free_.back();
      free_.pop_back();
    } else {
      slot = static_cast<std::uint32_t>(slots_.size());
      slots_.emplace_back();
    }
    slots_[slot].object = object;
    slots_[slot].userData = userData;
    object->GetUserData().pointer = slot + 1;
    return {slot, slots_[slot].generation};
  }
  /// The live object of (slot, generation), or nullptr.
  Object* find(std::uint32_t slot, std::uint32_t generation) const {
    if (slot >= slots_.size() || generation == 0 || slots_[slot].generation != generation) return nullptr;
    return slots_[slot].object;
  }
  /// The handle of a registered object.
  std::pair<std::uint32_t, std::uint32_t> handleOf(const Object* object) const {
    const std::uint32_t slot = static_cast<std::uint32_t>(const_cast<Object*>(object)->GetUserData().pointer - 1);
    return {slot, slots_[slot].generation};
  }
  std::uintptr_t userData(const Object* object) const { return slots_[handleOf(object).first].userData; }
  /// Frees the slot of a registered object (before Box2D destroys it). Needs one free-list
  /// entry of room: call reserveRelease() first.
  void release(const Object* object) noexcept {
    const std::uint32_t slot = handleOf(object).first;
    slots_[slot].object = nullptr;
    slots_[slot].userData = 0;
    if (++slots_[slot].generation == 0) slots_[slot].generation = 1;  // 0 is the null handle's.
    free_.push_back(slot);
  }
  void reserveRelease(std::size_t count) { free_.reserve(free_.size() + count); }

 private:
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_;
};

struct World {
  scenes::LoadedScene scene;  ///< world, particles, bridge; emitters and motions if from a file.
  bool fromSceneFile = false;
  HandleTable<b2Body> bodies;
  HandleTable<b2Fixture> fixtures;
  surge_fixture_filter_fn* fixtureFilter = nullptr;
  void* fixtureFilterContext = nullptr;

  // Contact events: collected during a step, published when it succeeds.
  std::vector<surge_contact_event> beginEvents, endEvents;
  std::vector<surge_destruction_event> destructionEvents;  // The last surge_world_take_destruction_events.
  std::vector<surge_particle_contact_event> particleBegin, particleEnd;  // The last step's, converted on request.
  std::vector<surge_particle_id> stuckCandidates;                        // The last surge_world_get_stuck_candidates.
  std::vector<surge_contact_event> pendingBegin, pendingEnd;

  ParticleSystem::ContactList contacts;  ///< Held for surge_world_get_particle_contacts.

  std::atomic<Activity> activity{Activity::kIdle};

  ParticleSystem& particles() { return *scene.particles; }
  b2World& box2d() { return *scene.world; }
  surge_body_id idOf(const b2Body* body) const {
    const auto [slot, generation] = bodies.handleOf(body);
    return {slot, generation};
  }
  surge_fixture_id idOf(const b2Fixture* fixture) const {
    const auto [slot, generation] = fixtures.handleOf(fixture);
    return {slot, generation};
  }
  /// The body of a handle, or a refusal (INVALID_HANDLE) naming `argument`.
  b2Body& body(surge_body_id id, const char* argument = "body");
  b2Fixture& fixture(surge_fixture_id id, const char* argument = "fixture");
  /// Registers every body and fixture of the b2World (a loaded scene's), in creation order.
  void registerExistingBodies();
  /// Replaces the bridge by one that also reports contact events and asks fixtureFilter.
  /// Only before the first step: a bridge keeps the bodies' last motion between steps.
  void attachBridge(box2d::BridgeOptions options);
};

/// Registers a world; returns its handle.
surge_world_id addWorld(std::unique_ptr<World> world);
/// The world of a handle, or nullptr for a null or stale one.
World* findWorld(surge_world_id id) noexcept;
/// Unregisters a world (its handle goes stale) and returns it, or nullptr if stale.
std::unique_ptr<World> takeWorld(surge_world_id id);

/// The world for a call that only reads: refuses a stale handle and a world that is stepping.
World& readable(surge_world_id id);
/// The world for a call that changes it: also refuses one inside a query callback.
World& changeable(surge_world_id id);

/// Sets a world's activity for a scope and restores the previous one.
class ActivityScope {
 public:
  ActivityScope(World& world, Activity activity) : world_(world), previous_(world.activity.exchange(activity)) {}
  ~ActivityScope() { world_.activity.store(previous_); }
  ActivityScope(const ActivityScope&) = delete;
  ActivityScope& operator=(const ActivityScope&) = delete;

 private:
  World& world_;
  Activity previous_;
};

/// Checks that the header a program was compiled with matches this library.
void requireVersion(std::int32_t headerVersion);

}  // namespace surge::capi
