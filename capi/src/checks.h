#pragma once
// Argument checks of the C layer (each refusal names the argument) and conversions between
// the C value types and Surge's and Box2D's.

#include <box2d/b2_math.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>

#include "errors.h"
#include "surge/math.h"
#include "surge/particle_defs.h"
#include "surge/surge.h"

namespace surge::capi {

/// The value surge_default_*_def() writes to internal_value.
inline constexpr std::int32_t kDefCookie = 0x53524745;  // "SRGE"

template <class T>
void requirePointer(T* pointer, const char* argument) {
  if (pointer == nullptr) refuse(SURGE_ERROR_INVALID_ARGUMENT, std::string(argument) + ": must not be NULL");
}

/// The output argument `pointer` points at; refuses a null one.
template <class T>
T& out(T* pointer, const char* argument = "out") {
  requirePointer(pointer, argument);
  return *pointer;
}

/// A def pointer: not NULL and made by its surge_default_*_def().
template <class Def>
const Def& requireDef(const Def* def, const char* argument, const char* maker) {
  requirePointer(def, argument);
  if (def->internal_value != kDefCookie)
    refuse(SURGE_ERROR_INVALID_ARGUMENT, std::string(argument) + ": was not made by " + maker +
                                             "() (start from the default def and change its fields)");
  return *def;
}

std::string describe(float value);
std::string describe(surge_vec2 value);

inline void requireFinite(float value, const std::string& argument) {
  if (!std::isfinite(value))
    refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ": must be finite, not " + describe(value));
}
inline void requireFinite(surge_vec2 value, const std::string& argument) {
  if (!std::isfinite(value.x) || !std::isfinite(value.y))
    refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ": must be finite, not " + describe(value));
}
inline void requireNonNegative(float value, const std::string& argument) {
  if (!std::isfinite(value) || value < 0.0f)
    refuse(SURGE_ERROR_INVALID_ARGUMENT, argument + ": must be finite and >= 0, not " + describe(value));
}
void requireParticleFlags(std::uint32_t flags, const std::string& argument);
void requireGroupFlags(std::uint32_t flags, const std::string& argument);

/// The integer a C caller stored in an enum field. A C enum holds any int, but reading a
/// value outside the enumerators' range through the C++ enum type is undefined behaviour.
template <class Enum>
long long rawEnum(const Enum& field) {
  std::underlying_type_t<Enum> value;
  std::memcpy(&value, &field, sizeof value);
  return static_cast<long long>(value);
}

inline Vec2 toSurge(surge_vec2 v) { return {v.x, v.y}; }
inline surge_vec2 toC(Vec2 v) { return {v.x, v.y}; }
inline b2Vec2 toBox2D(surge_vec2 v) { return {v.x, v.y}; }
inline surge_vec2 toC(b2Vec2 v) { return {v.x, v.y}; }
inline Color toSurge(surge_color c) { return {c.r, c.g, c.b, c.a}; }
inline surge_color toC(Color c) { return {c.r, c.g, c.b, c.a}; }
inline ParticleHandle toSurge(surge_particle_id id) { return {id.slot, id.generation}; }
inline surge_particle_id toC(ParticleHandle h) { return {h.slot, h.generation}; }
inline GroupHandle toSurge(surge_group_id id) { return {id.slot, id.generation}; }
inline surge_group_id toC(GroupHandle h) { return {h.slot, h.generation}; }

}  // namespace surge::capi
