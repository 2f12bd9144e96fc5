// The conic rows shared by the two assemblies of bound_problem() (internal: bound.cpp,
// bound_certified.cpp).
#pragma once

#include <utility>
#include <vector>

#include "tetraj/bound.hpp"

namespace tetraj::detail {

/// An affine expression sum coef z_col + constant: one entry s_r of the conic slack.
struct Affine {
  std::vector<std::pair<int, double>> terms;
  double constant = 0.0;
  Affine& add(int col, double coef) {
    if (coef != 0.0) terms.emplace_back(col, coef);
    return *this;
  }
  Affine scaled(double f) const {
    Affine out{terms, constant * f};
    for (auto& t : out.terms) t.second *= f;
    return out;
  }
  Affine plus(const Affine& o, double f = 1.0) const {
    Affine out = *this;
    for (const auto& t : o.terms) out.add(t.first, f * t.second);
    out.constant += f * o.constant;
    return out;
  }
};

inline Affine var(int col, double coef = 1.0) { return Affine{}.add(col, coef); }
inline Affine constant(double c) { return Affine{{}, c}; }

/// The slack rows of one cone (s = expression, so A = -coefficients, h = constant).
struct Rows {
  std::vector<Affine> rows;
  void push(const Affine& e) { rows.push_back(e); }
};

/// The program being assembled: equalities, inequalities (expression >= 0), second-order cones.
struct Conic {
  Rows zero, nonneg;
  std::vector<Rows> cones;
  VectorX q_time, q_energy;
  double energy0 = 0.0;
  /// 2 y z >= |w|^2, y, z >= 0, as the second-order cone ((y + z)/sqrt2, w, (y - z)/sqrt2).
  void rotated(const Affine& y, const Affine& z, const std::vector<Affine>& w);
};

/// The program in Clarabel's form (BoundProblem), `cols` variables.
BoundProblem finish(const Conic& conic, const VectorX& grid, int cols, int b_index, int c_index);

/// The common checks of bound_problem()'s arguments.
void check_bound_args(const Problem& problem, const VectorX& grid, const BoundOptions& options);
/// The gridpoint at s (to 1e-9 s_e), or an InputError naming `field`.
int gridpoint(const VectorX& grid, double s, const char* field);
/// min over joints of (qd_max / |g'|)^2, capped at 1e12 (no finite bound where no joint moves).
double speed_bound(const Eigen::Ref<const VectorX>& abs_g1, const VectorX& qd_max);

/// The certified assembly (bound_certified.cpp).
BoundProblem certified_problem(const Problem& problem, const VectorX& grid, const BoundOptions& options);

}  // namespace tetraj::detail
