// Events, once per step after the substeps: which listened particle pairs began and ended
// touching. The contacts are the last substep's, and after reorderCold the cold arrays (the
// handle slots) are in the same order as the indices the contacts hold.

#include <algorithm>
#include <iterator>

#include "stage_helpers.h"
#include "stage_table.h"

namespace surge::detail {

bool stageParticleContactEvents(SystemState& s) {
  const ParticleStore& p = s.particles;
  std::vector<ParticleSystem::ParticleContactEvent> now;
  const auto handleOf = [&](std::uint32_t i) { return ParticleHandle{p.slot[i], s.particleHandles.generation(p.slot[i])}; };
  for (std::size_t t = 0; t < s.tiles.size(); ++t) {
    const ContactBuffer& c = s.tileContacts[t];
    for (std::size_t k = 0; k < c.size(); ++k) {
      const std::uint32_t a = c.a[k], b = c.b[k];
      if (isPaddingContact(a, b) || !((p.flags[a] | p.flags[b]) & kParticleContactListenerParticle)) continue;
      ParticleHandle ha = handleOf(a), hb = handleOf(b);
      if (hb.slot < ha.slot) std::swap(ha, hb);
      now.push_back({ha, hb});
    }
  }
  std::sort(now.begin(), now.end());
  now.erase(std::unique(now.begin(), now.end()), now.end());
  s.particleContactsBegun.clear();
  s.particleContactsEnded.clear();
  std::set_difference(now.begin(), now.end(), s.touchingParticles.begin(), s.touchingParticles.end(),
                      std::back_inserter(s.particleContactsBegun));
  std::set_difference(s.touchingParticles.begin(), s.touchingParticles.end(), now.begin(), now.end(),
                      std::back_inserter(s.particleContactsEnded));
  s.touchingParticles = std::move(now);
  return true;
}

}  // namespace surge::detail
