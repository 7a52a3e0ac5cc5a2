#include "rigid_damping.h"

#include <algorithm>

#include "rigid_groups.h"
#include "step/features.h"
#include "surge/parallel/parallel_for.h"
#include "surge/particle_flags.h"
#include "system_state.h"

namespace surge::detail {
namespace {

constexpr std::size_t kWriteBackChunk = 16384;

// One side of a damping contact: inverse mass, inverse inertia and lever arm along n.
struct Side {
  float inverseMass = 0.0f, inverseInertia = 0.0f, lever = 0.0f;
};

double crossProduct(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

void markRigidParticles(SystemState& s) {
  const ParticleStore& p = s.particles;
  const std::uint32_t* flags = p.flags.data();
  const std::int32_t* group = p.group.data();
  const std::span<const std::int32_t> rigidIndex = s.groupTables.rigidIndex;
  s.rigidDamping.rigidOf.resize(p.size());
  std::int32_t* rigidOf = s.rigidDamping.rigidOf.data();
  parallel::forEachChunk(p.size(), kWriteBackChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) rigidOf[i] = rigidGroupOf(group[i], flags[i], rigidIndex);
  });
}

bool solveRigidDamping(SystemState& s) {
  ParticleStore& p = s.particles;
  const float* x = p.positionX.data();
  const float* y = p.positionY.data();
  float* vx = p.velocityX.data();
  float* vy = p.velocityY.data();
  const std::uint32_t* flags = p.flags.data();
  const std::span<const std::int32_t> rigidIndex = s.groupTables.rigidIndex;
  std::vector<RigidMotion>& motions = s.rigidMotions;
  computeRigidMotions(p.group.span(), rigidIndex, s.groupTables.rigidCount, flags, x, y, vx, vy, s.substep.dt,
                      s.rigidSums, motions);
  s.rigidMotionsBefore.assign(motions.begin(), motions.end());
  const float particleMass = s.substep.particleMass;
  const float damping = s.def.dampingStrength;
  bool changed = false;

  const std::int32_t* rigidOfParticle = s.rigidDamping.rigidOf.data();  // markRigidParticles'.
  const auto rigidOf = [&](std::uint32_t i) { return rigidOfParticle[i]; };
  const auto groupSide = [&](const RigidMotion& m, double px, double py, float nx, float ny) {
    Side side;
    side.inverseMass = m.count > 0 ? static_cast<float>(1.0 / (m.count * particleMass)) : 0.0f;
    side.inverseInertia = m.inertia > 0 ? static_cast<float>(1.0 / (m.inertia * particleMass)) : 0.0f;
    side.lever = static_cast<float>(crossProduct(px - m.centerX, py - m.centerY, nx, ny));
    return side;
  };
  const auto particleSide = [&](std::uint32_t i) {
    Side side;
    side.inverseMass = (flags[i] & kWallParticle) ? 0.0f : 1.0f / particleMass;
    return side;
  };
  const auto impulseOf = [](const Side& a, const Side& b, float vn) {
    const float inverse = a.inverseMass + a.inverseInertia * a.lever * a.lever + b.inverseMass +
                          b.inverseInertia * b.lever * b.lever;
    return inverse > 0.0f ? vn / inverse : 0.0f;
  };
  const auto pushGroup = [&](RigidMotion& m, const Side& side, float f, float nx, float ny) {
    m.velocityX += f * side.inverseMass * nx, m.velocityY += f * side.inverseMass * ny;
    m.angularVelocity += f * side.lever * side.inverseInertia;
  };

  // Body contacts of rigid groups' particles.
  if (s.features & kFeatureBodies) {
    const BodyContacts& contacts = s.bodyContacts;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const std::uint32_t a = contacts.particle[k];
      const std::int32_t r = rigidOf(a);
      if (r < 0) continue;
      RigidMotion& m = motions[static_cast<std::size_t>(r)];
      const std::uint32_t body = contacts.body[k];
      const float nx = contacts.normalX[k], ny = contacts.normalY[k];
      const Vec2 point = {x[a], y[a]};
      const Vec2 bodyVelocity = s.bodies.pointVelocity(body, point);
      float gx, gy;
      rigidVelocityAt(m, point.x, point.y, gx, gy);
      const float vn = (bodyVelocity.x - gx) * nx + (bodyVelocity.y - gy) * ny;
      if (!(vn < 0.0f)) continue;
      const Side groupSideA = groupSide(m, point.x, point.y, nx, ny);
      Side bodySide;
      bodySide.inverseMass = s.bodies.inverseMass[body], bodySide.inverseInertia = s.bodies.inverseInertia[body];
      bodySide.lever = static_cast<float>(
          crossProduct(point.x - s.bodies.centerX[body], point.y - s.bodies.centerY[body], nx, ny));
      const float f = damping * std::min(contacts.weight[k], 1.0f) * impulseOf(groupSideA, bodySide, vn);
      pushGroup(m, groupSideA, f, nx, ny);
      s.bodies.applyImpulse(body, {-f * nx, -f * ny}, point);
      changed = true;
    }
  }

