#include "body_solve.h"

#include <algorithm>
#include <cmath>

#include "surge/particle_flags.h"
#include "sorted_ranges.h"
#include "system_state.h"

namespace surge {

void CoupledBodies::resize(std::size_t n) {
  for (auto* v : {&centerX, &centerY, &velocityX, &velocityY, &angularVelocity, &inverseMass, &inverseInertia})
    v->resize(n);
}

Vec2 CoupledBodies::pointVelocity(std::uint32_t body, Vec2 p) const {
  const float w = angularVelocity[body];
  return {velocityX[body] - w * (p.y - centerY[body]), velocityY[body] + w * (p.x - centerX[body])};
}

void CoupledBodies::applyImpulse(std::uint32_t body, Vec2 impulse, Vec2 p) {
  const float invM = inverseMass[body];
  if (invM == 0.0f && inverseInertia[body] == 0.0f) return;
  velocityX[body] += invM * impulse.x;
  velocityY[body] += invM * impulse.y;
  angularVelocity[body] += inverseInertia[body] * cross({p.x - centerX[body], p.y - centerY[body]}, impulse);
}

void BodyContacts::clear() {
  particle.clear(), body.clear(), weight.clear(), normalX.clear(), normalY.clear(), mass.clear();
}

void BodyContacts::push(std::uint32_t particleIndex, std::uint32_t bodyIndex, float w, Vec2 normal,
                        float effectiveMass) {
  particle.push_back(particleIndex), body.push_back(bodyIndex), weight.push_back(w);
  normalX.push_back(normal.x), normalY.push_back(normal.y), mass.push_back(effectiveMass);
}

void BodyContacts::append(const BodyContacts& other) {
  particle.insert(particle.end(), other.particle.begin(), other.particle.end());
  body.insert(body.end(), other.body.begin(), other.body.end());
  weight.insert(weight.end(), other.weight.begin(), other.weight.end());
  normalX.insert(normalX.end(), other.normalX.begin(), other.normalX.end());
  normalY.insert(normalY.end(), other.normalY.begin(), other.normalY.end());
  mass.insert(mass.end(), other.mass.begin(), other.mass.end());
}

void SubstepParticles::rangesInBox(Vec2 lo, Vec2 hi, std::vector<IndexRange>& out) const {
  detail::sortedRangesInBox(*state_, lo, hi, out);
}

namespace detail {

void addBodyContactWeights(const BodyContacts& contacts, float* weight) {
  for (std::size_t k = 0; k < contacts.size(); ++k) weight[contacts.particle[k]] += contacts.weight[k];
}

namespace {
float inverseMassOf(std::uint32_t flags, float particleInverseMass) {
  return (flags & kWallParticle) ? 0.0f : particleInverseMass;
}
float inverseMassOf(std::uint32_t flags, const BodySolveParams& p) { return inverseMassOf(flags, p.particleInverseMass); }

// Adds f / m_p to the particle and -f to the body at the particle.
void exchange(std::size_t k, const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
              Vec2 f, float particleInverseMass) {
  const std::uint32_t a = contacts.particle[k];
  const float invM = inverseMassOf(particles.flags[a], particleInverseMass);
  particles.vx[a] += invM * f.x;
  particles.vy[a] += invM * f.y;
  bodies.applyImpulse(contacts.body[k], {-f.x, -f.y}, {particles.x[a], particles.y[a]});
}

Vec2 relativeVelocity(std::size_t k, const BodyContacts& contacts, const ParticleArrays& particles,
                      const CoupledBodies& bodies) {
  const std::uint32_t a = contacts.particle[k];
  const Vec2 bodyVelocity = bodies.pointVelocity(contacts.body[k], {particles.x[a], particles.y[a]});
  return {bodyVelocity.x - particles.vx[a], bodyVelocity.y - particles.vy[a]};
}
}  // namespace

void solveBodyPressure(const BodyContacts& contacts, const float* pressure, const ParticleArrays& particles,
                       CoupledBodies& bodies, const BodySolveParams& p) {
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::uint32_t a = contacts.particle[k];
    const float w = contacts.weight[k], m = contacts.mass[k];
    const float h = pressure[a] + p.pressurePerWeight * w;
    const float magnitude = p.velocityPerPressure * w * m * h;
    const Vec2 f = {magnitude * contacts.normalX[k], magnitude * contacts.normalY[k]};
    const float invM = inverseMassOf(particles.flags[a], p);
    particles.vx[a] -= invM * f.x;
    particles.vy[a] -= invM * f.y;
    bodies.applyImpulse(contacts.body[k], f, {particles.x[a], particles.y[a]});
  }
}

void solveBodyDamping(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                      const BodySolveParams& p) {
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const std::uint32_t a = contacts.particle[k];
    const Vec2 position = {particles.x[a], particles.y[a]};
    const Vec2 n = {contacts.normalX[k], contacts.normalY[k]};
    const Vec2 bodyVelocity = bodies.pointVelocity(contacts.body[k], position);
    const float vn = dot({bodyVelocity.x - particles.vx[a], bodyVelocity.y - particles.vy[a]}, n);
    if (!(vn < 0.0f)) continue;
    const float w = contacts.weight[k];
    const float damping = std::max(p.linearDamping * w, std::min(-p.quadraticDamping * vn, 0.5f));
    const float magnitude = damping * contacts.mass[k] * vn;
    const Vec2 f = {magnitude * n.x, magnitude * n.y};
    const float invM = inverseMassOf(particles.flags[a], p);
    particles.vx[a] += invM * f.x;
    particles.vy[a] += invM * f.y;
    bodies.applyImpulse(contacts.body[k], {-f.x, -f.y}, position);
  }
}

void solveBodyViscous(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                      float viscousStrength, float particleInverseMass) {
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (!(particles.flags[contacts.particle[k]] & kViscousParticle)) continue;
    const Vec2 v = relativeVelocity(k, contacts, particles, bodies);
    const float scale = std::min(viscousStrength * contacts.weight[k], 1.0f) * contacts.mass[k];
    exchange(k, contacts, particles, bodies, {scale * v.x, scale * v.y}, particleInverseMass);
  }
}

void solveBodyPowder(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                     float powderImpulse, float particleInverseMass) {
  constexpr float kMinWeight = 1.0f - 0.75f;  // 1 - LiquidFun's particle stride.
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (!(particles.flags[contacts.particle[k]] & kPowderParticle)) continue;
    const float w = contacts.weight[k];
    if (!(w > kMinWeight)) continue;
    const float magnitude = -powderImpulse * contacts.mass[k] * (w - kMinWeight);
    exchange(k, contacts, particles, bodies, {magnitude * contacts.normalX[k], magnitude * contacts.normalY[k]},
             particleInverseMass);
  }
}

void solveBodyExtraDamping(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                           float particleInverseMass) {
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (!(particles.flags[contacts.particle[k]] & kStaticPressureParticle)) continue;
    const Vec2 n = {contacts.normalX[k], contacts.normalY[k]};
    const float vn = dot(relativeVelocity(k, contacts, particles, bodies), n);
    if (!(vn < 0.0f)) continue;
    const float magnitude = 0.5f * contacts.mass[k] * vn;
    exchange(k, contacts, particles, bodies, {magnitude * n.x, magnitude * n.y}, particleInverseMass);
  }
}

}  // namespace detail
}  // namespace surge
