// Scene files: the loader `surge run` uses (tools/scene_file), into a C API world.
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "checks.h"
#include "errors.h"
#include "scene_file.h"
#include "world.h"

using namespace surge;
using namespace surge::capi;

namespace {

struct SceneRequest {
  std::map<std::string, double> overrides;
  int threads = 0;
};

SceneRequest readSceneDef(const surge_scene_def* def) {
  const surge_scene_def& d = requireDef(def, "def", "surge_default_scene_def");
  if (d.thread_count < 0 || d.thread_count > 256)
    refuse(SURGE_ERROR_INVALID_ARGUMENT,
           "def.thread_count: must be in [0, 256] (0 keeps the file's), not " + std::to_string(d.thread_count));
  SceneRequest request;
  request.threads = d.thread_count;
  if (d.override_count > 0) {
    requirePointer(d.override_names, "def.override_names");
    requirePointer(d.override_values, "def.override_values");
  }
  for (uint32_t k = 0; k < d.override_count; ++k) {
    const std::string where = "[" + std::to_string(k) + "]";
    if (d.override_names[k] == nullptr)
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "def.override_names" + where + ": must not be NULL");
    if (!std::isfinite(d.override_values[k]))
      refuse(SURGE_ERROR_INVALID_ARGUMENT, "def.override_values" + where + ": must be finite");
    request.overrides[d.override_names[k]] = d.override_values[k];
  }
  return request;
}

surge_world_id adopt(scenes::LoadedScene scene, const surge_scene_def& def) {
  auto world = std::make_unique<World>();
  world->scene = std::move(scene);
  world->fromSceneFile = true;
  world->fixtureFilter = def.fixture_filter;
  world->fixtureFilterContext = def.fixture_filter_context;
  world->registerExistingBodies();
  // Nothing has stepped yet, so a new bridge with the loader's options is the same bridge
  // plus the C API's event collection.
  world->attachBridge(world->scene.bridge->options());
  return addWorld(std::move(world));
}

World& sceneWorld(surge_world_id id, bool change) {
  World& world = change ? changeable(id) : readable(id);
  if (!world.fromSceneFile)
    refuse(SURGE_ERROR_INVALID_STATE, "world: was not loaded from a scene file (surge_scene_load)");
  return world;
}

}  // namespace

extern "C" {

surge_scene_def surge_default_scene_def(void) {
  surge_scene_def def{};
  def.thread_count = 0;
  def.override_names = nullptr;
  def.override_values = nullptr;
  def.override_count = 0;
  def.fixture_filter = nullptr;
  def.fixture_filter_context = nullptr;
  def.internal_value = kDefCookie;
  return def;
}

surge_status surge_scene_load_with_version(const char* path, const surge_scene_def* def, int32_t header_version,
                                           surge_world_id* out) {
  return guard("surge_scene_load", [&] {
    requireVersion(header_version);
    requirePointer(path, "path");
    const SceneRequest request = readSceneDef(def);
    requirePointer(out, "out");
    const std::filesystem::path file(reinterpret_cast<const char8_t*>(path));  // UTF-8.
    *out = adopt(scenes::loadScene(file, request.overrides, request.threads), *def);
  });
}

surge_status surge_scene_parse_with_version(const char* text, size_t length, const char* source_name,
                                            const surge_scene_def* def, int32_t header_version, surge_world_id* out) {
  return guard("surge_scene_parse", [&] {
    requireVersion(header_version);
    if (length > 0) requirePointer(text, "text");
    requirePointer(source_name, "source_name");
    const SceneRequest request = readSceneDef(def);
    requirePointer(out, "out");
    const std::string_view json(length > 0 ? text : "", length);
    *out = adopt(scenes::parseScene(json, source_name, request.overrides, request.threads), *def);
  });
}

surge_status surge_world_get_scene_info(surge_world_id world, surge_scene_info* out) {
  return guard("surge_world_get_scene_info", [&] {
    const scenes::LoadedScene& s = sceneWorld(world, false).scene;
    requirePointer(out, "out");
    *out = {s.name.c_str(),
            s.description.c_str(),
            s.dt,
            s.duration,
            s.hasBounds,
            {capi::toC(s.boundsLower), capi::toC(s.boundsUpper)},
            static_cast<uint32_t>(s.emitters.size()),
            static_cast<uint32_t>(s.motions.size())};
  });
}

surge_status surge_world_step_scene(surge_world_id world) {
  return guard("surge_world_step_scene", [&] {
    World& w = sceneWorld(world, true);
    w.pendingBegin.clear();
    w.pendingEnd.clear();
    {
      const ActivityScope stepping(w, Activity::kStepping);
      w.scene.step();
    }
    w.beginEvents.swap(w.pendingBegin);
    w.endEvents.swap(w.pendingEnd);
  });
}

}  // extern "C"
