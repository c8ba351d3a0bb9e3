// No heap after initialisation (requirement TSK-30): the flight task's cycle is replayed over
// the recorded inputs of a closed-loop run (standby, engagement, extraction through the
// density interface and after) with a counting global allocator and Eigen's run-time malloc
// guard; not one allocation may happen inside a cycle.
#define EIGEN_RUNTIME_NO_MALLOC
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "fsw/hinf/generated/reference_controller.hpp"
#include "test/integration/closedloop/harness.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Every allocation path of the process is counted: operator new (all forms) and malloc.
// These replacements pair new with malloc and delete with free on purpose; GCC's
// -Wmismatched-new-delete takes the inlined pair for a mismatch (it depends on what gets
// inlined, hence on the size of task::State), so it is off in this file.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  if (void* p = std::aligned_alloc(static_cast<std::size_t>(a), (n + static_cast<std::size_t>(a) - 1) /
                                   static_cast<std::size_t>(a) * static_cast<std::size_t>(a)))
    return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}

namespace spinhold::testing {
namespace {

TEST(TaskNoHeap, ZeroAllocationsPerCycleAfterInit) {
  ClosedLoop loop(LoopOptions{}, reference_fsw_config(), hinf::generated::kReference);
  loop.record(true);
  loop.run_until(1300.0);  // standby, engagement, the whole extraction, after
  const auto& rec = loop.recorded();
  ASSERT_GT(rec.size(), 13000u);

  auto state = std::make_unique<task::State>();
  ASSERT_EQ(task::init(*state, reference_fsw_config(), hinf::generated::kReference).status,
            task::InitStatus::kOk);
  std::array<can::CanFrame, task::kTxFrames> tx{};
  int ntx = 0;
  // Sanity: the counter sees allocations at all.
  const long probe = g_allocations;
  void* volatile p = std::malloc(16);
  std::free(p);
  ASSERT_GT(g_allocations - probe, 0);

  long inside = 0;
  int active = 0;
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const auto& r = rec[k];
    Eigen::internal::set_is_malloc_allowed(false);
    const long before = g_allocations;
    const task::Outputs out = task::cycle(*state, r.frames.data(), static_cast<int>(r.frames.size()),
                                          static_cast<std::uint32_t>(k), r.missed, r.bus_off, tx, ntx);
    inside += g_allocations - before;
    Eigen::internal::set_is_malloc_allowed(true);
    active += out.mode == modes::Mode::kActive ? 1 : 0;
    ASSERT_EQ(ntx, task::kTxFrames);
  }
  EXPECT_EQ(inside, 0) << "allocations inside task::cycle";
  EXPECT_GT(active, 12000);  // the replay really ran the active path
}

}  // namespace
}  // namespace spinhold::testing
