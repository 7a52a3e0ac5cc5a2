#pragma once
/// @file limits.h
/// The ranges Surge accepts. Finite is not enough: a float holds at most 3.4e38, and a step
/// multiplies its inputs together (a critical pressure is density x (diameter / substep)^2 x
/// a strength). Within these ranges every product the step forms stays finite, so a value
/// beyond one is refused with a surge::Error (kInvalidArgument) that names the bound, never
/// turned into NaN. Units are SI; docs/stability.md lists the bounds with their reasons.

namespace surge {

inline constexpr float kMinRadius = 1e-6f;  ///< Particle radius (m).
inline constexpr float kMaxRadius = 1e3f;
inline constexpr float kMinDensity = 1e-6f;  ///< Particle density (kg/m^2).
inline constexpr float kMaxDensity = 1e6f;
/// Every strength of ParticleSystemDef and a group's strength; 10,000 is well beyond the
/// stress catalogue's 1000 x LiquidFun's defaults.
inline constexpr float kMaxStrength = 1e4f;
/// A step's time (s); 0 is allowed and does nothing.
inline constexpr float kMinTimeStep = 1e-6f;
inline constexpr float kMaxTimeStep = 1e3f;
/// Any velocity given to a particle, directly or through a group's motion (m/s).
inline constexpr float kMaxSpeed = 1e8f;
/// |gravity| x |gravityScale| (m/s^2).
inline constexpr float kMaxAcceleration = 1e8f;
/// Positions are kept within +-kGridExtent diameters of the origin on each axis: the cell
/// grid's keys are exact up to there. Creating or moving a particle beyond it is refused; a
/// particle a step carries beyond it is stopped at it (StepProfile::particlesStoppedAtGridEdge).
/// Float resolution, not the grid, limits accuracy far from the origin: at a distance x a
/// position steps by about x / 2^24.
inline constexpr float kGridExtent = 1073741824.0f;  // 2^30 diameters

}  // namespace surge
