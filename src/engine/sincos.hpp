// Inline sine and cosine of one angle (private header).
//
// Why not libm: the joint angles enter every right-hand side, witness and sample through
// sin φ and cos φ, and glibc's sincos (an out-of-line call, general range reduction,
// errno handling) was 29 % (PMLA) and 33 % (human arm) of a whole simulation. The angles
// here are small (|φ| <= 0.22 rad in the validated domain, h <= 30 mm), so an inline
// polynomial that the compiler schedules between the other arithmetic halves the latency
// (≈ 8 ns vs 17 ns on the development VM, generic x86-64 without FMA).
//
// Accuracy (tests/unit/engine/sincos_test.cpp, against std::sin/std::cos): within 2 ulp for
// |x| <= π/4; absolute error <= 4e-16 for |x| <= 1e5 (Cody–Waite reduction by π/2 in
// three parts); beyond that, and for NaN/inf, libm is called.
//
// The polynomials are the Taylor series with exact coefficients 1/n!: on |x| <= π/4 the
// first omitted terms, x^17/17! and x^18/18!, are below 5e-17 (less than half an ulp of
// the result), so no fitted (minimax) constants are needed.
#pragma once

#include <cmath>

namespace hrimpact::detail {

/// sin x and cos x for |x| <= π/4 (no range reduction).
[[gnu::always_inline]] inline void SinCosKernel(double x, double& s, double& c) {
  const double z = x * x;
  // sin x = x (1 - z/3! + z²/5! - ... - z⁷/15!), a polynomial in z.
  constexpr double s3 = -1.0 / 6, s5 = 1.0 / 120, s7 = -1.0 / 5040, s9 = 1.0 / 362880,
                   s11 = -1.0 / 39916800, s13 = 1.0 / 6227020800.0, s15 = -1.0 / 1307674368000.0;
  // cos x = 1 - z/2! + z²/4! - ... + z⁸/16!.
  constexpr double c2 = -0.5, c4 = 1.0 / 24, c6 = -1.0 / 720, c8 = 1.0 / 40320,
                   c10 = -1.0 / 3628800, c12 = 1.0 / 479001600.0, c14 = -1.0 / 87178291200.0,
                   c16 = 1.0 / 20922789888000.0;
  // Estrin's scheme (powers z², z⁴ in parallel) instead of Horner: half the latency
  // of the dependent multiply-add chain, which is what an RHS evaluation waits on.
  const double z2 = z * z, z4 = z2 * z2;
  const double ps = (s3 + s5 * z) + z2 * (s7 + s9 * z) + z4 * ((s11 + s13 * z) + z2 * s15);
  const double pc = (c4 + c6 * z) + z2 * (c8 + c10 * z) + z4 * ((c12 + c14 * z) + z2 * c16);
  s = std::copysign(x + x * z * ps, x);  // sin has x's sign here (also sin(-0) = -0)
  // 1 + z c2 + z² pc: the two leading terms last keep the rounding error below an ulp.
  const double w = 1.0 + z * c2;
  c = w + (((1.0 - w) + z * c2) + z2 * pc);
}

/// sin/cos beyond |x| <= π/4 (out of line: the joint angles rarely get there).
[[gnu::noinline]] inline void SinCosReduced(double x, double& s, double& c) {
  if (std::fabs(x) <= 1e5) {
    // x = k π/2 + r, |r| <= π/4 (slightly more when k rounds), π/2 split in three parts
    // whose first two have trailing zero bits so that k * part is exact for |k| < 2^20.
    constexpr double kTwoOverPi = 0.63661977236758134308;
    constexpr double kP1 = 1.57079632673412561417e+00;  // first 33 bits of π/2
    constexpr double kP2 = 6.07710050630396597660e-11;  // next 33 bits
    constexpr double kP3 = 2.02226624879595063154e-21;  // the rest
    const double k = std::nearbyint(x * kTwoOverPi);
    const double r = ((x - k * kP1) - k * kP2) - k * kP3;
    double sr, cr;
    SinCosKernel(r, sr, cr);
    switch (static_cast<long>(k) & 3) {
      case 0:
        s = sr;
        c = cr;
        break;
      case 1:
        s = cr;
        c = -sr;
        break;
      case 2:
        s = -sr;
        c = -cr;
        break;
      default:
        s = -cr;
        c = sr;
        break;
    }
    return;
  }
  s = std::sin(x);  // huge, NaN or inf
  c = std::cos(x);
}

/// s = sin x, c = cos x.
[[gnu::always_inline]] inline void SinCos(double x, double& s, double& c) {
  constexpr double kPiOver4 = 0.78539816339744830962;
  if (std::fabs(x) <= kPiOver4) [[likely]] {
    SinCosKernel(x, s, c);
    return;
  }
  SinCosReduced(x, s, c);
}

}  // namespace hrimpact::detail
