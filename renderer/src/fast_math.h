#pragma once
// Short, branch-free stand-ins for libm functions on the shading path, accurate to about
// single precision (what the frame is stored in). Plain arithmetic on SSE2, which every x86-64
// has: the same inputs give the same bits on any thread and any x86-64 CPU.
#include <emmintrin.h>

#include <cstdint>
#include <cstring>

// The eight-lane helpers are always inlined: no vector crosses a call boundary, whatever GCC's
// note on the AVX calling convention says.
#pragma GCC diagnostic ignored "-Wpsabi"

// The shading path's packet functions are compiled for AVX2 and for baseline x86-64 (GCC's
// target_clones; none without optimisation or with -DFLYPATH_NO_SIMD_CLONES), without FMA, so
// both give the same bits and the eight-lane helpers below are one instruction an operation.
// An eight-lane vector is passed differently with AVX, so only functions of pointers,
// references and scalars are cloned and every helper taking a vector is always inlined.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    defined(__OPTIMIZE__) && !defined(FLYPATH_NO_SIMD_CLONES)
#define FLYPATH_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define FLYPATH_SIMD_CLONES
#endif
#define FLYPATH_INLINE_LANES __attribute__((always_inline)) inline
#define FLYPATH_INLINE_LAMBDA __attribute__((always_inline))

