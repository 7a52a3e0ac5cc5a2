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

/// This thread sees everything done before any release of a synchronisation object in
/// [begin, begin + bytes): every 8-byte slot is acquired (TSan ignores slots holding none).
inline void tsanAcquireRange([[maybe_unused]] const void* begin, [[maybe_unused]] std::size_t bytes) {
#if defined(SURGE_TSAN)
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(begin) & ~std::uintptr_t{7};
  const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(begin) + bytes;
  for (std::uintptr_t slot = first; slot < end; slot += 8) __tsan_acquire(reinterpret_cast<void*>(slot));
#endif
}

/// Stack bytes below a caller's local that tsanAcquireWaitFrames covers. The frames of the
/// out-of-line loop function and TBB's inlined code down to its wait object are far smaller.
inline constexpr std::size_t kTsanWaitFrameBytes = 4096;

/// Call when a tbb::parallel_for returns (or throws), with the address of a local of the
/// function that called the out-of-line function running the loop.
///
/// tbb::parallel_for waits on a wait_node in its own frame, below that local (stacks grow
/// down). The worker that finishes the loop last reads that node after Surge's task
/// wrapper has released (TBB's header code, so instrumented), then releases the node's
/// wait_context with an atomic; the caller's matching acquire happens inside the
/// uninstrumented library. Without that edge, TSan sees the worker's read racing with
/// whatever the caller's thread later writes at that address. It can blame TBB (and the
/// suppressions drop the report) only while it still has the worker's stack; once that
/// history is lost, the report comes through.
///
/// Acquiring the whole region restores the edge. It can over-synchronise only through
/// a synchronisation object in this thread's dead frames there that another thread
/// released after this thread last synchronised with it; almost all of them belong to
/// loops and tasks this thread has already waited for.
inline void tsanAcquireWaitFrames(const void* callerLocal) {
  tsanAcquireRange(static_cast<const char*>(callerLocal) - kTsanWaitFrameBytes, kTsanWaitFrameBytes);
}

/// Acquires `token` when it goes out of scope, also when an exception unwinds it.
class TsanAcquireOnExit {
 public:
  explicit TsanAcquireOnExit(void* token) : token_(token) {}
  ~TsanAcquireOnExit() { tsanAcquire(token_); }
  TsanAcquireOnExit(const TsanAcquireOnExit&) = delete;
  TsanAcquireOnExit& operator=(const TsanAcquireOnExit&) = delete;

 private:
  void* token_;
};

/// Marks a task's use of scratch owned by the arena slot it runs in (picked by
/// tbb::this_task_arena::current_thread_index()). TBB lets one thread at a time hold a
/// slot, but a worker can leave the arena mid-loop and another take its slot; that
/// hand-over happens inside the uninstrumented library. Acquiring the scratch's address
/// when the task starts and releasing it when the task ends shows TSan the hand-over, so
/// the next holder's use is ordered after the last one's.
class TsanSlotScratch {
 public:
  explicit TsanSlotScratch(void* scratch) : scratch_(scratch) { tsanAcquire(scratch_); }
  ~TsanSlotScratch() { tsanRelease(scratch_); }
  TsanSlotScratch(const TsanSlotScratch&) = delete;
  TsanSlotScratch& operator=(const TsanSlotScratch&) = delete;

 private:
  void* scratch_;
};

}  // namespace surge::parallel
