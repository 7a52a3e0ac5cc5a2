#pragma once
// How the C API reports failure: every entry point runs its body through guard(), which
// turns every C++ exception into a surge_status and the thread's last-error message, so no
// exception crosses the C boundary.

#include <string>
#include <utility>

#include "surge/error.h"
#include "surge/surge.h"

namespace surge::capi {

/// A refusal by the C layer's own checks: the status, and "argument: problem".
struct Refusal {
  surge_status status;
  std::string message;
};

[[noreturn]] inline void refuse(surge_status status, std::string message) { throw Refusal{status, std::move(message)}; }

/// The current exception as a status, with "function: message" stored as the thread's last
/// error. Must be called from inside a catch block.
surge_status failWithCurrentException(const char* function) noexcept;
/// Sets the thread's last error to "" (after a call that succeeded).
void clearLastError() noexcept;

/// Runs `body` (which returns nothing and reports failure by throwing); SURGE_OK when it
/// returns.
template <class Body>
surge_status guard(const char* function, Body&& body) noexcept {
  try {
    body();
    clearLastError();
    return SURGE_OK;
  } catch (...) {
    return failWithCurrentException(function);
  }
}

/// Runs a C++ call whose surge::Error should name `argument` ("def: createGroup: ...").
template <class Call>
decltype(auto) about(const char* argument, Call&& call) {
  try {
    return call();
  } catch (const Error& e) {
    throw Error(e.code(), std::string(argument) + ": " + e.what());
  }
}

}  // namespace surge::capi
