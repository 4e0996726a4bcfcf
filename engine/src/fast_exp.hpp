#pragma once
// exp(x) for x in [-700, 0], written so that the compiler can vectorize it inside the pair
// loop (the Gaussian weight is the kernel's one transcendental). Cody-Waite reduction
// x = k ln2 + f, |f| <= ln2/2, and a degree-13 Taylor polynomial: error below 2 ulp of
// std::exp (tests/engine/fast_exp_test.cpp checks it). No clamp inside: a select on a
// constant makes GCC split the loop into branches and give up vectorizing; callers keep
// x in range.

#include <bit>
#include <cstdint>

namespace sweep::engine {

[[gnu::always_inline]] inline double exp_nonpositive(double x) {
  constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer in the low bits
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  double kd = x * kLog2e + kShifter;
  const std::uint64_t kbits = std::bit_cast<std::uint64_t>(kd);
  kd -= kShifter;
  double f = x - kd * kLn2Hi;
  f = f - kd * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * f + 1.0 / 479001600.0;
  p = p * f + 1.0 / 39916800.0;
  p = p * f + 1.0 / 3628800.0;
  p = p * f + 1.0 / 362880.0;
  p = p * f + 1.0 / 40320.0;
  p = p * f + 1.0 / 5040.0;
  p = p * f + 1.0 / 720.0;
  p = p * f + 1.0 / 120.0;
  p = p * f + 1.0 / 24.0;
  p = p * f + 1.0 / 6.0;
  p = p * f + 0.5;
  p = p * f + 1.0;
  p = p * f + 1.0;
  // The low 12 bits of kbits hold k mod 4096, so this is the biased exponent of 2^k.
  const double scale = std::bit_cast<double>((kbits + 1023) << 52);
  return p * scale;
}

/// exp(x) for x in [-1, 0] (the Gaussian weight when eta <= 1): one near-minimax degree-12
/// polynomial (Chebyshev fit on [-1, 0]), no range reduction; error below 4 ulp.
[[gnu::always_inline]] inline double exp_unit_interval(double x) {
  // Estrin's scheme: the same polynomial in a tree of depth 4 instead of a chain of 12
  // dependent FMAs, so that the pair loop is not bound by FMA latency.
  constexpr double c0 = 1.0, c1 = 0.999999999999999, c2 = 0.4999999999999427,
                   c3 = 0.16666666666540417, c4 = 0.041666666652193346, c5 = 0.008333333234481316,
                   c6 = 0.0013888884549085943, c7 = 0.00019841141919339013,
                   c8 = 2.4798998659720724e-05, c9 = 2.7521178006932173e-06,
                   c10 = 2.721363367981267e-07, c11 = 2.2905624278899246e-08,
                   c12 = 1.2719039650810423e-09;
  const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
  const double q0 = c1 * x + c0, q1 = c3 * x + c2, q2 = c5 * x + c4, q3 = c7 * x + c6;
  const double q4 = c9 * x + c8, q5 = c11 * x + c10;
  const double r0 = q1 * x2 + q0, r1 = q3 * x2 + q2, r2 = q5 * x2 + q4;
  const double s0 = r1 * x4 + r0, s1 = c12 * x4 + r2;
  return s1 * x8 + s0;
}

}  // namespace sweep::engine
