#include "torq/common/sin_cos.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

namespace torq {
namespace {

constexpr int kLanes = kSinCosBlock;  // one AVX-512 register of doubles, or two AVX ones

// pi / 2 as the sum of three doubles (each the rounded remainder of the one before),
// and 2 / pi, from 80 digits of pi.
constexpr double kHalfPi1 = 0x1.921fb54442d18p+0;
constexpr double kHalfPi2 = 0x1.1a62633145c07p-54;
constexpr double kHalfPi3 = -0x1.f1976b7ed8fbcp-110;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
// Adding 1.5 * 2^52 rounds a double of magnitude below 2^51 to an integer (the current
// rounding mode: to nearest), which then sits in the sum's low mantissa bits.
constexpr double kRoundingShift = 0x1.8p52;

// 1 / n! for the Taylor series of sin and cos on [-pi/4, pi/4], through r^17 and r^18: the
// first terms left out, (pi/4)^19 / 19! and (pi/4)^20 / 20!, are below 1e-19. (Through r^15
// and r^16 the truncation alone reached 0.4 ulp near pi/4.)
constexpr double kInverseFactorial[19] = {
    1.0,
    1.0,
    1.0 / 2,
    1.0 / 6,
    1.0 / 24,
    1.0 / 120,
    1.0 / 720,
    1.0 / 5040,
    1.0 / 40320,
    1.0 / 362880,
    1.0 / 3628800,
    1.0 / 39916800,
    1.0 / 479001600,
    1.0 / 6227020800,
    1.0 / 87178291200,
    1.0 / 1307674368000,
    1.0 / 20922789888000,
    1.0 / 355687428096000,
    1.0 / 6402373705728000,
};

// a + b r2 + c r4 + d r6 by Estrin's scheme: two independent products, then one more, where
// Horner's rule chains three (the block's time is the latency of its longest chain).
inline double cubic(double a, double b, double c, double d, double r2, double r4) {
  return std::fma(std::fma(d, r2, c), r4, std::fma(b, r2, a));
}

// One block of kLanes angles; returns nonzero if an angle needs libm (see sin_cos). Written
// lane by lane without branches, so that the compiler turns the loop into vector
// instructions (the quadrant selections become blends).
int sin_cos_block(const double* x, double* s, double* c) {
  int out_of_range = 0;
  for (int i = 0; i < kLanes; ++i) {
    // x = k pi/2 + r, |r| <= pi/4 (slightly more where x * 2/pi rounds the other way).
    const double shifted = std::fma(x[i], kTwoOverPi, kRoundingShift);
    const double k = shifted - kRoundingShift;
    std::int64_t k_bits;
    std::memcpy(&k_bits, &shifted, sizeof k_bits);
    // x - k pi/2 as r + r_lo. With the first part of pi/2 the fused multiply-add is exact
    // (x and k pi/2 are multiples of ulp(pi/2) / 2, their difference below 1 in magnitude);
    // k times the second part is t + t_error exactly; r1 - t rounds to r, whose error
    // (exact too: |r1| >= |t| but where they cancel, which is exact) goes to r_lo with the
    // rest. Without t_error, results near zero (x near a multiple of pi/2) were off by
    // hundreds of ulps of their own size.
    const double r1 = std::fma(-k, kHalfPi1, x[i]);
    const double t = k * kHalfPi2;
    const double t_error = std::fma(k, kHalfPi2, -t);
    const double r = r1 - t;
    const double r_lo = ((r1 - r) - t) - (t_error + k * kHalfPi3);
    const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
    const double r2_error = std::fma(r, r, -r2);  // r^2 - r2, exactly
    const double* f = kInverseFactorial;
    // sin r = r + r^3 p(r^2) + r_lo (to first order in r_lo), p of degree 7 in r^2.
    const double p = std::fma(cubic(-f[11], f[13], -f[15], f[17], r2, r4), r8,
                              cubic(-f[3], f[5], -f[7], f[9], r2, r4));
    const double sin_r = r + std::fma(p * r2, r, r_lo);
    // cos r = 1 - r^2 / 2 + r^4 q(r^2) - r r_lo, q of degree 7 in r^2, with 1 - r^2 / 2
    // summed compensated (the rounding of 1 - r2 / 2 and r2's own are added back).
    const double q = std::fma(cubic(f[12], -f[14], f[16], -f[18], r2, r4), r8,
                              cubic(f[4], -f[6], f[8], -f[10], r2, r4));
    const double half_r2 = 0.5 * r2;
    const double head = 1.0 - half_r2;
    const double tail = ((1.0 - head) - half_r2) - 0.5 * r2_error;
    const double cos_r = head + (tail + std::fma(r4, q, -r * r_lo));
    // sin and cos of k pi/2 + r by the quadrant k mod 4.
    const int quadrant = static_cast<int>(k_bits & 3);
    const double sin_part = (quadrant & 1) ? cos_r : sin_r;
    const double cos_part = (quadrant & 1) ? sin_r : cos_r;
    // sin(-0) = -0, whose sign the sum r + ... loses.
    s[i] = x[i] == 0 ? x[i] : (quadrant & 2) ? -sin_part : sin_part;
    c[i] = ((quadrant + 1) & 2) ? -cos_part : cos_part;
    // Also infinities and NaN, which fail the comparison.
    out_of_range |= !(std::abs(x[i]) <= kLargestVectorAngle);
  }
  return out_of_range;
}

}  // namespace

void sin_cos(const double* angles, int count, double* sines, double* cosines) {
  int out_of_range = 0, start = 0;
  for (; start + kLanes <= count; start += kLanes)
    out_of_range |= sin_cos_block(angles + start, sines + start, cosines + start);
  if (start < count) {  // the last, partial block through a padded copy
    double x[kLanes] = {}, s[kLanes], c[kLanes];
    for (int i = start; i < count; ++i) x[i - start] = angles[i];
    out_of_range |= sin_cos_block(x, s, c);
    for (int i = start; i < count; ++i) {
      sines[i] = s[i - start];
      cosines[i] = c[i - start];
    }
  }
  if (!out_of_range) return;
  for (int i = 0; i < count; ++i)
    if (!(std::abs(angles[i]) <= kLargestVectorAngle)) {
      sines[i] = std::sin(angles[i]);
      cosines[i] = std::cos(angles[i]);
    }
}

}  // namespace torq
