#pragma once
// Small scene files written inline by the scene tests.

#include <string>

#include "scene_file.h"

namespace surge::scenes::testing {

/// A minimal scene file with `fields` (JSON members, comma-separated) after its header.
inline std::string scene(const std::string& fields) {
  return R"({"format": "surge-scene-1", "name": "t", )" + fields + "}";
}

/// The loader's message for `json` (as file "t.json"), or "no error".
inline std::string errorOf(const std::string& json) {
  try {
    parseScene(json, "t.json");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace surge::scenes::testing
