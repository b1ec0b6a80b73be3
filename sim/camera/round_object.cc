#include "sim/camera/round_object.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "sim/world/shapes.h"

namespace uavrecon::camera::internal {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

enum class Part { kNone, kWall, kDisk, kHemisphere };

// Roots of a t^2 + 2 half_b t + c = 0 (a > 0), ascending; false when there are none.
bool QuadraticRoots(double a, double half_b, double c, double* t0, double* t1) {
  const double discriminant = half_b * half_b - a * c;
  if (!(discriminant >= 0)) return false;
  const double root = std::sqrt(discriminant);
  *t0 = (-half_b - root) / a;
  *t1 = (-half_b + root) / a;
  return true;
}

// 1 / (2k + 1), k = 0..12, folded at compile time (IEEE division, as at run time).
constexpr std::array<double, 13> kOddReciprocals = [] {
  std::array<double, 13> reciprocals{};
  for (int k = 0; k < 13; ++k) reciprocals[k] = 1.0 / (2 * k + 1);
  return reciprocals;
}();

}  // namespace

double AngleAboutZ(double x, double y) {
  constexpr double kPi = std::numbers::pi;
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (!(hi > 0)) return 0;
  // atan of a = lo / hi in [0, 1]; above tan(pi / 8), atan(a) = pi / 4 + atan((a - 1) / (a + 1))
  // brings the argument into [-tan(pi / 8), tan(pi / 8)].
  double a = lo / hi, angle = 0;
  if (a > 0.41421356237309503) {
    a = (a - 1) / (a + 1);
    angle = kPi / 4;
  }
  // Taylor series to a^25, sum over k of (-1)^k a^(2k+1) / (2k+1): the first term left out
  // is below 0.4143^27 / 27 < 2e-12. Estrin's scheme in z = a^2 (pairs, then pairs of pairs)
  // keeps the chain of dependent multiply-adds at 5 instead of Horner's 13.
  const double z = a * a, z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const std::array<double, 13>& c = kOddReciprocals;
  const double p01 = c[0] - c[1] * z, p23 = c[2] - c[3] * z, p45 = c[4] - c[5] * z;
  const double p67 = c[6] - c[7] * z, p89 = c[8] - c[9] * z, p1011 = c[10] - c[11] * z;
  const double q0 = p01 + p23 * z2, q1 = p45 + p67 * z2, q2 = p89 + p1011 * z2;
  const double series = (q0 + q1 * z4) + (q2 + c[12] * z4) * z8;
  angle += a * series;
  if (ay > ax) angle = kPi / 2 - angle;
  if (x < 0) angle = kPi - angle;
  if (y < 0) angle = 2 * kPi - angle;
  return angle >= 2 * kPi ? 0.0 : angle;
}

std::optional<RoundObject> RoundObjectOf(const uavrecon::v1::SceneSpec& spec) {
  const auto& object = spec.object();
  const double tile_m = spec.texture().tile_size_m();
  RoundObject round;
  switch (object.shape()) {
    case uavrecon::v1::CYLINDER:
      round.radius_m = object.cylinder().radius_m();
      round.wall_height_m = object.cylinder().height_m();
      round.hemisphere_top = false;
      break;
    case uavrecon::v1::DOME:
      round.radius_m = object.dome().radius_m();
      round.wall_height_m = object.dome().wall_height_m();
      round.hemisphere_top = true;
      break;
    default:
      return std::nullopt;
  }
  round.u_radius_m = world::SeamlessRadius(round.radius_m, tile_m);
  return round;
}

