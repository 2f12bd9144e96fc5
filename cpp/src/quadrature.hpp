/// @file quadrature.hpp (private)
/// The composite quadrature rules, once for every caller: their weights (the sweep kernel, the direct
/// sweep, evaluate_timing) and the nodes of Gauss-Lobatto's (the profile's samples, the sample times).
/// Plain doubles (the kernel's translation unit includes it before it enables its vector types).
#pragma once

namespace tetraj::detail {

/// The weights of a composite rule by the position of sample j of 0 ... last: the two ends, the odd
/// samples, and the even inner ones at j = 2 and j = 0 (mod 4).
struct QuadratureWeights {
  double end, odd, two, four;
};

/// Composite Simpson (last even): h/3 (1, 4, 2, 4, ..., 2, 4, 1).
inline QuadratureWeights simpson_weights(double h) {
  const double h3 = h / 3.0;
  return {h3, 4.0 * h3, 2.0 * h3, 2.0 * h3};
}

/// The nodes of 5-point Gauss-Lobatto in a panel [0, 1] but its end: 0, (1 - sqrt(3/7)) / 2, 1/2,
/// (1 + sqrt(3/7)) / 2. Sample j of a composite rule on panels of width H lies at (j / 4 + node[j % 4]) H.
constexpr double kLobattoNode[4] = {0.0, 0.17267316464601142810, 0.5, 0.82732683535398857190};

/// The panel width of a composite Gauss-Lobatto rule on [t0, t1] with `intervals` / 4 panels.
inline double lobatto_panel_width(double t0, double t1, int intervals) {
  return 4.0 * ((t1 - t0) / intervals);
}

/// The time of node `node` (0 ... 3) of panel `panel` of a composite Gauss-Lobatto rule from t0 on panels
/// of width H: sample j = 4 panel + node (every sample but the last, which is t1).
inline double lobatto_node_time(double t0, double H, int panel, int node) {
  return t0 + (panel + kLobattoNode[node]) * H;
}

/// Composite 5-point Gauss-Lobatto on panels of width H (4 samples per panel, last a multiple of 4, at
/// kLobattoNode): H/180 (9, 49, 64, 49, 18, 49, 64, 49, ..., 18, ..., 49, 9), exact for polynomials of
/// degree 7 on each panel (Simpson: degree 3 on 2 equal steps, with as many samples per panel as 2).
inline QuadratureWeights lobatto_weights(double H) {
  const double c = H / 180.0;
  return {9.0 * c, 49.0 * c, 64.0 * c, 18.0 * c};
}

/// Weight of sample j of 0 ... last under w.
inline __attribute__((always_inline)) double quadrature_weight(int j, int last, const QuadratureWeights& w) {
  return (j == 0 || j == last) ? w.end : ((j & 1) ? w.odd : ((j & 2) ? w.two : w.four));
}

}  // namespace tetraj::detail
