#include "errors.h"

#include <cstdio>
#include <exception>
#include <new>

#include "checks.h"
#include "surge/limits.h"
#include "scene_file.h"

namespace surge::capi {
namespace {

// Fixed storage, so that reporting an out-of-memory failure never allocates.
thread_local char lastError[2048];

void store(const char* function, const char* message) noexcept {
  std::snprintf(lastError, sizeof lastError, "%s: %s", function, message);
}

static_assert(SURGE_ERROR_INVALID_ARGUMENT == static_cast<int>(ErrorCode::kInvalidArgument));
// The C header's limits are the C++ ones.
static_assert(SURGE_MIN_RADIUS == kMinRadius && SURGE_MAX_RADIUS == kMaxRadius && SURGE_MIN_DENSITY == kMinDensity &&
              SURGE_MAX_DENSITY == kMaxDensity && SURGE_MAX_STRENGTH == kMaxStrength &&
              SURGE_MIN_TIME_STEP == kMinTimeStep && SURGE_MAX_TIME_STEP == kMaxTimeStep &&
              SURGE_MAX_SPEED == kMaxSpeed && SURGE_MAX_ACCELERATION == kMaxAcceleration &&
              SURGE_GRID_EXTENT == kGridExtent);
static_assert(SURGE_ERROR_INVALID_SHAPE == static_cast<int>(ErrorCode::kInvalidShape));
static_assert(SURGE_ERROR_CAPACITY_EXCEEDED == static_cast<int>(ErrorCode::kCapacityExceeded));
static_assert(SURGE_ERROR_INVALID_HANDLE == static_cast<int>(ErrorCode::kInvalidHandle));
static_assert(SURGE_ERROR_INVALID_STATE == static_cast<int>(ErrorCode::kInvalidState));

surge_status statusOf(ErrorCode code) {
  switch (code) {
    case ErrorCode::kOk:  // An Error never carries kOk; report it as a bug rather than success.
      return SURGE_ERROR_INTERNAL;
    case ErrorCode::kInvalidArgument:
      return SURGE_ERROR_INVALID_ARGUMENT;
    case ErrorCode::kInvalidShape:
      return SURGE_ERROR_INVALID_SHAPE;
    case ErrorCode::kCapacityExceeded:
      return SURGE_ERROR_CAPACITY_EXCEEDED;
    case ErrorCode::kInvalidHandle:
      return SURGE_ERROR_INVALID_HANDLE;
    case ErrorCode::kInvalidState:
      return SURGE_ERROR_INVALID_STATE;
  }
  return SURGE_ERROR_INTERNAL;
}

}  // namespace

surge_status failWithCurrentException(const char* function) noexcept {
  try {
    throw;
  } catch (const Refusal& refusal) {
    store(function, refusal.message.c_str());
    return refusal.status;
  } catch (const Error& error) {
    store(function, error.what());
    return statusOf(error.code());
  } catch (const scenes::SceneError& error) {
    store(function, error.what());
    return SURGE_ERROR_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    store(function, "out of memory");
    return SURGE_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& error) {
    store(function, error.what());
    return SURGE_ERROR_INTERNAL;
  } catch (...) {
    store(function, "unknown exception");
    return SURGE_ERROR_INTERNAL;
  }
}

void clearLastError() noexcept { lastError[0] = '\0'; }

}  // namespace surge::capi

extern "C" {

const char* surge_last_error(void) { return surge::capi::lastError; }

const char* surge_status_name(surge_status status) {
  switch (surge::capi::rawEnum(status)) {
    case SURGE_OK:
      return "SURGE_OK";
    case SURGE_ERROR_INVALID_ARGUMENT:
      return "SURGE_ERROR_INVALID_ARGUMENT";
    case SURGE_ERROR_INVALID_SHAPE:
      return "SURGE_ERROR_INVALID_SHAPE";
    case SURGE_ERROR_CAPACITY_EXCEEDED:
      return "SURGE_ERROR_CAPACITY_EXCEEDED";
    case SURGE_ERROR_INVALID_HANDLE:
      return "SURGE_ERROR_INVALID_HANDLE";
    case SURGE_ERROR_INVALID_STATE:
      return "SURGE_ERROR_INVALID_STATE";
    case SURGE_ERROR_OUT_OF_MEMORY:
      return "SURGE_ERROR_OUT_OF_MEMORY";
    case SURGE_ERROR_INTERNAL:
      return "SURGE_ERROR_INTERNAL";
  }
  return "unknown status";
}

}  // extern "C"