RoundHit IntersectRoundObject(const RoundObject& object, const float origin[3], float dx_f,
                              float dy_f, float dz_f) {
  const double ox = origin[0], oy = origin[1], oz = origin[2];
  const double dx = dx_f, dy = dy_f, dz = dz_f;
  const double r = object.radius_m, h = object.wall_height_m;
  double best = kNone;
  Part part = Part::kNone;
  auto consider = [&](double t, Part candidate) {
    if (t >= 0 && t < best) {
      best = t;
      part = candidate;
    }
  };
  // The wall: |(o + t d)_xy| = r with 0 <= z <= h. Both roots: the inside could only show
  // through the open bottom, which rests on the ground, but testing it costs nothing.
  const double a_xy = dx * dx + dy * dy;
  double t0 = 0, t1 = 0;
  if (h > 0 && a_xy > 0 && QuadraticRoots(a_xy, ox * dx + oy * dy, ox * ox + oy * oy - r * r, &t0, &t1)) {
    for (const double t : {t0, t1}) {
      const double z = oz + t * dz;
      if (z >= 0 && z <= h) consider(t, Part::kWall);
    }
  }
  if (object.hemisphere_top) {
    const double cz = oz - h;
    if (QuadraticRoots(a_xy + dz * dz, ox * dx + oy * dy + cz * dz, ox * ox + oy * oy + cz * cz - r * r, &t0,
                       &t1)) {
      for (const double t : {t0, t1}) {
        if (oz + t * dz >= h) consider(t, Part::kHemisphere);
      }
    }
  } else if (dz != 0) {
    const double t = (h - oz) / dz;
    const double x = ox + t * dx, y = oy + t * dy;
    if (x * x + y * y <= r * r) consider(t, Part::kDisk);
  }

  RoundHit hit;
  if (part == Part::kNone) return hit;
  hit.t = static_cast<float>(best);
  const double x = ox + best * dx, y = oy + best * dy, z = oz + best * dz;
  ObjectSurface& s = hit.surface;
  switch (part) {
    case Part::kWall:
      s = {{static_cast<float>(x / r), static_cast<float>(y / r), 0.0f},
           static_cast<float>(object.u_radius_m * AngleAboutZ(x, y)),
           static_cast<float>(z)};
      break;
    case Part::kDisk:
      s = {{0.0f, 0.0f, 1.0f}, static_cast<float>(x), static_cast<float>(y)};
      break;
    case Part::kHemisphere: {
      const double elevation = std::asin(std::clamp((z - h) / r, -1.0, 1.0));
      s = {{static_cast<float>(x / r), static_cast<float>(y / r), static_cast<float>((z - h) / r)},
           static_cast<float>(object.u_radius_m * AngleAboutZ(x, y)),
           static_cast<float>(h + r * elevation)};
      break;
    }
    case Part::kNone:
      break;
  }
  return hit;
}

