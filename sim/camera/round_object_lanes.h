// The round object's row kernel (IntersectRoundObjectRow, round_object.h) written once over a
// lane type: SSE4.1's two doubles (round_object.cc) and AVX2's four (round_object_avx2.cc,
// the one file built with -mavx2, called only when the CPU has AVX2). Every lane does
// IntersectRoundObject's and AngleAboutZ's operations in their order, selecting where they
// branch, so both kernels give the scalar code's bits.
//
// Include only from those two files. Everything here has internal linkage (an unnamed
// namespace), and the header includes nothing with inline code but the intrinsics and C's
// math.h: a function compiled with -mavx2 that had external linkage could be the copy the
// linker keeps for every caller, and crash a CPU without AVX2.
#ifndef UAVRECON_SIM_CAMERA_ROUND_OBJECT_LANES_H_
#define UAVRECON_SIM_CAMERA_ROUND_OBJECT_LANES_H_

#include <math.h>

#if defined(__SSE4_1__)
#include <immintrin.h>
#endif

#include "sim/camera/round_object_types.h"

namespace uavrecon::camera::internal {
namespace {  // internal linkage on purpose: see above

constexpr double kLanePi = 3.14159265358979323846;
constexpr double kLaneInf = __builtin_inf();

// 1 / (2k + 1), k = 0..12 (AngleAboutZ's series), folded at compile time.
constexpr double LaneOddReciprocal(int k) { return 1.0 / (2 * k + 1); }

#if defined(__SSE4_1__)
struct Sse41Lanes {
  using V = __m128d;
  static constexpr int kLanes = 2;
  static V Set(double x) { return _mm_set1_pd(x); }
  static V Zero() { return _mm_setzero_pd(); }
  static V Add(V a, V b) { return _mm_add_pd(a, b); }
  static V Sub(V a, V b) { return _mm_sub_pd(a, b); }
  static V Mul(V a, V b) { return _mm_mul_pd(a, b); }
  static V Div(V a, V b) { return _mm_div_pd(a, b); }
  static V Sqrt(V a) { return _mm_sqrt_pd(a); }
  static V And(V a, V b) { return _mm_and_pd(a, b); }
  static V AndNot(V mask, V b) { return _mm_andnot_pd(mask, b); }  // ~mask & b
  static V Or(V a, V b) { return _mm_or_pd(a, b); }
  static V Xor(V a, V b) { return _mm_xor_pd(a, b); }
  static V Select(V mask, V if_set, V if_clear) { return _mm_blendv_pd(if_clear, if_set, mask); }
  static V Lt(V a, V b) { return _mm_cmplt_pd(a, b); }
  static V Le(V a, V b) { return _mm_cmple_pd(a, b); }
  static V Gt(V a, V b) { return _mm_cmpgt_pd(a, b); }
  static V Ge(V a, V b) { return _mm_cmpge_pd(a, b); }
  static V NotEqual(V a, V b) { return _mm_cmpneq_pd(a, b); }  // also for NaN, as C++ !=
  static V NotGreater(V a, V b) { return _mm_cmpngt_pd(a, b); }  // !(a > b)
  static int Mask(V m) { return _mm_movemask_pd(m); }
  static V LoadFloats(const float* p) {
    return _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p))));
  }
  static void Store(double* p, V v) { _mm_storeu_pd(p, v); }
  // The lanes rounded to float (as static_cast<float> rounds each), stored at p[0..kLanes).
  static void StoreFloats(float* p, V v) { _mm_storel_pi(reinterpret_cast<__m64*>(p), _mm_cvtpd_ps(v)); }
};
#endif

