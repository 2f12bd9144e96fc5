// The structured evaluation is the optimiser's inner loop: with a reused workspace and output it must
// not touch the heap. Counted by replacing the global operator new for this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "../../bench/paper_problem.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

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
