// The structured evaluation is the optimiser's inner loop: with a reused workspace and output it must
// not touch the heap. Counted by interposing malloc/calloc/realloc for this test binary (glibc): Eigen
// allocates with malloc, operator new ends in malloc too, so both are seen.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "../../examples/paper_problem.hpp"

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

using namespace tetraj;

TEST(Allocation, StructuredEvaluationDoesNotAllocate) {
  const Problem P = example::paper_problem();
  EvalWorkspace ws(P);
  Evaluation out;
  P.evaluate(10.498, 8.394, 0.568, Mode::structured, ws, out);  // first call sizes the buffers
  const long before = g_allocations.load();
  for (int i = 0; i < 5; ++i) P.evaluate(10.0 + 0.1 * i, 7.5, 0.5, Mode::structured, ws, out);
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The counter does count: a direct evaluation (IK, KDL) allocates.
  const long mid = g_allocations.load();
  P.evaluate(10.498, 8.394, 0.568, Mode::direct, ws, out, 32);
  EXPECT_GT(g_allocations.load() - mid, 0);
}

TEST(Allocation, StructuredEvaluationWithAJerkLimitDoesNotAllocate) {
  RobotSpec spec = example::paper_spec();
  for (JointLimits& j : spec.joints) j.jerk_max = 5.0;
  const Problem P(RobotModel(spec), example::paper_path(), example::paper_seed());
  ASSERT_EQ(P.quantities(), 4);
  EvalWorkspace ws(P);
  Evaluation out;
  P.evaluate(10.498, 8.394, 0.568, Mode::structured, ws, out);
  const long before = g_allocations.load();
  for (int i = 0; i < 5; ++i) P.evaluate(10.0 + 0.1 * i, 7.5, 0.5, Mode::structured, ws, out);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(out.max_abs.rows(), 4);
}
