#include "state_hash.h"

#include <box2d/b2_body.h>

#include <algorithm>
#include <bit>
#include <utility>
#include <vector>

namespace surge::scenes {
namespace {

struct Fnv1a {
  std::uint64_t h = 14695981039346656037ull;
  void mix(std::uint32_t word) {
    for (int byte = 0; byte < 4; ++byte) {
      h ^= (word >> (8 * byte)) & 0xFFu;
      h *= 1099511628211ull;
    }
  }
  void mix(float value) { mix(std::bit_cast<std::uint32_t>(value)); }
};

void mixParticles(Fnv1a& hash, const ParticleSystem& system) {
  const std::uint32_t n = system.particleCount();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> bySlot(n);  // (slot, index)
  for (std::uint32_t i = 0; i < n; ++i) bySlot[i] = {system.handleAt(i).slot, i};
  std::sort(bySlot.begin(), bySlot.end());
  hash.mix(n);
  for (const auto& [slot, i] : bySlot) {
    hash.mix(slot);
    hash.mix(system.handleAt(i).generation);
    hash.mix(system.positionX()[i]);
    hash.mix(system.positionY()[i]);
    hash.mix(system.velocityX()[i]);
    hash.mix(system.velocityY()[i]);
  }
}

}  // namespace

std::uint64_t particleStateHash(const ParticleSystem& system) {
  Fnv1a hash;
  mixParticles(hash, system);
  return hash.h;
}

std::uint64_t sceneStateHash(const ParticleSystem& system, const b2World& world) {
  Fnv1a hash;
  mixParticles(hash, system);
  for (const b2Body* body = world.GetBodyList(); body != nullptr; body = body->GetNext()) {
    hash.mix(body->GetPosition().x), hash.mix(body->GetPosition().y), hash.mix(body->GetAngle());
    hash.mix(body->GetLinearVelocity().x), hash.mix(body->GetLinearVelocity().y);
    hash.mix(body->GetAngularVelocity());
  }
  return hash.h;
}

}  // namespace surge::scenes