namespace flypath::fastmath {

// exp of four floats at once, relative error under 3e-6 (arguments clamped to [-87, 88]):
// 2^t with t = x log2(e) split into the nearest integer n and f in [-1/2, 1/2]; 2^f by its
// Taylor series to the 6th power, 2^n into the exponent bits.
FLYPATH_INLINE_LANES __m128 exp4(__m128 x) {
    x = _mm_min_ps(_mm_max_ps(x, _mm_set1_ps(-87.0f)), _mm_set1_ps(88.0f));
    const __m128 t = _mm_mul_ps(x, _mm_set1_ps(1.44269504088896341f));
    const __m128i n = _mm_cvtps_epi32(t);  // round to nearest (the default MXCSR mode)
    const __m128 f = _mm_mul_ps(_mm_sub_ps(t, _mm_cvtepi32_ps(n)), _mm_set1_ps(0.693147180559945f));
    // e^f for |f| <= ln(2) / 2.
    __m128 p = _mm_set1_ps(1.0f / 720.0f);
    p = _mm_add_ps(_mm_mul_ps(p, f), _mm_set1_ps(1.0f / 120.0f));
    p = _mm_add_ps(_mm_mul_ps(p, f), _mm_set1_ps(1.0f / 24.0f));
    p = _mm_add_ps(_mm_mul_ps(p, f), _mm_set1_ps(1.0f / 6.0f));
    p = _mm_add_ps(_mm_mul_ps(p, f), _mm_set1_ps(0.5f));
    p = _mm_add_ps(_mm_mul_ps(p, f), _mm_set1_ps(1.0f));
    p = _mm_add_ps(_mm_mul_ps(p, f), _mm_set1_ps(1.0f));
    const __m128i scale = _mm_slli_epi32(_mm_add_epi32(n, _mm_set1_epi32(127)), 23);
    return _mm_mul_ps(p, _mm_castsi128_ps(scale));
}

// Eight floats or ints, one per lane of a ray packet (GCC vector extensions: on baseline
// x86-64 each operation is two SSE2 instructions). Comparisons give -1 (true) or 0 per lane.
using f8 = float __attribute__((vector_size(32), aligned(32)));
using i8 = std::int32_t __attribute__((vector_size(32), aligned(32)));

FLYPATH_INLINE_LANES f8 splat(float v) { return f8{v, v, v, v, v, v, v, v}; }
FLYPATH_INLINE_LANES i8 splati(std::int32_t v) { return i8{v, v, v, v, v, v, v, v}; }
FLYPATH_INLINE_LANES f8 load8(const float* p) {
    f8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
FLYPATH_INLINE_LANES i8 load8i(const std::int32_t* p) {
    i8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
FLYPATH_INLINE_LANES f8 select(i8 mask, f8 a, f8 b) {
    const i8 bits = (mask & i8(a)) | (~mask & i8(b));
    return f8(bits);
}
FLYPATH_INLINE_LANES f8 min(f8 a, f8 b) { return select(a < b, a, b); }
FLYPATH_INLINE_LANES f8 max(f8 a, f8 b) { return select(a > b, a, b); }
FLYPATH_INLINE_LANES f8 abs(f8 a) { return f8(i8(a) & splati(0x7FFFFFFF)); }
// Applies an SSE function of four floats to both halves of eight lanes, in place.
FLYPATH_INLINE_LANES void onHalves(f8& a, __m128 (*op)(__m128)) {
    __m128 half[2];
    std::memcpy(half, &a, sizeof a);
    half[0] = op(half[0]);
    half[1] = op(half[1]);
    std::memcpy(&a, half, sizeof a);
}
FLYPATH_INLINE_LANES f8 sqrt(f8 a) {
    onHalves(a, [](__m128 h) { return _mm_sqrt_ps(h); });
    return a;
}
// floor, as ints, for |x| < 2^31.
FLYPATH_INLINE_LANES i8 floorToInt(f8 x) {
    const i8 truncated = __builtin_convertvector(x, i8);
    return truncated + (__builtin_convertvector(truncated, f8) > x);  // true is -1
}
FLYPATH_INLINE_LANES f8 toFloat(i8 i) { return __builtin_convertvector(i, f8); }

// cos(x) within 2e-7 + 1e-7 |x| ulp-wise for |x| < 8192 (Cephes' cosf: reduction by pi/2 in
// three parts, minimax polynomials on [-pi/4, pi/4]).
FLYPATH_INLINE_LANES f8 cos(f8 x) {
    const f8 q = x * splat(0.636619772367581343f);
    const i8 j = floorToInt(q + splat(0.5f));
    const f8 jf = toFloat(j);
    const f8 r = ((x - jf * splat(1.5703125f)) - jf * splat(4.837512969970703125e-4f)) -
                 jf * splat(7.54978995489188216e-8f);
    const f8 r2 = r * r;
    const f8 c = splat(1.0f) - splat(0.5f) * r2 +
                 r2 * r2 *
                     (splat(4.166664568298827e-2f) +
                      r2 * (splat(-1.388731625493765e-3f) + r2 * splat(2.443315711809948e-5f)));
    const f8 s = r + r * r2 *
                         (splat(-1.6666654611e-1f) +
                          r2 * (splat(8.3321608736e-3f) + r2 * splat(-1.9515295891e-4f)));
    // cos(r + j pi/2): c, -s, -c, s for j = 0, 1, 2, 3 (mod 4).
    const f8 value = select((j & 1) != 0, s, c);
    return f8(i8(value) ^ (((j + 1) & 2) << 30));
}

// exp of eight lanes (exp4 on each half).
FLYPATH_INLINE_LANES f8 exp(f8 x) {
    onHalves(x, exp4);
    return x;
}

// log2(x) within 1e-6 for finite x > 0 (Embree's and OIIO's approach: the exponent from the
// bits; log2 of the mantissa m in [sqrt(1/2), sqrt(2)) as 2 atanh(s) / ln 2, s = (m-1)/(m+1)).
FLYPATH_INLINE_LANES f8 log2(f8 x) {
    i8 bits = i8(x);
    i8 exponent = ((bits >> 23) & 0xFF) - 127;
    bits = (bits & 0x007FFFFF) | 0x3F800000;  // m in [1, 2)
    f8 m = f8(bits);
    const i8 high = m > splat(1.41421356f);
    m = select(high, m * splat(0.5f), m);
    exponent -= high;  // true is -1
    const f8 s = (m - splat(1.0f)) / (m + splat(1.0f)), s2 = s * s;
    const f8 atanh = s * (splat(1.0f) + s2 * (splat(1.0f / 3.0f) +
                                              s2 * (splat(1.0f / 5.0f) + s2 * splat(1.0f / 7.0f))));
    return toFloat(exponent) + splat(2.88539008177792681f) * atanh;
}

}  // namespace flypath::fastmath
