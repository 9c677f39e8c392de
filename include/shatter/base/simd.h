/**
 * @file
 * Batches of doubles for the element kernels: one element per SIMD lane
 * (GCC/Clang vector extensions: arithmetic is element-wise, scalars
 * broadcast; with -march=native a batch is one AVX-512 register or two AVX2
 * ones), lane masks, and the elementary functions the constitutive laws
 * need (exp, log, powers, square and cube roots) evaluated on all lanes at
 * once.
 *
 * Why own exp and log: the Johnson-Cook return evaluates eps^n, ln(rate)
 * and T*^m in every Newton iteration of every plastic element; with glibc's
 * scalar exp/log/pow these calls were 25-40 % of the full kernel.  The
 * batch versions here are the classical ones (Cody-Waite reduction and a
 * degree-13 Taylor polynomial for exp, the atanh series of the reduced
 * mantissa for log, as in fdlibm) and agree with glibc to 1-2 ulp on
 * their domain (tests/core/simd_math checks it; a power a^b = exp(b ln a)
 * adds the rounding of b ln a, about |b ln a| ulp): 0 < x < inf for log
 * (x below the smallest normal double is taken as that, log -> -708.4),
 * |x| < 709 for exp (exp(x) = 0 below -708, no subnormal results).
 */
#ifndef shatter_base_simd_h
#define shatter_base_simd_h

#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__AVX512DQ__)
#  include <immintrin.h>
#endif

// No deal.II needed here: the batches are plain vector types.
#define SHATTER_SIMD_INLINE __attribute__((always_inline)) inline

namespace shatter
{
  namespace Simd
  {
    /** Lanes per batch. */
    constexpr unsigned int width = 8;

    /** One double per lane. */
    using Batch = double __attribute__((vector_size(8 * width)));
    /** One 64-bit integer per lane: comparisons of batches give -1 / 0. */
    using Mask = std::int64_t __attribute__((vector_size(8 * width)));

    /** a where @p m is set, else b. */
    SHATTER_SIMD_INLINE Batch
    select(const Mask m, const Batch a, const Batch b)
    {
      return m ? a : b;
    }

    SHATTER_SIMD_INLINE Batch
    select(const Mask m, const double a, const Batch b)
    {
      return m ? Batch{} + a : b;
    }

    SHATTER_SIMD_INLINE Batch
    select(const Mask m, const Batch a, const double b)
    {
      return m ? a : Batch{} + b;
    }

    SHATTER_SIMD_INLINE Batch
    max(const Batch a, const Batch b)
    {
      return a > b ? a : b;
    }

    SHATTER_SIMD_INLINE Batch
    min(const Batch a, const Batch b)
    {
      return a < b ? a : b;
    }

    SHATTER_SIMD_INLINE Batch
    clamp(const Batch a, const double lo, const double hi)
    {
      return min(max(a, Batch{} + lo), Batch{} + hi);
    }

    SHATTER_SIMD_INLINE Batch
    abs(const Batch a)
    {
      return a < 0 ? -a : a;
    }

    /** The lanes of @p m as the bits of an integer, lane 0 lowest (with
     *  AVX-512 one instruction, vpmovq2m; the compilers' lane-by-lane
     *  extraction costs a dozen). */
    SHATTER_SIMD_INLINE unsigned int
    bits(const Mask m)
    {
#if defined(__AVX512DQ__)
      return _mm512_movepi64_mask(reinterpret_cast<__m512i>(m));
#else
      unsigned int r = 0;
      for (unsigned int l = 0; l < width; ++l)
        r |= unsigned(m[l] & 1) << l;
      return r;
#endif
    }

    /** Whether any / every lane of @p m is set. */
    SHATTER_SIMD_INLINE bool
    any(const Mask m)
    {
      return bits(m) != 0;
    }

    SHATTER_SIMD_INLINE bool
    all(const Mask m)
    {
      return bits(m) == (1u << width) - 1;
    }

    /** Sum of the lanes, lane 0 first (a fixed order: bitwise the same
     *  in every run). */
    SHATTER_SIMD_INLINE double
    sum(const Batch a)
    {
      double r = 0;
      for (unsigned int l = 0; l < width; ++l)
        r += a[l];
      return r;
    }

    /** Largest lane. */
    SHATTER_SIMD_INLINE double
    max_lane(const Batch a)
    {
      double r = a[0];
      for (unsigned int l = 1; l < width; ++l)
        r = r > a[l] ? r : a[l];
      return r;
    }

    /** The lanes of @p good as a mask. */
    SHATTER_SIMD_INLINE Mask
    mask(const bool (&good)[width])
    {
      Mask m;
      for (unsigned int l = 0; l < width; ++l)
        m[l] = good[l] ? -1 : 0;
      return m;
    }

    /** Correctly rounded square root on every lane. */
    SHATTER_SIMD_INLINE Batch
    sqrt(const Batch a)
    {
      Batch r;
      for (unsigned int l = 0; l < width; ++l)
        r[l] = __builtin_sqrt(a[l]);
      return r;
    }

