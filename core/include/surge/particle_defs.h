#pragma once
/// @file particle_defs.h
/// Definitions of particles and particle groups to create.

#include <cstdint>
#include <span>

#include "surge/handles.h"
#include "surge/math.h"
#include "surge/shapes.h"

namespace surge {

/// Colour, 8 bits per channel.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(Color, Color) = default;
};

/// One particle to create.
struct ParticleDef {
  std::uint32_t flags = 0;  ///< ParticleFlag bits.
  Vec2 position;            ///< unit: metre; finite.
  Vec2 velocity;            ///< unit: m/s; finite.
  Color color;
  std::uintptr_t userData = 0;  ///< Opaque to Surge.
  float lifetime = 0.0f;        ///< unit: second; 0 means forever; >= 0 and finite.
  GroupHandle group;            ///< Group to join, or null.
};

/// Many particles sharing flags, colour and lifetime.
struct ParticleBatchDef {
  std::uint32_t flags = 0;
  std::span<const Vec2> positions;   ///< unit: metre.
  std::span<const Vec2> velocities;  ///< Empty (all zero) or one per position; unit: m/s.
  Color color;
  std::uintptr_t userData = 0;
  float lifetime = 0.0f;
  GroupHandle group;
};

/// A particle group: particles on a world-aligned lattice filling `shape` (circle, polygon)
/// or stroking it (edge, chain), or at explicit `positions` (local coordinates) if given.
struct ParticleGroupDef {
  std::uint32_t flags = 0;       ///< ParticleFlag bits of every particle.
  std::uint32_t groupFlags = 0;  ///< ParticleGroupFlag bits.
  Vec2 position;                 ///< Group origin (unit: metre).
  float angle = 0.0f;            ///< unit: radian.
  Vec2 linearVelocity;           ///< unit: m/s, at the origin.
  float angularVelocity = 0.0f;  ///< unit: rad/s about the origin.
  Color color;
  float strength = 1.0f;  ///< Cohesion strength of pairs/triads; >= 0.
  float stride = 0.0f;    ///< Lattice pitch (unit: metre); 0 means 0.75 diameter.
  float lifetime = 0.0f;  ///< unit: second; 0 means forever.
  std::uintptr_t userData = 0;
  const Shape* shape = nullptr;     ///< Shape in group-local coordinates, or null.
  std::span<const Vec2> positions;  ///< Used when shape is null (local coordinates).
};

}  // namespace surge
