// A steady-state step allocates nothing: after a warm-up, 50 further steps of a water box
// must not call operator new even once (on any thread: the system's TBB workers count too).
//
// This translation unit replaces the global operator new / delete (every usual overload:
// plain, array, nothrow, aligned, sized) with counting versions. Only one translation unit of
// the test binary may do that: this one. Counting is off unless g_counting is set, so the
// rest of the test binary is unaffected (apart from a relaxed atomic load per allocation).
#include <execinfo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "surge/parallel/executor.h"
#include "surge/parallel/parallel_for.h"
#include "surge/particle_system.h"
#include "water_box.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<std::uint64_t> g_allocations{0};

// The first few counted allocations: size and call stack, recorded without allocating.
constexpr int kRecorded = 8;
constexpr int kFrames = 12;
struct Record {
  std::size_t size = 0;
  int frames = 0;
  void* stack[kFrames] = {};
};
Record g_records[kRecorded];

void noteAllocation(std::size_t size) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  const std::uint64_t k = g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (k < kRecorded) {
    g_records[k].size = size;
    g_records[k].frames = backtrace(g_records[k].stack, kFrames);  // Pre-loaded, see below.
  }
}

void* allocate(std::size_t size) {
  noteAllocation(size);
  if (size == 0) size = 1;
  return std::malloc(size);
}

void* allocateAligned(std::size_t size, std::align_val_t alignment) {
  noteAllocation(size);
  std::size_t a = static_cast<std::size_t>(alignment);
  if (a < sizeof(void*)) a = sizeof(void*);
  void* p = nullptr;
  if (posix_memalign(&p, a, size == 0 ? 1 : size) != 0) return nullptr;
  return p;
}