#if defined(__AVX2__)
struct Avx2Lanes {
  using V = __m256d;
  static constexpr int kLanes = 4;
  static V Set(double x) { return _mm256_set1_pd(x); }
  static V Zero() { return _mm256_setzero_pd(); }
  static V Add(V a, V b) { return _mm256_add_pd(a, b); }
  static V Sub(V a, V b) { return _mm256_sub_pd(a, b); }
  static V Mul(V a, V b) { return _mm256_mul_pd(a, b); }
  static V Div(V a, V b) { return _mm256_div_pd(a, b); }
  static V Sqrt(V a) { return _mm256_sqrt_pd(a); }
  static V And(V a, V b) { return _mm256_and_pd(a, b); }
  static V AndNot(V mask, V b) { return _mm256_andnot_pd(mask, b); }
  static V Or(V a, V b) { return _mm256_or_pd(a, b); }
  static V Xor(V a, V b) { return _mm256_xor_pd(a, b); }
  static V Select(V mask, V if_set, V if_clear) { return _mm256_blendv_pd(if_clear, if_set, mask); }
  static V Lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static V Le(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
  static V Gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static V Ge(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
  static V NotEqual(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NEQ_UQ); }
  static V NotGreater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NGT_UQ); }
  static int Mask(V m) { return _mm256_movemask_pd(m); }
  static V LoadFloats(const float* p) { return _mm256_cvtps_pd(_mm_loadu_ps(p)); }
  static void Store(double* p, V v) { _mm256_storeu_pd(p, v); }
  static void StoreFloats(float* p, V v) { _mm_storeu_ps(p, _mm256_cvtpd_ps(v)); }
};
#endif

// AngleAboutZ lane by lane (both of its branches computed, the taken one selected).
template <class L>
typename L::V AngleAboutZLanes(typename L::V x, typename L::V y) {
  using V = typename L::V;
  const V sign = L::Set(-0.0), zero = L::Zero(), one = L::Set(1.0);
  const V ax = L::AndNot(sign, x), ay = L::AndNot(sign, y);
  const V hi = L::Select(L::Lt(ax, ay), ay, ax);  // std::max(ax, ay)
  const V lo = L::Select(L::Lt(ay, ax), ay, ax);  // std::min(ax, ay)
  V a = L::Div(lo, hi);
  const V reduced = L::Gt(a, L::Set(0.41421356237309503));
  a = L::Select(reduced, L::Div(L::Sub(a, one), L::Add(a, one)), a);
  V angle = L::And(reduced, L::Set(kLanePi / 4));
  auto term = [&](int k, V zz) { return L::Sub(L::Set(LaneOddReciprocal(k)), L::Mul(L::Set(LaneOddReciprocal(k + 1)), zz)); };
  const V z = L::Mul(a, a), z2 = L::Mul(z, z), z4 = L::Mul(z2, z2), z8 = L::Mul(z4, z4);
  const V p01 = term(0, z), p23 = term(2, z), p45 = term(4, z), p67 = term(6, z), p89 = term(8, z), p1011 = term(10, z);
  const V q0 = L::Add(p01, L::Mul(p23, z2)), q1 = L::Add(p45, L::Mul(p67, z2)), q2 = L::Add(p89, L::Mul(p1011, z2));
  const V series = L::Add(L::Add(q0, L::Mul(q1, z4)), L::Mul(L::Add(q2, L::Mul(L::Set(LaneOddReciprocal(12)), z4)), z8));
  angle = L::Add(angle, L::Mul(a, series));
  angle = L::Select(L::Gt(ay, ax), L::Sub(L::Set(kLanePi / 2), angle), angle);
  angle = L::Select(L::Lt(x, zero), L::Sub(L::Set(kLanePi), angle), angle);
  angle = L::Select(L::Lt(y, zero), L::Sub(L::Set(2 * kLanePi), angle), angle);
  angle = L::AndNot(L::Ge(angle, L::Set(2 * kLanePi)), angle);
  return L::AndNot(L::NotGreater(hi, zero), angle);  // !(hi > 0): 0
}

// The nearest hit of each lane's ray: IntersectRoundObject's candidates in its order, each
// taken where t >= 0 and t < best. `origin_below_top`: oz < the wall's height. `wall` and `hemisphere` mark the lanes whose nearest hit
// is on that part; the other lanes that hit are on the disk.
template <class L>
struct LaneHits {
  typename L::V best, wall, hemisphere;
};

