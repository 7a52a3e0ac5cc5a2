// libFuzzer target: any bytes as a scene file. The loader must refuse bad input with a
// SceneError (or the engine's surge::Error), never crash, hang or take unbounded memory;
// a scene it accepts must step.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene_file.h"
#include "surge/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    surge::scenes::LoadedScene scene = surge::scenes::parseScene(text, "fuzz.json");
    for (int step = 0; step < 2; ++step) scene.step();
  } catch (const surge::scenes::SceneError&) {
  } catch (const surge::Error&) {
  }
  return 0;
}
