// canonical_rows(): TOPP-RA's constraint rows against the dynamics they stand for. For any path
// acceleration u and any x = sd^2 up to the speed bound, a timing that satisfies every row keeps
// |qdd| and |tau| (friction included) within the tightened limits at the row's point: the rows are
// the structured formulas, and the friction bound is conservative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "../../examples/paper_problem.hpp"
#include "tetraj/topp.hpp"

namespace {

using tetraj::RowMatrixX;
using tetraj::ToppFriction;
using tetraj::ToppRows;
using tetraj::VectorX;

// The value (a u + b x + c) of row column `col` at gridpoint k.
double row(const ToppRows& r, Eigen::Index k, Eigen::Index col, double u, double x) {
  return r.a(k, col) * u + r.b(k, col) * x + r.c(k, col);
}

TEST(ToppRows, NearEndRowsBoundTheStructuredDynamics) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const int n = problem.robot().dof();
  const VectorX grid = VectorX::LinSpaced(201, 0.0, problem.path_length());
  const double margin = 0.01;
  const ToppRows rows = tetraj::canonical_rows(problem, grid, margin, ToppFriction::bound);
  ASSERT_EQ(rows.a.rows(), grid.size());
  ASSERT_EQ(rows.a.cols(), 1 + 12 * n);
  const tetraj::PathCoefficients pc = tetraj::path_coefficients(problem, grid, tetraj::Side::right);
  const VectorX lim = problem.limits() * (1.0 - margin);
  const VectorX mu = problem.robot().viscous();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (Eigen::Index k = 0; k < grid.size(); ++k) {
    ASSERT_GT(rows.x_speed[k], 0.0);
    for (int trial = 0; trial < 20; ++trial) {
      const double x = rows.x_speed[k] * unit(rng), u = 2.0 * (unit(rng) - 0.5);
      for (int i = 0; i < n; ++i) {
        const double qdd = pc.dq(k, i) * u + pc.ddq(k, i) * x;
        const double tau = pc.a(k, i) * u + pc.b(k, i) * x + pc.c(k, i) + mu[i] * pc.dq(k, i) * std::sqrt(x);
        // Near-end columns: 1 + [qdd+, qdd-, tau+, tau-] x n.
        EXPECT_NEAR(row(rows, k, 1 + i, u, x) * lim[2 * n + i], qdd, 1e-9 * (1 + std::abs(qdd)));
        EXPECT_NEAR(row(rows, k, 1 + n + i, u, x) * lim[2 * n + i], -qdd, 1e-9 * (1 + std::abs(qdd)));
        const double slack = 1e-9 * (1 + std::abs(tau));
        EXPECT_GE(row(rows, k, 1 + 2 * n + i, u, x) * lim[i], tau - slack) << k << " " << i;
        EXPECT_GE(row(rows, k, 1 + 3 * n + i, u, x) * lim[i], -tau - slack) << k << " " << i;
        ++checked;
      }
      // The speed bound keeps every joint speed within its limit.
      for (int i = 0; i < n; ++i) EXPECT_LE(std::abs(pc.dq(k, i)) * std::sqrt(x), lim[n + i] * (1 + 1e-12));
    }
  }
  EXPECT_GT(checked, 20000);
}

TEST(ToppRows, IgnoringFrictionLeavesTheRowsWithoutIt) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const int n = problem.robot().dof();
  const VectorX grid = VectorX::LinSpaced(51, 0.0, problem.path_length());
  const ToppRows bound = tetraj::canonical_rows(problem, grid, 0.0, ToppFriction::bound);
  const ToppRows free = tetraj::canonical_rows(problem, grid, 0.0, ToppFriction::ignore);
  const tetraj::PathCoefficients pc = tetraj::path_coefficients(problem, grid, tetraj::Side::right);
  for (Eigen::Index k = 0; k < grid.size(); ++k)
    for (int i = 0; i < n; ++i) {
      const double lt = problem.limits()[i];
      EXPECT_DOUBLE_EQ(free.b(k, 1 + 2 * n + i) * lt, pc.b(k, i));
      EXPECT_DOUBLE_EQ(free.c(k, 1 + 2 * n + i) * lt, pc.c(k, i));
      // At the near end x is x_i itself (no shift): the coefficient of u is a alone, with or without
      // friction.
      EXPECT_DOUBLE_EQ(free.a(k, 1 + 2 * n + i) * lt, pc.a(k, i));
      EXPECT_DOUBLE_EQ(bound.a(k, 1 + 2 * n + i) * lt, pc.a(k, i));
    }
  EXPECT_TRUE(bound.x_speed == free.x_speed);
}

TEST(ToppRows, BadArgumentsThrowNamingThem) {
  const tetraj::Problem problem = tetraj::example::paper_problem();
  const VectorX grid = VectorX::LinSpaced(11, 0.0, problem.path_length());
  try {
    tetraj::canonical_rows(problem, grid, 1.0);
    ADD_FAILURE() << "no exception";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "canonical_rows.limit_margin");
  }
  try {
    tetraj::canonical_rows(problem, grid, 0.0, ToppFriction::bound, VectorX::Ones(3));
    ADD_FAILURE() << "no exception";
  } catch (const tetraj::InputError& e) {
    EXPECT_EQ(e.field(), "canonical_rows.x_ref");
  }
  EXPECT_THROW(tetraj::canonical_rows(problem, VectorX::Zero(1), 0.0), std::invalid_argument);
}

}  // namespace