template <class L>
LaneHits<L> IntersectLanes(const RoundObject& object, bool origin_below_top, typename L::V ox, typename L::V oy,
                           typename L::V oz, typename L::V dx, typename L::V dy, typename L::V dz) {
  using V = typename L::V;
  const double r = object.radius_m, h = object.wall_height_m;
  const V zero = L::Zero(), height = L::Set(h), sign = L::Set(-0.0), r_sq = L::Set(r * r);
  LaneHits<L> hits{L::Set(kLaneInf), zero, zero};
  auto consider = [&](V t, V allowed, V* part) {
    const V nearer = L::And(allowed, L::And(L::Ge(t, zero), L::Lt(t, hits.best)));
    hits.best = L::Select(nearer, t, hits.best);
    hits.wall = L::AndNot(nearer, hits.wall);
    hits.hemisphere = L::AndNot(nearer, hits.hemisphere);
    if (part != nullptr) *part = L::Or(*part, nearer);
  };
  // QuadraticRoots: both roots, and the lanes that have them.
  auto roots = [&](V a, V half_b, V c, V* t0, V* t1) {
    const V discriminant = L::Sub(L::Mul(half_b, half_b), L::Mul(a, c));
    const V root = L::Sqrt(discriminant);
    const V minus_b = L::Xor(half_b, sign);
    *t0 = L::Div(L::Sub(minus_b, root), a);
    *t1 = L::Div(L::Add(minus_b, root), a);
    return L::Ge(discriminant, zero);
  };
  const V a_xy = L::Add(L::Mul(dx, dx), L::Mul(dy, dy));
  const V o_dot_d = L::Add(L::Mul(ox, dx), L::Mul(oy, dy));
  const V o_xy_sq = L::Add(L::Mul(ox, ox), L::Mul(oy, oy));
  if (h > 0) {
    V t0, t1;
    const V wall_ok = L::And(roots(a_xy, o_dot_d, L::Sub(o_xy_sq, r_sq), &t0, &t1), L::Gt(a_xy, zero));
    auto consider_wall = [&](V t) {
      const V z = L::Add(oz, L::Mul(t, dz));
      consider(t, L::And(wall_ok, L::And(L::Ge(z, zero), L::Le(z, height))), &hits.wall);
    };
    consider_wall(t0);
    consider_wall(t1);
  }
  // A ray from below the top (oz < h) that does not rise in any lane (no dz > 0) reaches
  // z >= h at no t >= 0 (oz + t dz <= oz < h, also rounded), so neither the hemisphere nor the
  // disk could take a hit: both are skipped, which changes no lane's result.
  if (origin_below_top && L::Mask(L::Gt(dz, zero)) == 0) return hits;
  if (object.hemisphere_top) {
    const V cz = L::Sub(oz, height);
    V t0, t1;
    const V any = roots(L::Add(a_xy, L::Mul(dz, dz)), L::Add(o_dot_d, L::Mul(cz, dz)),
                        L::Sub(L::Add(o_xy_sq, L::Mul(cz, cz)), r_sq), &t0, &t1);
    auto consider_hemisphere = [&](V t) {
      consider(t, L::And(any, L::Ge(L::Add(oz, L::Mul(t, dz)), height)), &hits.hemisphere);
    };
    consider_hemisphere(t0);
    consider_hemisphere(t1);
  } else {
    const V t = L::Div(L::Sub(height, oz), dz);
    const V x = L::Add(ox, L::Mul(t, dx)), y = L::Add(oy, L::Mul(t, dy));
    consider(t, L::And(L::NotEqual(dz, zero), L::Le(L::Add(L::Mul(x, x), L::Mul(y, y)), r_sq)), nullptr);
  }
  return hits;
}

