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

}  // namespace surge::parallel
