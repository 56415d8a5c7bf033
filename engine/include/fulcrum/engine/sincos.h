// The engine's sine and cosine of a joint angle, computed together.
//
// Every revolute joint needs sin q and cos q in every algorithm. libm's are
// accurate but cost ~14 ns a pair here (a call, a floating-point environment
// save and restore, a dispatch on the CPU's features), and their last bit is
// libm's: another C library, or the same one choosing another code path on
// another CPU, may round differently. These are plain IEEE-754 arithmetic
// (additions and multiplications only, no fused multiply-add under the
// project's -ffp-contract=off), so they give the same bits on every machine
// and every compiler that honours IEEE double arithmetic.
//
// Method: x = k pi/2 + r with |r| <= pi/4, k = x 2/pi rounded to the nearest
// integer; pi/2 is split in three parts (33 + 33 + 53 bits, derived with
// 300-bit arithmetic) so that k times each of the first two is exact and the
// reduction loses nothing for |x| < 2^19. On [-pi/4, pi/4], sin r and cos r are
// their Taylor series through r^17 and r^18 (the first neglected term is below
// 1e-19), evaluated in Estrin's scheme for a short dependency chain; cos keeps
// the rounding error of 1 - r^2/2. The quadrant k mod 4 picks and signs them.
// Against glibc's sin and cos the results differ by at most 1 ulp for
// |x| <= 100 and 2 ulp up to 2^19, also next to the multiples of pi/2
// (tests/sincos_test.cpp, which also checks sin(-x) = -sin x, cos(-x) = cos x
// bit for bit, and exact values at 0).
//
// |x| >= 2^19 (and NaN, infinity) fall back to std::sin and std::cos: joint
// angles that large are outside what the reduction is exact for.
#pragma once

#include <cmath>
#include <cstdint>

namespace fulcrum {

inline void sinCos(double x, double& s, double& c) {
  if (!(std::fabs(x) < 0x1p19)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  if (std::fabs(x) < 0x1p-26) {  // sin x = x, cos x = 1 to the last bit (and sin -0 = -0)
    s = x;
    c = 1.0;
    return;
  }
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kP1 = 0x1.921fb544p+0;        // pi/2, first 33 bits
  constexpr double kP2 = 0x1.0b4611a6p-34;       // next 33 bits
  constexpr double kP3 = 0x1.3198a2e037073p-69;  // next 53 bits
  constexpr double kRound = 0x1.8p52;            // adding and subtracting it rounds to an integer
  const double kd = (x * kTwoOverPi + kRound) - kRound;
  const double r = ((x - kd * kP1) - kd * kP2) - kd * kP3;
  const double z = r * r, z2 = z * z, z4 = z2 * z2;

  // sin r = r + r z (s3 + s5 z + ... + s17 z^7), coefficients (-1)^n / (2n+1)!.
  constexpr double s3 = -0x1.5555555555555p-3, s5 = 0x1.1111111111111p-7, s7 = -0x1.a01a01a01a01ap-13,
                   s9 = 0x1.71de3a556c734p-19, s11 = -0x1.ae64567f544e4p-26, s13 = 0x1.6124613a86d09p-33,
                   s15 = -0x1.ae7f3e733b81fp-41, s17 = 0x1.952c77030ad4ap-49;
  const double ps = ((s3 + z * s5) + z2 * (s7 + z * s9)) + z4 * ((s11 + z * s13) + z2 * (s15 + z * s17));
  const double sr = r + (r * z) * ps;

  // cos r = 1 - z/2 + z^2 (c4 + c6 z + ... + c18 z^7), coefficients (-1)^n / (2n)!.
  constexpr double c4 = 0x1.5555555555555p-5, c6 = -0x1.6c16c16c16c17p-10, c8 = 0x1.a01a01a01a01ap-16,
                   c10 = -0x1.27e4fb7789f5cp-22, c12 = 0x1.1eed8eff8d898p-29, c14 = -0x1.93974a8c07c9dp-37,
                   c16 = 0x1.ae7f3e733b81fp-45, c18 = -0x1.6827863b97d97p-53;
  const double pc = ((c4 + z * c6) + z2 * (c8 + z * c10)) + z4 * ((c12 + z * c14) + z2 * (c16 + z * c18));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double cr = w + (((1.0 - w) - hz) + z2 * pc);

  // Quadrant without a branch (it is as random as the joint angles): swap
  // for odd k, negate sin for k = 2, 3 and cos for k = 1, 2 (mod 4).
  const unsigned k = static_cast<unsigned>(static_cast<std::int64_t>(kd)) & 3u;
  const double v[2] = {sr, cr};
  constexpr double kSinSign[4] = {1.0, 1.0, -1.0, -1.0}, kCosSign[4] = {1.0, -1.0, -1.0, 1.0};
  s = v[k & 1u] * kSinSign[k];
  c = v[(k & 1u) ^ 1u] * kCosSign[k];
}

}  // namespace fulcrum
