#include "sim/camera/round_object.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "base/cpu_features.h"
#include "sim/camera/round_object_lanes.h"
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

int IntersectRoundObjectRowSse41(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                                 const float* dz, int x0, int x1, float* t, const SurfaceColumns& surface) {
#if defined(__SSE4_1__)
  return IntersectRowLanes<Sse41Lanes>(object, origin, dx, dy, dz, x0, x1, t, surface);
#else
  (void)object, (void)origin, (void)dx, (void)dy, (void)dz, (void)x1, (void)t, (void)surface;
  return x0;
#endif
}

void IntersectRoundObjectRow(const RoundObject& object, const float origin[3], const float* dx, const float* dy,
                             const float* dz, int x0, int x1, float* t, RowSurfaces* surface) {
  const SurfaceColumns columns = surface->Columns();
  int x = base::CpuHasAvx2() ? IntersectRoundObjectRowAvx2(object, origin, dx, dy, dz, x0, x1, t, columns)
                       : IntersectRoundObjectRowSse41(object, origin, dx, dy, dz, x0, x1, t, columns);
  for (; x < x1; ++x) {
    const RoundHit hit = IntersectRoundObject(object, origin, dx[x], dy[x], dz[x]);
    t[x] = hit.t;
    if (hit.t < kInf) surface->Set(x, hit.surface);
  }
}

}  // namespace uavrecon::camera::internal
