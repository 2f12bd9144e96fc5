/// @file quadrature.hpp (private)
/// The weights of the composite quadrature rules on equal steps, once for every caller: the sweep
/// kernel, the direct sweep and evaluate_timing. Plain doubles (the kernel's translation unit includes
/// it before it enables its vector types).
#pragma once

namespace tetraj::detail {

/// The weights of a composite Newton-Cotes rule on equal steps h, by the position of sample j of
/// 0 ... last: the two ends, the odd samples, and the even inner ones at j = 2 and j = 0 (mod 4).
struct QuadratureWeights {
  double end, odd, two, four;
};

/// Composite Simpson (last even): h/3 (1, 4, 2, 4, ..., 2, 4, 1).
inline QuadratureWeights simpson_weights(double h) {
  const double h3 = h / 3.0;
  return {h3, 4.0 * h3, 2.0 * h3, 2.0 * h3};
}

/// Composite Boole (last a multiple of 4): 2h/45 (7, 32, 12, 32, 14, 32, 12, 32, ..., 14, ..., 32, 7),
/// exact for polynomials of degree 5 on each group of 4 steps (Simpson: degree 3 on 2 steps).
inline QuadratureWeights boole_weights(double h) {
  const double c = 2.0 * h / 45.0;
  return {7.0 * c, 32.0 * c, 12.0 * c, 14.0 * c};
}

/// Weight of sample j of 0 ... last under w.
inline __attribute__((always_inline)) double quadrature_weight(int j, int last, const QuadratureWeights& w) {
  return (j == 0 || j == last) ? w.end : ((j & 1) ? w.odd : ((j & 2) ? w.two : w.four));
}

}  // namespace tetraj::detail
