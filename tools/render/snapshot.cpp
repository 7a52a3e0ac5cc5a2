#include "snapshot.h"

#include "surge/particle_flags.h"

namespace surge::render {

ParticleSnapshot takeSnapshot(const ParticleSystem& system) {
  ParticleSnapshot s;
  s.time = system.time();
  const auto xs = system.positionX(), ys = system.positionY();
  const auto vxs = system.velocityX(), vys = system.velocityY();
  s.x.assign(xs.begin(), xs.end());
  s.y.assign(ys.begin(), ys.end());
  s.vx.assign(vxs.begin(), vxs.end());
  s.vy.assign(vys.begin(), vys.end());
  const auto flags = system.flags();
  s.wall.resize(flags.size());
  for (std::size_t i = 0; i < flags.size(); ++i) s.wall[i] = (flags[i] & kWallParticle) != 0 ? 1 : 0;
  return s;
}

}  // namespace surge::render
