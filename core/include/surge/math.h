#pragma once
/// @file math.h
/// Small 2D value types used by the public API. Units are metres, seconds, radians.

#include <cmath>

namespace surge {

/// A 2D vector (unit: metre, or metre/second for velocities).
struct Vec2 {
  float x = 0.0f;
  float y = 0.0f;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(float s, Vec2 a) { return {s * a.x, s * a.y}; }
inline bool operator==(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }
inline float dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline float cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline bool isFinite(Vec2 a) { return std::isfinite(a.x) && std::isfinite(a.y); }

/// A rigid transform: rotation by `angle` (radian) about the origin, then translation.
struct Transform {
  Vec2 position;
  float angle = 0.0f;

  /// Maps a point from local to world coordinates.
  Vec2 apply(Vec2 local) const {
    const float c = std::cos(angle), s = std::sin(angle);
    return {c * local.x - s * local.y + position.x, s * local.x + c * local.y + position.y};
  }
  /// Maps a point from world to local coordinates (inverse of apply).
  Vec2 applyInverse(Vec2 world) const {
    const float c = std::cos(angle), s = std::sin(angle);
    const float dx = world.x - position.x, dy = world.y - position.y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
};

}  // namespace surge