void* orThrow(void* p) {
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(std::size_t size) { return orThrow(allocate(size)); }
void* operator new[](std::size_t size) { return orThrow(allocate(size)); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocate(size); }
void* operator new(std::size_t size, std::align_val_t a) { return orThrow(allocateAligned(size, a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return orThrow(allocateAligned(size, a)); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateAligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocateAligned(size, a);
}

// In the ThreadSanitizer build GCC 12 warns that these deletes free memory from a
// mismatched allocation function. The pairing is deliberate: every replacement new above
// allocates with malloc or posix_memalign. Silenced for these definitions only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace surge {
namespace {

// Counts operator-new calls while f runs.
template <class F>
std::uint64_t countAllocations(F&& f) {
  void* warm[2];
  backtrace(warm, 2);  // The first backtrace() loads libgcc (malloc, not operator new).
  g_allocations.store(0);
  g_counting.store(true);
  f();
  g_counting.store(false);
  return g_allocations.load();
}

void printRecords(std::uint64_t count) {
  const int shown = count < kRecorded ? static_cast<int>(count) : kRecorded;
  for (int k = 0; k < shown; ++k) {
    std::fprintf(stderr, "allocation %d: %zu bytes, from:\n", k, g_records[k].size);
    std::fflush(stderr);
    backtrace_symbols_fd(g_records[k].stack, g_records[k].frames, STDERR_FILENO);
  }
}

// Keeps a pointer observable so the compiler cannot elide a new/delete pair.
void* volatile g_sink = nullptr;

// The counter itself works (else a 0 below proves nothing).
TEST(Allocation, CounterSeesEveryKindOfNew) {
  struct alignas(128) Big {
    char c[128];
  };
  const std::uint64_t n = countAllocations([] {
    int* a = new int(1);
    g_sink = a;
    delete a;
    int* b = new int[3];
    g_sink = b;
    delete[] b;
    int* c = new (std::nothrow) int(2);
    g_sink = c;
    delete c;
    Big* d = new Big;  // aligned new
    g_sink = d;
    delete d;
    Big* e = new Big[2];  // aligned new[]
    g_sink = e;
    delete[] e;
    void* f = ::operator new (64, std::align_val_t{64}, std::nothrow);
    g_sink = f;
    ::operator delete (f, std::align_val_t{64});
    std::vector<int> v(10);
    g_sink = v.data();
  });
  EXPECT_EQ(n, 7u);
}

void expectNoAllocationsInSteadyState(ParticleSystem& system, std::int32_t iterations, int warmUpSteps = 20) {
  for (int step = 0; step < warmUpSteps; ++step) system.step(1.0f / 60.0f, iterations);
  const std::uint64_t count = countAllocations([&] {
    for (int step = 0; step < 50; ++step) system.step(1.0f / 60.0f, iterations);
  });
  EXPECT_EQ(count, 0u) << count << " operator new calls in 50 steady-state steps (" << system.particleCount()
                       << " particles, " << system.threadCount() << " threads); the first ones' call stacks "
                       << "are on stderr (symbolise with addr2line -C -f -e surge_tests)";
  if (count != 0) printRecords(count);
}

// Regression test for a bug fixed in 27a02c4: every step called operator new 2 + 2 * substeps
// times, because parallel::reduceChunks (parallel/include/surge/parallel/parallel_for.h)
// built a fresh std::vector of per-chunk partials on every call, from collectFeatures
// (core/src/step_pipeline.cpp, twice per step), computeCellGrid and computeCellKeys
// (core/src/cell_grid.cpp, once each per substep): 400 of the 405 allocations of the
// one-thread water box below. A scene at rest isolates that kind of bug: nothing grows
// there, so every allocation is a per-step one.
TEST(Allocation, SceneAtRestStepsAllocateNothing) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  def.gravity = {0.0f, 0.0f};
  ParticleSystem system(def);
  std::vector<Vec2> lattice;  // 60 x 40 at the 0.75 D pitch: weights exactly 1, no pressure.
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 60; ++i) lattice.push_back({0.075f * static_cast<float>(i), 0.075f * static_cast<float>(j)});
  ParticleBatchDef batch;
  batch.positions = lattice;
  system.createParticles(batch);
  expectNoAllocationsInSteadyState(system, 3, 5);
}

// The step's reductions (cell bounds, sortedness, the flags' OR) over more than a million
// particles: more than 64 chunks of 16k, whose results reduceChunks used to keep on the heap, once
// per call. A scene that size is too slow for every test build, so reduceChunks is called
// directly, with the step's chunk size and result types.
TEST(Allocation, ReductionsOverManyChunksAllocateNothing) {
  struct Box {  // like the cell grid's bounds: trivial, 16 bytes
    float minX, minY, maxX, maxY;
  };
  constexpr std::size_t kChunk = 16384;
  const std::size_t n = 200 * kChunk;  // 3.3M particles
  const auto flagsOr = [] {
    return parallel::reduceChunks(
        n, kChunk, std::uint32_t{0}, [](std::size_t begin, std::size_t) { return static_cast<std::uint32_t>(begin); },
        [](std::uint32_t a, std::uint32_t b) { return a | b; });
  };
  const auto bounds = [] {
    return parallel::reduceChunks(
        n, kChunk, Box{0, 0, 0, 0},
        [](std::size_t begin, std::size_t end) {
          return Box{static_cast<float>(begin), 0, static_cast<float>(end), 0};
        },
        [](Box a, Box b) { return Box{std::min(a.minX, b.minX), 0, std::max(a.maxX, b.maxX), 0}; });
  };
  parallel::Executor executor(2);
  executor.run([&] { flagsOr(), bounds(); });  // TBB's first tasks may allocate
  std::uint32_t anyBits = 0;
  Box box{};
  const std::uint64_t count = countAllocations([&] { executor.run([&] { anyBits = flagsOr(), box = bounds(); }); });
  EXPECT_EQ(count, 0u) << count << " operator new calls in two reductions over " << n / kChunk << " chunks";
  if (count != 0) printRecords(count);
  EXPECT_EQ(box.maxX, static_cast<float>(n));  // every chunk was folded in
  EXPECT_NE(anyBits, 0u);
}

// A water box still flowing after 20 steps. Before 27a02c4 it also allocated when a tile's
// ContactBuffer reached a new contact-count maximum (5 arrays grown on demand in
// core/src/contacts.cpp); contact room is now reserved ahead of demand.
TEST(Allocation, SteadyStateStepsAllocateNothingOneThread) {
  scenes::WaterBoxOptions options = scenes::waterBoxForCount(1500);
  options.threads = 1;
  ParticleSystem system = scenes::makeWaterBox(options);
  expectNoAllocationsInSteadyState(system, 3);
}

// Same as above, with the system's worker thread allocating too.
TEST(Allocation, SteadyStateStepsAllocateNothingTwoThreads) {
  scenes::WaterBoxOptions options = scenes::waterBoxForCount(1500);
  options.threads = 2;
  ParticleSystem system = scenes::makeWaterBox(options);
  expectNoAllocationsInSteadyState(system, 3);
}

}  // namespace
}  // namespace surge