    /** a[idx[l]] per lane. */
    SHATTER_SIMD_INLINE Batch
    gather(const double *a, const unsigned int (&idx)[width])
    {
      Batch r;
      for (unsigned int l = 0; l < width; ++l)
        r[l] = a[idx[l]];
      return r;
    }

    /** a[idx[l]] = v[l] on the lanes of @p good. */
    SHATTER_SIMD_INLINE void
    scatter(double *a,
            const unsigned int (&idx)[width],
            const bool (&good)[width],
            const Batch v)
    {
      for (unsigned int l = 0; l < width; ++l)
        if (good[l])
          a[idx[l]] = v[l];
    }

    /** e^x, see the file documentation for the domain. */
    SHATTER_SIMD_INLINE Batch
    exp(const Batch x_in)
    {
      // x = k ln 2 + r, |r| <= ln 2 / 2, ln 2 split so that k ln2_hi is
      // exact (Cody-Waite); k by the round-to-nearest of adding 1.5 2^52.
      const Batch  x      = clamp(x_in, -708., 709.);
      const double magic  = 6755399441055744.0;
      const double ln2_hi = 6.93147180369123816490e-01;
      const double ln2_lo = 1.90821492927058770002e-10;
      const Batch  t      = x * 1.44269504088896338700 + magic;
      const Batch  kd     = t - magic;
      const Batch  r      = (x - kd * ln2_hi) - kd * ln2_lo;
      // Taylor to r^13: truncation below 4e-18 relative.
      Batch p = Batch{} + 1. / 6227020800.;
      p       = p * r + 1. / 479001600.;
      p       = p * r + 1. / 39916800.;
      p       = p * r + 1. / 3628800.;
      p       = p * r + 1. / 362880.;
      p       = p * r + 1. / 40320.;
      p       = p * r + 1. / 5040.;
      p       = p * r + 1. / 720.;
      p       = p * r + 1. / 120.;
      p       = p * r + 1. / 24.;
      p       = p * r + 1. / 6.;
      p       = p * r + 0.5;
      p       = p * r + 1.;
      p       = p * r + 1.;
      // 2^k from its bits; k is in the low bits of t (no conversion
      // instruction needed, which AVX2 lacks for 64-bit integers).
      const Mask  k     = (Mask)t - (Mask)(Batch{} + magic);
      const Batch scale = (Batch)((k + 1023) << 52);
      return select(x_in < -708., 0., p * scale);
    }

    /** ln x, see the file documentation for the domain. */
    SHATTER_SIMD_INLINE Batch
    log(const Batch x_in)
    {
      const Batch x = max(x_in, Batch{} + std::numeric_limits<double>::min());
      const Mask  bits = (Mask)x;
      // x = 2^k m, m in [sqrt(1/2), sqrt(2)).
      Mask       k   = (bits >> 52) - 1023;
      const Mask mb  = (bits & 0x000FFFFFFFFFFFFFLL) | 0x3FF0000000000000LL;
      Batch      m   = (Batch)mb;
      const Mask big = m > 1.41421356237309504880;
      m              = select(big, 0.5 * m, m);
      k -= big; // big is -1 where set
      // k as a double: its bits added to those of 1.5 2^52.
      const double magic = 6755399441055744.0;
      const Batch  kd    = (Batch)(k + (Mask)(Batch{} + magic)) - magic;
      // ln m = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.1716: the series
      // to s^19 leaves 2e-17 relative.
      const Batch f  = m - 1;
      const Batch s  = f / (2 + f);
      const Batch s2 = s * s;
      Batch       p  = Batch{} + 1. / 19;
      p              = p * s2 + 1. / 17;
      p              = p * s2 + 1. / 15;
      p              = p * s2 + 1. / 13;
      p              = p * s2 + 1. / 11;
      p              = p * s2 + 1. / 9;
      p              = p * s2 + 1. / 7;
      p              = p * s2 + 1. / 5;
      p              = p * s2 + 1. / 3;
      // ln m = f - 2 s (f / 2) + 2 s s2 p, written so that the leading
      // term is f itself (f - s f = 2 s exactly in real arithmetic).
      const Batch  ln_m   = f - s * (f - 2 * s2 * p);
      const double ln2_hi = 6.93147180369123816490e-01;
      const double ln2_lo = 1.90821492927058770002e-10;
      return kd * ln2_hi + (kd * ln2_lo + ln_m);
    }

    /** a^b = exp(b ln a) for a > 0. */
    SHATTER_SIMD_INLINE Batch
    pow(const Batch a, const double b)
    {
      return exp(b * log(a));
    }

    /** Cube root of a > 0. */
    SHATTER_SIMD_INLINE Batch
    cbrt(const Batch a)
    {
      // One Newton step on exp(ln a / 3) brings it to round-off.
      const Batch y = exp((1. / 3) * log(a));
      return y - (y - a / (y * y)) * (1. / 3);
    }
  } // namespace Simd
} // namespace shatter

#endif
