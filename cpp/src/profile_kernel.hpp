/// @file profile_kernel.hpp (private)
/// The sample loops of Profile::sample_phase on plain doubles, in a translation unit of their own so that
/// they can be compiled for several instruction sets (multiversion.hpp). Samples j = 0 .. n - 1 at
/// t_j = t0 + j h, with tau_j = t_j - T (T: the phase's start) and the phase's start state v0 = sd(T),
/// p0 = s(T). `sddd` may be nullptr (not written).
#pragma once

namespace tetraj::detail {

/// A phase of constant acceleration a0 (a hold or the cruise): sdd = a0, sddd = 0.
void sample_constant_phase(int n, double t0, double h, double T, double a0, double v0, double p0, double* s,
                           double* sd, double* sdd, double* sddd);

/// A raised-cosine phase: sdd = a0 + d/2 (1 - cos(w tau)), sddd = d/2 w sin(w tau), and their integrals
/// sd = v0 + m tau - d/2 sin(w tau) / w, s = p0 + v0 tau + m tau^2 / 2 + d/2 (cos(w tau) - 1) / w^2
/// (m = a0 + d/2). The angles: sincos at every 32nd sample, the next three by one rotation by w h each,
/// the rest by a rotation by 4 w h from four samples back (four independent chains: at most 10 rotations
/// from an exact value).
void sample_raised_cosine_phase(int n, double t0, double h, double T, double w, double a0, double d,
                                double v0, double p0, double* s, double* sd, double* sdd, double* sddd);

/// The same two at the nodes of composite Gauss-Lobatto on panels of width H: sample j at
/// t_j = t0 + (j / 4 + kLobattoNode[j % 4]) H (quadrature.hpp). The raised cosine: sincos at every 32nd
/// sample (a panel's first node), the panel's other three nodes by one rotation from it, the rest by a
/// rotation by w H from the same node of the previous panel (at most 8 rotations from an exact value);
/// the rotations' angles by Taylor series up to pi/4 (a piece of 2 panels or more), by libm beyond.
void sample_constant_panels(int n, double t0, double H, double T, double a0, double v0, double p0, double* s,
                            double* sd, double* sdd, double* sddd);
void sample_raised_cosine_panels(int n, double t0, double H, double T, double w, double a0, double d,
                                 double v0, double p0, double* s, double* sd, double* sdd, double* sddd);

}  // namespace tetraj::detail
