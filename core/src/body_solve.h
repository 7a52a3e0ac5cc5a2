#pragma once
// The particle side of particle-body contacts (LiquidFun's body-contact terms of
// ComputeWeight, SolvePressure and SolveDamping in b2ParticleSystem.cpp). Body contacts are few
// (the particles touching bodies), so they run on one thread, in contact order: that order
// fixes the sums on particles and bodies alike.

#include <cstdint>

#include "surge/body_coupling.h"

namespace surge::detail {

struct SystemState;

/// Makes the SubstepParticles of a substep, whose constructor is private: a coupling is
/// handed views of the system's state, it cannot make them. The caller fills the public fields.
struct SubstepParticlesAccess {
  static SubstepParticles make(const SystemState& state) {
    SubstepParticles view;
    view.state_ = &state;
    return view;
  }
};

/// weight[p] += w for every body contact.
void addBodyContactWeights(const BodyContacts& contacts, float* weight);

struct BodySolveParams {
  float velocityPerPressure = 0.0f;  // dt / (density D).
  float pressurePerWeight = 0.0f;    // pressureStrength * p_c.
  float linearDamping = 0.0f;        // dampingStrength.
  float quadraticDamping = 0.0f;     // 1 / v_c.
  float particleInverseMass = 0.0f;  // Of a movable particle; wall particles have 0.
};

struct ParticleArrays {
  const float* x;
  const float* y;
  float* vx;
  float* vy;
  const std::uint32_t* flags;
};

/// Pressure against bodies: f = dt / (density D) * w * m * (h_p + pressureStrength p_c w) * n,
/// v_p -= f / m_p, and +f on the body at the particle.
void solveBodyPressure(const BodyContacts& contacts, const float* pressure, const ParticleArrays& particles,
                       CoupledBodies& bodies, const BodySolveParams& p);

/// Damping against bodies, from the body's velocity at the particle:
/// vn = (v_body(p) - v_p) . n; if vn < 0, f = max(dampingStrength w, min(-vn / v_c, 0.5)) m vn n,
/// v_p += f / m_p, and -f on the body.
void solveBodyDamping(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                      const BodySolveParams& p);

/// Viscosity against bodies, for viscous particles: f = min(viscousStrength w, 1) m (v_body(p) - v_p),
/// v_p += f / m_p, and -f on the body. (The cap at 1, which LiquidFun lacks, stops a
/// contact from reversing the relative velocity it damps.)
void solveBodyViscous(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                      float viscousStrength, float particleInverseMass);

/// Powder against bodies, for powder particles with w > 0.25:
/// f = powderStrength v_c m (w - 0.25) n, v_p -= f / m_p, and +f on the body.
void solveBodyPowder(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                     float powderImpulse, float particleInverseMass);

/// LiquidFun's extra damping, for static-pressure particles: where the particle closes on
/// the body (vn < 0), f = 0.5 m vn n, v_p += f / m_p, and -f on the body.
void solveBodyExtraDamping(const BodyContacts& contacts, const ParticleArrays& particles, CoupledBodies& bodies,
                           float particleInverseMass);

}  // namespace surge::detail
