#pragma once
/// @file error.h
/// Surge reports every bad input with a surge::Error: a C++ exception that carries a
/// stable error code (the C API returns the same code) and a message naming the problem.
/// A call that throws leaves the system exactly as it was before the call.

#include <stdexcept>
#include <string>

#include "surge/export.h"

namespace surge {

/// Stable error codes, shared with the C API.
enum class ErrorCode : int {
  kOk = 0,
  kInvalidArgument = 1,   ///< A value out of its documented range (NaN, negative radius, ...).
  kInvalidShape = 2,      ///< Degenerate, non-convex or too-small shape.
  kCapacityExceeded = 3,  ///< More particles than ParticleSystemDef::maxCount.
  kInvalidHandle = 4,     ///< A null, stale or foreign particle or group handle.
  kInvalidState = 5,      ///< A call not allowed now (e.g. during a step).
};

/// The exception thrown for every bad input.
class SURGE_API Error : public std::invalid_argument {
 public:
  Error(ErrorCode code, const std::string& message) : std::invalid_argument(message), code_(code) {}
  /// The stable code of this error.
  ErrorCode code() const noexcept { return code_; }

 private:
  ErrorCode code_;
};

}  // namespace surge
