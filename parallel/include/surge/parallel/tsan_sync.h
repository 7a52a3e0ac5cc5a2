#pragma once
/// @file tsan_sync.h
/// Happens-before annotations for ThreadSanitizer.
///
/// Debian's libtbb is not built with -fsanitize=thread, so TSan cannot see the
/// synchronisation inside TBB's scheduler (task spawn, steal, join) and reports races on
/// every fork/join. Surge's parallel layer declares its own fork/join edges instead: a
/// loop releases before it spawns and each task acquires when it starts; each task
/// releases when it ends and the loop acquires after the join; a job acquires its
/// prerequisites' releases. TSan then checks Surge's real data accesses against the
/// structure Surge relies on. In other builds these compile to nothing.

#if defined(__SANITIZE_THREAD__)
#define SURGE_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SURGE_TSAN 1
#endif
#endif

#include <cstddef>
#include <cstdint>

#if defined(SURGE_TSAN)
extern "C" void __tsan_acquire(void* addr);
extern "C" void __tsan_release(void* addr);
#endif

namespace surge::parallel {

/// Everything this thread did before is visible to whoever later acquires `token`.
inline void tsanRelease([[maybe_unused]] void* token) {
#if defined(SURGE_TSAN)
  __tsan_release(token);
#endif
}

/// This thread sees everything done before the releases of `token` it follows.
inline void tsanAcquire([[maybe_unused]] void* token) {
#if defined(SURGE_TSAN)
  __tsan_acquire(token);
#endif
}

/// Stack bytes that tsanAcquireWaitFrames covers below a frame's top. TBB's frames down to
/// its wait object take a few hundred bytes; this leaves ample room.
inline constexpr std::size_t kTsanWaitFrameBytes = 4096;

/// Call at the end of the function that ran a tbb::parallel_for, with that function's
/// frame address (`__builtin_frame_address(0)`), after the loop returned.
///
/// TBB waits for the loop on an object in that frame or below it. The worker that
/// finishes last still reads that object after Surge's task wrapper has released (in
/// TBB's header code, which is instrumented), then releases it with an atomic; the
/// caller's matching acquire happens inside the uninstrumented library. Without that
/// edge, TSan sees the worker's read racing with whatever the caller's thread later
/// writes at that address. It can blame TBB (and the suppressions drop the report) only
/// while it still has the worker's stack; in CI a report came through once that history
/// was lost. Acquiring every 8-byte slot from the frame's top down restores the edge.
/// The region holds only this frame and dead frames below it, and TSan ignores acquires
/// of addresses that hold no synchronisation object. Stacks grow down on every platform
/// TSan supports.
inline void tsanAcquireWaitFrames([[maybe_unused]] const void* frameTop) {
#if defined(SURGE_TSAN)
  const std::uintptr_t top = reinterpret_cast<std::uintptr_t>(frameTop) & ~std::uintptr_t{7};
  for (std::uintptr_t slot = top - kTsanWaitFrameBytes; slot < top; slot += 8) {
    __tsan_acquire(reinterpret_cast<void*>(slot));
  }
#endif
}

}  // namespace surge::parallel
