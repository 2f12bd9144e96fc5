/// @file kernel_tables.hpp (private)
/// The structured evaluation's tables, built once per Problem from its joint path: the sweep kernel's
/// rows (g', g'', a, b, c per node, g''' with a jerk limit), the padded viscous coefficients and, with
/// ProblemOptions::cruise = closed_form, the cruise table. Problem holds them; detail::Evaluator reads
/// them. Every row is padded to np = n rounded up to 4 joints, with zeros.
#pragma once

#include <memory>
#include <vector>

#include "tetraj/joint_path.hpp"
#include "tetraj/types.hpp"

namespace tetraj::detail {

class CruiseTable;
class ThreadPool;

struct KernelTables {
  int np = 0;                 ///< joints padded to a multiple of 4
  UninitVector<double> rows;  ///< nodes x 5 np, row-major: g', g'', a, b, c of every node
  UninitVector<double> jerk;  ///< nodes x np: g''' of every node (a jerk limit only, else empty)
  std::vector<double> mu;     ///< np viscous coefficients (zeros past n)
  std::shared_ptr<const CruiseTable> cruise;  ///< closed_form cruise only, else null
};

/// The tables of `joint_path` (with jerk rows when `jerk`, the cruise table when `closed_form_cruise`),
/// the rows written in chunks of 64 nodes on `pool`'s workers.
std::shared_ptr<const KernelTables> build_kernel_tables(const JointPath& joint_path, bool jerk,
                                                        bool closed_form_cruise, ThreadPool& pool);

}  // namespace tetraj::detail
