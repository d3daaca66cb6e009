// trackdyn SDK: four doubles as one value (GCC/clang vector extensions; AVX2 where the build
// targets it), for batch paths that update four supports at a time with exactly the operations of
// their per-point update (see law.hpp, `evaluate_batch`).
//
// Loads and stores go through memcpy (one unaligned vector move): no alignment or aliasing
// assumption, so the code is clean under clang's ASan/UBSan as well (an under-aligned vector
// typedef is GCC-only). Lane-wise `a ? b : c` selects with a mask `m4` from a comparison.
//
// Thread safety: plain values and pure functions.
#pragma once

#include <trackdyn/sdk/law.hpp>

#include <cstdint>
#include <cstring>

// Without AVX (an out-of-tree build without -march) GCC notes that a v4 argument or result would
// be passed differently from an AVX build; these helpers are always inlined, never called across
// that boundary, so the note says nothing here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace trackdyn::sdk::simd {

using v4 = double __attribute__((vector_size(32)));
/// Lane mask of a comparison of two v4 (all bits set = true).
using m4 = decltype(v4{} < v4{});

/// Four consecutive doubles from p (unaligned).
[[gnu::always_inline]] inline v4 load4(const double* p) {
  v4 x;
  std::memcpy(&x, p, sizeof x);
  return x;
}
/// Store four doubles at p (unaligned).
[[gnu::always_inline]] inline void store4(double* p, v4 x) { std::memcpy(p, &x, sizeof x); }
/// p[0], p[stride], p[2 stride], p[3 stride]: one state entry of four consecutive points.
[[gnu::always_inline]] inline v4 gather4(const double* p, int64_t stride) {
  return v4{p[0], p[stride], p[2 * stride], p[3 * stride]};
}
/// The inverse of gather4.
[[gnu::always_inline]] inline void scatter4(double* p, int64_t stride, v4 x) {
  p[0] = x[0];
  p[stride] = x[1];
  p[2 * stride] = x[2];
  p[3 * stride] = x[3];
}
/// All four lanes equal to x.
[[gnu::always_inline]] inline v4 splat4(double x) { return v4{x, x, x, x}; }
/// True if any lane of the mask is set.
[[gnu::always_inline]] inline bool any4(m4 m) { return (m[0] | m[1] | m[2] | m[3]) != 0; }

/// x, opaque to the optimiser (an empty asm, no instruction): a product passed through it is not
/// fused into the sum that uses it (no multiply-add contraction), so a scalar and a SIMD path that
/// must agree bit for bit round it alike whatever the compiler's contraction choices elsewhere.
/// A v4 lives in one register only where the build targets AVX; without it (an out-of-tree
/// build without -march) it is passed through memory instead.
template <class T>
[[gnu::always_inline]] inline T no_contract(T x) {
#if defined(__AVX__)
  asm("" : "+x"(x));
#else
  if constexpr (sizeof(T) > 16)
    asm("" : "+m"(x));
  else
    asm("" : "+x"(x));
#endif
  return x;
}

/// Lanes I0..I3 of the 8-lane concatenation (a, b): GCC's __builtin_shuffle, clang's
/// __builtin_shufflevector (the same operation).
template <int I0, int I1, int I2, int I3>
[[gnu::always_inline]] inline v4 shuffle4(v4 a, v4 b) {
#if defined(__clang__)
  return __builtin_shufflevector(a, b, I0, I1, I2, I3);
#else
  using i4 = long long __attribute__((vector_size(32)));
  return __builtin_shuffle(a, b, i4{I0, I1, I2, I3});
#endif
}

/// Transpose four rows of four (in place): row k of the result is entry k of the four input
/// rows. With rows loaded from four points' states (load4 at stride), entry k of the four points
/// in one vector: the gather of four state entries at once (and, applied again, their scatter).
[[gnu::always_inline]] inline void transpose4(v4& r0, v4& r1, v4& r2, v4& r3) {
  const v4 t0 = shuffle4<0, 4, 2, 6>(r0, r1), t1 = shuffle4<1, 5, 3, 7>(r0, r1);
  const v4 t2 = shuffle4<0, 4, 2, 6>(r2, r3), t3 = shuffle4<1, 5, 3, 7>(r2, r3);
  r0 = shuffle4<0, 1, 4, 5>(t0, t2);
  r1 = shuffle4<0, 1, 4, 5>(t1, t3);
  r2 = shuffle4<2, 3, 6, 7>(t0, t2);
  r3 = shuffle4<2, 3, 6, 7>(t1, t3);
}
/// Entries 0..3 of four points' states (p: the first point's entry 0, `stride` doubles apart):
/// out[k] = entry k of the four points.
[[gnu::always_inline]] inline void load4x4(const double* p, int64_t stride, v4 (&out)[4]) {
  for (int k = 0; k < 4; ++k) out[k] = load4(p + k * stride);
  transpose4(out[0], out[1], out[2], out[3]);
}
/// The inverse of load4x4: entry k of the four points from in[k].
[[gnu::always_inline]] inline void store4x4(double* p, int64_t stride, v4 (&in)[4]) {
  transpose4(in[0], in[1], in[2], in[3]);
  for (int k = 0; k < 4; ++k) store4(p + k * stride, in[k]);
}

/// The frame of an evaluate_batch that updates four points at a time: `lanes(i)` updates points
/// i..i+3 (outputs and trial state) and returns the mask of the lanes it does not give (e.g. a
/// load beyond a series); those points, and the last count % 4, go through `point(p)` -- the law's
/// per-point update, bool(Point&) -- which overwrites whatever `lanes` wrote for them. Returns the
/// first point whose per-point update failed, or -1 (as evaluate_batch, see law.hpp).
template <class Lanes, class PointUpdate>
[[gnu::always_inline]] inline int64_t batch4(const td_batch& b, Lanes&& lanes, PointUpdate&& point) {
  const int64_t s = b.state_size;
  int64_t failed = -1;
  const auto one = [&](int64_t i) {
    Point p{b.committed + s * i, b.trial + s * i, b.u[i], b.v[i], b.length[i], b.dt};
    const bool ok = point(p);
    b.force[i] = p.force;
    b.dfdu[i] = p.dfdu;
    b.dfdv[i] = p.dfdv;
    if (!ok && failed < 0) failed = i;
  };
  int64_t i = 0;
  for (; i + 4 <= b.count; i += 4) {
    const m4 slow = lanes(i);
    if (any4(slow))
      for (int q = 0; q < 4; ++q)
        if (slow[q]) one(i + q);
  }
  for (; i < b.count; ++i) one(i);
  return failed;
}

}  // namespace trackdyn::sdk::simd

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