namespace surge {
namespace {

// Every material stage at once (lists, tension sums, static pressure, depth, rigid sums,
// pairs and triads remapped through the sort) allocates nothing once warmed up.
TEST(Allocation, EveryMaterialStepsAllocateNothing) {
  scenes::WaterBoxOptions options;
  options.boxWidth = 4.0f, options.boxHeight = 2.0f, options.waterWidth = 0.6f, options.waterHeight = 0.6f;
  options.threads = 2;
  ParticleSystem system = scenes::makeWaterBox(options);
  const std::uint32_t flags[] = {kViscousParticle | kColorMixingParticle, kPowderParticle,
                                 kTensileParticle | kRepulsiveParticle, kElasticParticle, kSpringParticle,
                                 kStaticPressureParticle};
  for (int k = 0; k < 6; ++k) {
    const Shape box = Shape::box(0.2f, 0.25f);
    ParticleGroupDef def;
    def.shape = &box;
    def.position = {1.0f + 0.5f * static_cast<float>(k), 0.5f};
    def.flags = flags[k];
    def.groupFlags = (k == 3 || k == 4) ? std::uint32_t{kSolidParticleGroup} : 0u;
    def.color = {static_cast<std::uint8_t>(40 * k), 0, 0, 255};
    system.createGroup(def);
  }
  const Shape rigid = Shape::box(0.3f, 0.1f);
  ParticleGroupDef boat;
  boat.shape = &rigid;
  boat.position = {2.0f, 1.4f};
  boat.groupFlags = kRigidParticleGroup | kSolidParticleGroup;
  system.createGroup(boat);
  expectNoAllocationsInSteadyState(system, 3, 60);
}

// Creating particles one at a time grows every array geometrically: the allocations grow
// with the logarithm of the count. Exact reservations (one more slot per call) would
// reallocate and copy every slot per particle: quadratic in the count.
TEST(Allocation, CreatingParticlesOneByOneAllocatesLogarithmically) {
  ParticleSystemDef def;
  def.radius = 0.05f;
  ParticleSystem system(def);
  constexpr int kCount = 100000;
  const std::uint64_t count = countAllocations([&] {
    for (int k = 0; k < kCount; ++k) {
      ParticleDef particle;
      particle.position = {0.075f * static_cast<float>(k % 1000), 0.075f * static_cast<float>(k / 1000)};
      system.createParticle(particle);
    }
  });
  EXPECT_EQ(system.particleCount(), static_cast<std::uint32_t>(kCount));
  // About 30 arrays, each growing by at least 1.25x from its first allocation: log_1.25(1e5)
  // is 52 growths each.
  EXPECT_LT(count, 30u * 60u) << count << " operator new calls for " << kCount << " particles";
  if (count >= 30u * 60u) printRecords(count);
}

}  // namespace
}  // namespace surge