#if defined(__SSE4_1__)
namespace {

// AngleAboutZ on two lanes: the same operations in the same order, so the same bits (both
// branches are computed and the taken one selected).
__m128d AngleAboutZ2(__m128d x, __m128d y) {
  constexpr double kPi = std::numbers::pi;
  const __m128d sign = _mm_set1_pd(-0.0), zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
  const __m128d ax = _mm_andnot_pd(sign, x), ay = _mm_andnot_pd(sign, y);
  const __m128d hi = _mm_blendv_pd(ax, ay, _mm_cmplt_pd(ax, ay));  // std::max(ax, ay)
  const __m128d lo = _mm_blendv_pd(ax, ay, _mm_cmplt_pd(ay, ax));  // std::min(ax, ay)
  __m128d a = _mm_div_pd(lo, hi);
  const __m128d reduced = _mm_cmpgt_pd(a, _mm_set1_pd(0.41421356237309503));
  a = _mm_blendv_pd(a, _mm_div_pd(_mm_sub_pd(a, one), _mm_add_pd(a, one)), reduced);
  __m128d angle = _mm_and_pd(reduced, _mm_set1_pd(kPi / 4));
  const std::array<double, 13>& c = kOddReciprocals;
  auto term = [](double c0, double c1, __m128d z) { return _mm_sub_pd(_mm_set1_pd(c0), _mm_mul_pd(_mm_set1_pd(c1), z)); };
  const __m128d z = _mm_mul_pd(a, a), z2 = _mm_mul_pd(z, z), z4 = _mm_mul_pd(z2, z2), z8 = _mm_mul_pd(z4, z4);
  const __m128d p01 = term(c[0], c[1], z), p23 = term(c[2], c[3], z), p45 = term(c[4], c[5], z);
  const __m128d p67 = term(c[6], c[7], z), p89 = term(c[8], c[9], z), p1011 = term(c[10], c[11], z);
  const __m128d q0 = _mm_add_pd(p01, _mm_mul_pd(p23, z2)), q1 = _mm_add_pd(p45, _mm_mul_pd(p67, z2));
  const __m128d q2 = _mm_add_pd(p89, _mm_mul_pd(p1011, z2));
  const __m128d series = _mm_add_pd(_mm_add_pd(q0, _mm_mul_pd(q1, z4)),
                                    _mm_mul_pd(_mm_add_pd(q2, _mm_mul_pd(_mm_set1_pd(c[12]), z4)), z8));
  angle = _mm_add_pd(angle, _mm_mul_pd(a, series));
  angle = _mm_blendv_pd(angle, _mm_sub_pd(_mm_set1_pd(kPi / 2), angle), _mm_cmpgt_pd(ay, ax));
  angle = _mm_blendv_pd(angle, _mm_sub_pd(_mm_set1_pd(kPi), angle), _mm_cmplt_pd(x, zero));
  angle = _mm_blendv_pd(angle, _mm_sub_pd(_mm_set1_pd(2 * kPi), angle), _mm_cmplt_pd(y, zero));
  angle = _mm_andnot_pd(_mm_cmpge_pd(angle, _mm_set1_pd(2 * kPi)), angle);
  return _mm_andnot_pd(_mm_cmpngt_pd(hi, zero), angle);  // !(hi > 0): 0
}

// Where two rays meet the object: IntersectRoundObject's candidates in its order, each
// taken where it is nearer (t >= 0 and t < best). `wall` and `hemisphere` mark the lanes
// whose nearest hit is on that part; the others that hit are on the disk.
struct TwoHits {
  __m128d best, wall, hemisphere;
};

TwoHits IntersectTwo(const RoundObject& object, __m128d ox, __m128d oy, __m128d oz, __m128d dx, __m128d dy,
                     __m128d dz) {
  const double r = object.radius_m, h = object.wall_height_m;
  const __m128d zero = _mm_setzero_pd(), height = _mm_set1_pd(h), sign = _mm_set1_pd(-0.0);
  TwoHits hits{_mm_set1_pd(kNone), zero, zero};
  __m128d hemisphere = zero;
  auto consider = [&](__m128d t, __m128d allowed, __m128d* part) {
    const __m128d nearer = _mm_and_pd(allowed, _mm_and_pd(_mm_cmpge_pd(t, zero), _mm_cmplt_pd(t, hits.best)));
    hits.best = _mm_blendv_pd(hits.best, t, nearer);
    hits.wall = _mm_andnot_pd(nearer, hits.wall);
    hemisphere = _mm_andnot_pd(nearer, hemisphere);
    if (part != nullptr) *part = _mm_or_pd(*part, nearer);
  };
  // QuadraticRoots: both roots and whether there are any.
  auto roots = [&](__m128d a, __m128d half_b, __m128d c, __m128d* t0, __m128d* t1) {
    const __m128d discriminant = _mm_sub_pd(_mm_mul_pd(half_b, half_b), _mm_mul_pd(a, c));
    const __m128d root = _mm_sqrt_pd(discriminant);
    const __m128d minus_b = _mm_xor_pd(half_b, sign);
    *t0 = _mm_div_pd(_mm_sub_pd(minus_b, root), a);
    *t1 = _mm_div_pd(_mm_add_pd(minus_b, root), a);
    return _mm_cmpge_pd(discriminant, zero);
  };
  const __m128d a_xy = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
  const __m128d o_dot_d = _mm_add_pd(_mm_mul_pd(ox, dx), _mm_mul_pd(oy, dy));
  const __m128d o_xy_sq = _mm_add_pd(_mm_mul_pd(ox, ox), _mm_mul_pd(oy, oy));
  if (h > 0) {
    __m128d t0, t1;
    const __m128d any = roots(a_xy, o_dot_d, _mm_sub_pd(o_xy_sq, _mm_set1_pd(r * r)), &t0, &t1);
    const __m128d wall_ok = _mm_and_pd(any, _mm_cmpgt_pd(a_xy, zero));
    for (const __m128d t : {t0, t1}) {
      const __m128d z = _mm_add_pd(oz, _mm_mul_pd(t, dz));
      consider(t, _mm_and_pd(wall_ok, _mm_and_pd(_mm_cmpge_pd(z, zero), _mm_cmple_pd(z, height))), &hits.wall);
    }
  }
  if (object.hemisphere_top) {
    const __m128d cz = _mm_sub_pd(oz, height);
    __m128d t0, t1;
    const __m128d any = roots(_mm_add_pd(a_xy, _mm_mul_pd(dz, dz)), _mm_add_pd(o_dot_d, _mm_mul_pd(cz, dz)),
                              _mm_sub_pd(_mm_add_pd(o_xy_sq, _mm_mul_pd(cz, cz)), _mm_set1_pd(r * r)), &t0, &t1);
    for (const __m128d t : {t0, t1}) {
      consider(t, _mm_and_pd(any, _mm_cmpge_pd(_mm_add_pd(oz, _mm_mul_pd(t, dz)), height)), &hemisphere);
    }
  } else {
    const __m128d t = _mm_div_pd(_mm_sub_pd(height, oz), dz);
    const __m128d x = _mm_add_pd(ox, _mm_mul_pd(t, dx)), y = _mm_add_pd(oy, _mm_mul_pd(t, dy));
    const __m128d inside = _mm_cmple_pd(_mm_add_pd(_mm_mul_pd(x, x), _mm_mul_pd(y, y)), _mm_set1_pd(r * r));
    consider(t, _mm_and_pd(_mm_cmpneq_pd(dz, zero), inside), nullptr);
  }
  hits.hemisphere = hemisphere;
  return hits;
}

}  // namespace
#endif

