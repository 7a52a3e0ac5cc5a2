// libFuzzer target: any bytes as a scene file. The loader must refuse bad input with a
// SceneError (or the engine's surge::Error), never crash, hang or take unbounded memory;
// a scene it accepts must step. Scenes of more than kMaxSteppedParticles particles are
// loaded but not stepped: a step's time grows with the particles (a mutated pitch can fill
// a dam break with over a million, two steps past the fuzzer's 20 s under AddressSanitizer),
// and large scenes are the large-scene tests' (tests/large_scene_test.cpp).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "scene_file.h"
#include "surge/error.h"
#include "surge/particle_system.h"

constexpr std::uint32_t kMaxSteppedParticles = 65536;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    surge::scenes::LoadedScene scene = surge::scenes::parseScene(text, "fuzz.json");
    if (scene.particles->particleCount() > kMaxSteppedParticles) return 0;
    for (int step = 0; step < 2; ++step) scene.step();
  } catch (const surge::scenes::SceneError&) {
  } catch (const surge::Error&) {
  }
  return 0;
}
