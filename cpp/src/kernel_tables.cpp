#include "kernel_tables.hpp"

#include <algorithm>

#include "cruise_table.hpp"
#include "thread_pool.hpp"

namespace tetraj::detail {

namespace {

// The sweep kernel's rows of every node, padded to np joints with zeros.
void fill_rows(const std::vector<JointPathNode>& nodes, int n, bool jerk, ThreadPool& pool, KernelTables& t) {
  const size_t N = nodes.size(), P = static_cast<size_t>(t.np);
  t.rows.resize(N * 5 * P);  // (uninitialised: every entry is written below)
  if (jerk) t.jerk.resize(N * P);
  auto chunk = [&](int c, int) {
    check_interrupt();
    for (size_t k = 64 * static_cast<size_t>(c); k < std::min(N, 64 * static_cast<size_t>(c + 1)); ++k) {
      const VectorX* parts[5] = {&nodes[k].dq, &nodes[k].ddq, &nodes[k].a, &nodes[k].b, &nodes[k].c};
      for (size_t g = 0; g < 5; ++g) {
        double* row = &t.rows[(k * 5 + g) * P];
        for (int i = 0; i < t.np; ++i) row[i] = i < n ? (*parts[g])(i) : 0.0;
      }
      if (jerk)
        for (int i = 0; i < t.np; ++i)
          t.jerk[k * P + static_cast<size_t>(i)] = i < n ? nodes[k].dddq(i) : 0.0;
    }
  };
  pool.run(static_cast<int>((N + 63) / 64), chunk);
}

std::shared_ptr<const CruiseTable> cruise_table(const JointPath& jp, const KernelTables& t, bool jerk,
                                                ThreadPool& pool) {
  const Path& path = jp.path();
  std::vector<double> s0(path.boundaries().begin(), path.boundaries().end() - 1), h;
  for (int k = 0; k < path.num_segments(); ++k) h.push_back(jp.spacing(k));
  return std::make_shared<const CruiseTable>(jp.robot().dof(), t.np, t.rows.data(),
                                             jerk ? t.jerk.data() : nullptr, jp.segment_offsets(), s0, h,
                                             t.mu.data(), &pool);
}

}  // namespace

std::shared_ptr<const KernelTables> build_kernel_tables(const JointPath& joint_path, bool jerk,
                                                        bool closed_form_cruise, ThreadPool& pool) {
  auto t = std::make_shared<KernelTables>();
  const int n = joint_path.robot().dof();
  t->np = (n + 3) / 4 * 4;
  fill_rows(joint_path.nodes(), n, jerk, pool, *t);
  t->mu.assign(static_cast<size_t>(t->np), 0.0);
  for (int i = 0; i < n; ++i) t->mu[static_cast<size_t>(i)] = joint_path.robot().viscous()(i);
  if (closed_form_cruise) t->cruise = cruise_table(joint_path, *t, jerk, pool);
  return t;
}

}  // namespace tetraj::detail