void IntersectRoundObjectRow(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                             const float* dz, int x0, int x1, float* t, RowSurfaces* surface) {
  int x = x0;
#if defined(__SSE4_1__)
  const __m128d ox = _mm_set1_pd(origin[0]), oy = _mm_set1_pd(origin[1]), oz = _mm_set1_pd(origin[2]);
  const double r = object.radius_m, h = object.wall_height_m;
  auto load2 = [](const float* p) { return _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(p)))); };
  for (; x + 2 <= x1; x += 2) {
    const __m128d ddx = load2(dx + x), ddy = load2(dy + x), ddz = load2(dz + x);
    const TwoHits hits = IntersectTwo(object, ox, oy, oz, ddx, ddy, ddz);
    const int hit_lanes = _mm_movemask_pd(_mm_cmplt_pd(hits.best, _mm_set1_pd(kNone)));
    alignas(16) double best[2];
    _mm_store_pd(best, hits.best);
    t[x] = static_cast<float>(best[0]);
    t[x + 1] = static_cast<float>(best[1]);
    if (hit_lanes == 0) continue;
    const int wall_lanes = _mm_movemask_pd(hits.wall), hemisphere_lanes = _mm_movemask_pd(hits.hemisphere);
    // The hit point, and what the wall and hemisphere need of it, on both lanes.
    alignas(16) double px[2], py[2], pz[2], x_over_r[2], y_over_r[2], angle[2];
    const __m128d hx = _mm_add_pd(ox, _mm_mul_pd(hits.best, ddx)), hy = _mm_add_pd(oy, _mm_mul_pd(hits.best, ddy));
    _mm_store_pd(px, hx);
    _mm_store_pd(py, hy);
    _mm_store_pd(pz, _mm_add_pd(oz, _mm_mul_pd(hits.best, ddz)));
    if ((wall_lanes | hemisphere_lanes) != 0) {
      const __m128d radius = _mm_set1_pd(r);
      _mm_store_pd(x_over_r, _mm_div_pd(hx, radius));
      _mm_store_pd(y_over_r, _mm_div_pd(hy, radius));
      _mm_store_pd(angle, AngleAboutZ2(hx, hy));
    }
    for (int lane = 0; lane < 2; ++lane) {
      if (((hit_lanes >> lane) & 1) == 0) continue;
      const int column = x + lane;
      if ((wall_lanes >> lane) & 1) {
        surface->Set(column, {{static_cast<float>(x_over_r[lane]), static_cast<float>(y_over_r[lane]), 0.0f},
                              static_cast<float>(object.u_radius_m * angle[lane]),
                              static_cast<float>(pz[lane])});
      } else if ((hemisphere_lanes >> lane) & 1) {
        const double elevation = std::asin(std::clamp((pz[lane] - h) / r, -1.0, 1.0));
        surface->Set(column, {{static_cast<float>(x_over_r[lane]), static_cast<float>(y_over_r[lane]),
                               static_cast<float>((pz[lane] - h) / r)},
                              static_cast<float>(object.u_radius_m * angle[lane]),
                              static_cast<float>(h + r * elevation)});
      } else {
        surface->Set(column, {{0.0f, 0.0f, 1.0f}, static_cast<float>(px[lane]), static_cast<float>(py[lane])});
      }
    }
  }
#endif
  for (; x < x1; ++x) {
    const RoundHit hit = IntersectRoundObject(object, origin, dx[x], dy[x], dz[x]);
    t[x] = hit.t;
    if (hit.t < kInf) surface->Set(x, hit.surface);
  }
}

}  // namespace uavrecon::camera::internal
