// Step() must not allocate: this binary replaces the global operator new (or, under
// AddressSanitizer, hooks its allocator) and counts every allocation made while stepping.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/test_models.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer its allocator owns operator new; count through its hooks instead
// (they see malloc too, which Step() must not call either).
// From <sanitizer/allocator_interface.h>, which GCC does not install.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void CountAllocation(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void IgnoreFree(const volatile void*) {}
[[maybe_unused]] const int kHooksInstalled =
    __sanitizer_install_malloc_and_free_hooks(CountAllocation, IgnoreFree);
}  // namespace
#else
// GCC cannot see that every replaced operator pairs malloc with free.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace gesim::kinematics {
namespace {

long StepAllocations(const model::Model& model, int steps) {
  const System system = System::Compile(model);
  Simulation sim(system);
  EXPECT_TRUE(sim.Initialise().ok());
  std::vector<double> value(system.output_count()), rate(value.size()), acc(value.size());
  bool ok = true;
  const long before = g_allocations.load();
  for (int k = 0; k < steps; ++k) {
    ok = ok && sim.Step().ok();
    sim.EvaluateOutputs(value, rate, acc);
  }
  const long after = g_allocations.load();
  EXPECT_TRUE(ok);
  return after - before;
}

TEST(SimulationAllocation, CounterSeesAllocations) {
  // The replaced operator new is the one in use (otherwise the test below proves nothing).
  const long before = g_allocations.load();
  std::vector<double> v(100);  // std::allocator calls ::operator new, which is never elided
  v.push_back(1.0);
  EXPECT_GE(g_allocations.load() - before, 2);
  EXPECT_EQ(v.size(), 101u);
}

TEST(SimulationAllocation, SliderCrankStepsDoNotAllocate) {
  testing::SliderCrankParameters p;
  p.t_end = 2.0;
  EXPECT_EQ(StepAllocations(testing::SliderCrank(p), 1000), 0);
}

TEST(SimulationAllocation, SpatialStepsDoNotAllocate) {
  model::Model m = testing::SpatialBody();
  m.settings.t_end = 1.0;
  EXPECT_EQ(StepAllocations(m, 1000), 0);
}

}  // namespace
}  // namespace gesim::kinematics