// The surface of one lane's hit at (x, y, z), as IntersectRoundObject writes it.
inline void WriteLaneSurface(const RoundObject& object, bool wall, bool hemisphere, double x, double y, double z,
                             double x_over_r, double y_over_r, double angle, const SurfaceColumns& out, int column) {
  const double r = object.radius_m, h = object.wall_height_m;
  if (wall || hemisphere) {
    out.normal_x[column] = static_cast<float>(x_over_r);
    out.normal_y[column] = static_cast<float>(y_over_r);
    out.u_m[column] = static_cast<float>(object.u_radius_m * angle);
  }
  if (wall) {
    out.normal_z[column] = 0.0f;
    out.v_m[column] = static_cast<float>(z);
  } else if (hemisphere) {
    const double sine = (z - h) / r;
    const double elevation = asin(sine < -1.0 ? -1.0 : (1.0 < sine ? 1.0 : sine));  // std::clamp
    out.normal_z[column] = static_cast<float>((z - h) / r);
    out.v_m[column] = static_cast<float>(h + r * elevation);
  } else {
    out.normal_x[column] = 0.0f, out.normal_y[column] = 0.0f, out.normal_z[column] = 1.0f;
    out.u_m[column] = static_cast<float>(x);
    out.v_m[column] = static_cast<float>(y);
  }
}

// The rays of [x0, x1) that fill whole groups of L::kLanes; returns the first x left over.
template <class L>
int IntersectRowLanes(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                      const float* dz, int x0, int x1, float* t, const SurfaceColumns& out) {
  using V = typename L::V;
  constexpr int kLanes = L::kLanes;
  const V ox = L::Set(origin[0]), oy = L::Set(origin[1]), oz = L::Set(origin[2]);
  const V radius = L::Set(object.radius_m);
  const bool origin_below_top = static_cast<double>(origin[2]) < object.wall_height_m;
  int x = x0;
  for (; x + kLanes <= x1; x += kLanes) {
    const V ddx = L::LoadFloats(dx + x), ddy = L::LoadFloats(dy + x), ddz = L::LoadFloats(dz + x);
    const LaneHits<L> hits = IntersectLanes<L>(object, origin_below_top, ox, oy, oz, ddx, ddy, ddz);
    L::StoreFloats(t + x, hits.best);
    const int hit_lanes = L::Mask(L::Lt(hits.best, L::Set(kLaneInf)));
    if (hit_lanes == 0) continue;
    const int wall = L::Mask(hits.wall), hemisphere = L::Mask(hits.hemisphere);
    // The hit point, and what the wall and hemisphere need of it, on every lane.
    const V hx = L::Add(ox, L::Mul(hits.best, ddx)), hy = L::Add(oy, L::Mul(hits.best, ddy));
    const V hz = L::Add(oz, L::Mul(hits.best, ddz));
    if (wall == (1 << kLanes) - 1) {
      // Every lane on the wall (the common case): WriteLaneSurface's wall branch in lanes,
      // each value rounded to float as it rounds it.
      L::StoreFloats(out.normal_x + x, L::Div(hx, radius));
      L::StoreFloats(out.normal_y + x, L::Div(hy, radius));
      L::StoreFloats(out.u_m + x, L::Mul(L::Set(object.u_radius_m), AngleAboutZLanes<L>(hx, hy)));
      L::StoreFloats(out.normal_z + x, L::Zero());
      L::StoreFloats(out.v_m + x, hz);
      continue;
    }
    double px[kLanes], py[kLanes], pz[kLanes], x_over_r[kLanes] = {}, y_over_r[kLanes] = {}, angle[kLanes] = {};
    L::Store(px, hx);
    L::Store(py, hy);
    L::Store(pz, hz);
    if ((wall | hemisphere) != 0) {
      L::Store(x_over_r, L::Div(hx, radius));
      L::Store(y_over_r, L::Div(hy, radius));
      L::Store(angle, AngleAboutZLanes<L>(hx, hy));
    }
    for (int lane = 0; lane < kLanes; ++lane) {
      if (((hit_lanes >> lane) & 1) == 0) continue;
      WriteLaneSurface(object, (wall >> lane) & 1, (hemisphere >> lane) & 1, px[lane], py[lane], pz[lane],
                       x_over_r[lane], y_over_r[lane], angle[lane], out, x + lane);
    }
  }
  return x;
}

}  // namespace
}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_ROUND_OBJECT_LANES_H_