  // Particle contacts between groups, one of them at least rigid (the material listing's
  // `rigid` lists), solved serially in tile and slot order.
  const std::size_t tileCount = s.tiles.size();  // Buffers past it are stale.
  for (std::size_t t = 0; t < tileCount; ++t) {
    const ContactBuffer& contacts = s.tileContacts[t];
    for (const std::uint32_t k : s.tileMaterials[t].rigid) {
      const std::uint32_t a = contacts.a[k], b = contacts.b[k];
      const std::int32_t ra = rigidOf(a), rb = rigidOf(b);
      const float nx = contacts.normalX[k], ny = contacts.normalY[k];
      const float px = 0.5f * (x[a] + x[b]), py = 0.5f * (y[a] + y[b]);
      float vax = vx[a], vay = vy[a], vbx = vx[b], vby = vy[b];
      if (ra >= 0) rigidVelocityAt(motions[static_cast<std::size_t>(ra)], px, py, vax, vay);
      if (rb >= 0) rigidVelocityAt(motions[static_cast<std::size_t>(rb)], px, py, vbx, vby);
      const float vn = (vbx - vax) * nx + (vby - vay) * ny;
      if (!(vn < 0.0f)) continue;
      const Side sideA = ra >= 0 ? groupSide(motions[static_cast<std::size_t>(ra)], px, py, nx, ny) : particleSide(a);
      const Side sideB = rb >= 0 ? groupSide(motions[static_cast<std::size_t>(rb)], px, py, nx, ny) : particleSide(b);
      const float f = damping * contacts.weight[k] * impulseOf(sideA, sideB, vn);
      if (ra >= 0) {
        pushGroup(motions[static_cast<std::size_t>(ra)], sideA, f, nx, ny);
      } else {
        vx[a] += f * sideA.inverseMass * nx, vy[a] += f * sideA.inverseMass * ny;
      }
      if (rb >= 0) {
        pushGroup(motions[static_cast<std::size_t>(rb)], sideB, -f, nx, ny);
      } else {
        vx[b] -= f * sideB.inverseMass * nx, vy[b] -= f * sideB.inverseMass * ny;
      }
      changed = true;
    }
  }
  if (!changed) return false;

  // Each rigid group's change of motion, given to its particles.
  parallel::forEachChunk(p.size(), kWriteBackChunk, [&](std::size_t begin, std::size_t end, std::size_t) {
    for (std::size_t i = begin; i < end; ++i) {
      const std::int32_t r = rigidOf(static_cast<std::uint32_t>(i));
      if (r < 0) continue;
      const RigidMotion& now = motions[static_cast<std::size_t>(r)];
      const RigidMotion& before = s.rigidMotionsBefore[static_cast<std::size_t>(r)];
      const double dw = now.angularVelocity - before.angularVelocity;
      const double rx = x[i] - now.centerX, ry = y[i] - now.centerY;
      vx[i] = static_cast<float>(vx[i] + (now.velocityX - before.velocityX) - dw * ry);
      vy[i] = static_cast<float>(vy[i] + (now.velocityY - before.velocityY) + dw * rx);
    }
  });
  return true;
}

}  // namespace surge::detail
