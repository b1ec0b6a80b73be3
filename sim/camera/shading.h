// Per-sample shading of the ray caster (internal to sim/camera): what one ray sees once the
// object hit (if any) is known. Shared by the primary rays and the anti-aliasing samples, so
// both shade identically.
//
// Everything here is branch-light scalar code on plain floats, meant to be inlined into the
// renderer's row loops: no virtual calls, no allocation, no Eigen temporaries. Ray directions
// are in the world frame, unnormalised, with optical z = 1, so a hit distance t is the z-depth.
// Lambertian shading with one directional light plus ambient; textures are sampled trilinearly
// at a level of detail from the ray's footprint on the surface.
#ifndef UAVRECON_SIM_CAMERA_SHADING_H_
#define UAVRECON_SIM_CAMERA_SHADING_H_

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "base/cpu_features.h"
#include "sim/camera/round_object_types.h"
#include "sim/camera/shading_kernels.h"
#include "sim/world/mesh.h"
#include "sim/world/texture.h"

namespace uavrecon::camera::internal {

inline constexpr float kInf = std::numeric_limits<float>::infinity();

// log2(x) for finite x > 0 within 2e-4 (exponent bits plus a degree-4 fit of log2 on [1, 2)).
// Zero and denormals give about -127, +inf about 128: callers clamp the result. Deterministic.
inline float FastLog2(float x) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  const float exponent = static_cast<float>(static_cast<int>(bits >> 23) - 127);
  const float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f800000u) - 1.0f;
  return exponent +
         m * (1.4385468f + m * (-0.67808149f + m * (0.32363037f + m * -0.084285093f)));
}

// One triangle's shading data in one cache line: the normal and surface coordinates at vertex
// 0 and their differences to vertices 1 and 2, so Embree's barycentrics (u weights vertex 1,
// v vertex 2) interpolate with two multiply-adds per component.
struct alignas(64) TriangleShading {
  float n0[3], dn1[3], dn2[3];
  float uv0[2], duv1[2], duv2[2];
};

std::vector<TriangleShading> BuildTriangleShading(const world::TriangleMesh& mesh);

struct ShadeParams {
  const TriangleShading* triangles = nullptr;
  const world::Texture* object_texture = nullptr;
  const world::Texture* ground_texture = nullptr;  // null: no ground
  float ambient = 0;
  float light[3] = {0, 0, 1};    // unit, towards the light
  float ground_light = 1;        // ambient + (1 - ambient) * max(0, light z)
  float ground_half_m = 0;       // textured patch |x|, |y| <= this; plain mean albedo beyond
  float ground_plain_albedo = 0;
  float sky = 0;
  // lod = 0.5 * log2(t^2 / cos) + lod_offset: log2 of the texels a pixel at depth t covers,
  // stretched by the incidence (the geometric mean of the footprint's two axes).
  float object_lod_offset = 0;  // log2(1 / fx) + log2(object texels per metre)
  float ground_lod_offset = 0;
};

// Distance along the ray to the ground plane z = 0; +inf when there is no ground, the camera
// is below it or the ray does not descend.
inline float GroundDistance(const ShadeParams& p, float origin_z, float dir_z) {
  return p.ground_texture != nullptr && dir_z < 0 && origin_z > 0 ? -origin_z / dir_z : kInf;
}

// Cosine of incidence clamped away from grazing (as in the footprint stretch) -> lod term.
inline float FootprintLog2(float t, float cos_incidence) {
  return 0.5f * FastLog2(t * t / std::max(cos_incidence, 0.05f));
}

// What a textured hit needs: the texture lookup (surface coordinates in metres, level of
// detail) and the light factor the albedo is multiplied by.
struct TexturedHit {
  float u_m, v_m, lod, light;
};

// What an object hit contributes to shading: the normal (not necessarily unit) and the
// surface coordinates in metres. From a triangle's interpolation (TriangleSurface) or from an
// analytic shape (round_object.h).
struct ObjectSurface {
  float normal[3];
  float u_m, v_m;
};

// The surface of triangle `prim` at Embree's barycentrics (u, v).
inline ObjectSurface TriangleSurface(const ShadeParams& p, uint32_t prim, float u, float v) {
  const TriangleShading& r = p.triangles[prim];
  return {{r.n0[0] + u * r.dn1[0] + v * r.dn2[0], r.n0[1] + u * r.dn1[1] + v * r.dn2[1],
           r.n0[2] + u * r.dn1[2] + v * r.dn2[2]},
          r.uv0[0] + u * r.duv1[0] + v * r.duv2[0],
          r.uv0[1] + u * r.duv1[1] + v * r.duv2[1]};
}

// An object hit at distance t with `surface`; `inverse_norm` = 1 / |direction|.
inline TexturedHit PrepareSurface(const ShadeParams& p, float dx, float dy, float dz,
                                  float inverse_norm, float t, const ObjectSurface& surface) {
  const float nx = surface.normal[0], ny = surface.normal[1], nz = surface.normal[2];
  const float inverse_n = 1.0f / std::sqrt(nx * nx + ny * ny + nz * nz);
  const float cos_incidence = std::abs(nx * dx + ny * dy + nz * dz) * (inverse_n * inverse_norm);
  const float diffuse =
      std::max(0.0f, (nx * p.light[0] + ny * p.light[1] + nz * p.light[2]) * inverse_n);
  return {surface.u_m, surface.v_m, FootprintLog2(t, cos_incidence) + p.object_lod_offset,
          p.ambient + (1.0f - p.ambient) * diffuse};
}

// An object hit at distance t on triangle `prim` with barycentrics (u, v).
inline TexturedHit PrepareObject(const ShadeParams& p, float dx, float dy, float dz,
                                 float inverse_norm, float t, uint32_t prim, float u, float v) {
  return PrepareSurface(p, dx, dy, dz, inverse_norm, t, TriangleSurface(p, prim, u, v));
}

// A ground hit at distance t (finite) from origin o. False (and *plain set to the radiance)
// beyond the textured patch.
inline bool PrepareGround(const ShadeParams& p, float ox, float oy, float dx, float dy, float dz,
                          float inverse_norm, float t, TexturedHit* hit, float* plain) {
  const float x = ox + t * dx, y = oy + t * dy;
  if (!(std::abs(x) <= p.ground_half_m && std::abs(y) <= p.ground_half_m)) {
    *plain = p.ground_plain_albedo * p.ground_light;
    return false;
  }
  *hit = {x, y, FootprintLog2(t, -dz * inverse_norm) + p.ground_lod_offset, p.ground_light};
  return true;
}

enum class SampleClass : uint8_t { kSky = 0, kGround = 1, kObject = 2 };  // = SurfaceClass

// Radiance seen along one ray from `o` with direction d, given the object hit (object_t =
// +inf for none; `surface` is read only when object_t is finite). Sets the class and the
// z-depth (+inf for sky).
inline float ShadeSample(const ShadeParams& p, const float o[3], float dx, float dy, float dz,
                         float object_t, const ObjectSurface& surface, SampleClass* sample_class,
                         float* depth) {
  const float ground_t = GroundDistance(p, o[2], dz);
  if (object_t < ground_t) {
    *sample_class = SampleClass::kObject;
    *depth = object_t;
    const float inverse_norm = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    const TexturedHit hit = PrepareSurface(p, dx, dy, dz, inverse_norm, object_t, surface);
    return p.object_texture->SampleAtLod(hit.u_m, hit.v_m, hit.lod) * hit.light;
  }
  if (ground_t < kInf) {
    *sample_class = SampleClass::kGround;
    *depth = ground_t;
    const float inverse_norm = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    TexturedHit hit;
    float plain;
    if (!PrepareGround(p, o[0], o[1], dx, dy, dz, inverse_norm, ground_t, &hit, &plain)) return plain;
    return p.ground_texture->SampleAtLod(hit.u_m, hit.v_m, hit.lod) * hit.light;
  }
  *sample_class = SampleClass::kSky;
  *depth = kInf;
  return p.sky;
}

// 8-bit grey level of a radiance in [0, 1] (rounded, clipped).
inline uint8_t ToGrey(float shade_01) {
  const float level = std::clamp(255.0f * shade_01, 0.0f, 255.0f);
  return static_cast<uint8_t>(static_cast<int>(level + 0.5f));
}

#if defined(__SSE4_1__)
// ToGrey of four radiances, as int32 lanes: the same multiply, clamp, add and truncation.
inline __m128i ToGrey4(__m128 shade_01) {
  const __m128 full = _mm_set1_ps(255.0f);
  const __m128 level = _mm_min_ps(_mm_max_ps(_mm_mul_ps(full, shade_01), _mm_setzero_ps()), full);
  return _mm_cvttps_epi32(_mm_add_ps(level, _mm_set1_ps(0.5f)));
}
#endif

// Conservative object bounds for culling rays before Embree: its box and the z-axis cylinder
// around it (both enlarged by more than float rounding). A ray that passes may still miss.
struct ObjectBound {
  float lo[3], hi[3];
  float radius_sq;  // of the cylinder about the world z axis
};

// Branch-free, so a loop over a packet's lanes vectorises.
inline bool MayHitObject(const ObjectBound& b, const float o[3], float dx, float dy, float dz) {
  const float d[3] = {dx, dy, dz};
  float t0 = 0, t1 = kInf;
  for (int axis = 0; axis < 3; ++axis) {
    // A zero component becomes tiny: the slab then spans +-huge or lies beyond reach.
    const float safe = std::abs(d[axis]) < 1e-20f ? std::copysign(1e-20f, d[axis]) : d[axis];
    const float inverse = 1.0f / safe;
    const float near = (b.lo[axis] - o[axis]) * inverse, far = (b.hi[axis] - o[axis]) * inverse;
    t0 = std::max(t0, std::min(near, far));
    t1 = std::min(t1, std::max(near, far));
  }
  // In 2D, |o + t d|^2 <= r^2 for t in a * [-h - root, -h + root] with a = |d|^2, h = o.d
  // and root^2 = r^2 a - (o x d)^2 (no cancellation for distant cameras); all scaled by a.
  const float a = dx * dx + dy * dy;
  const float half_b = o[0] * dx + o[1] * dy;
  const float cross = o[0] * dy - o[1] * dx;
  const float slack = b.radius_sq * a - cross * cross;
  const float root = std::sqrt(std::max(slack, 0.0f));
  return t0 <= t1 && slack >= 0 && -half_b - root <= t1 * a && -half_b + root >= t0 * a;
}

// One image row's rays and their ground hits, structure of arrays (index = column).
struct RowRays {
  std::vector<float> dx, dy, dz, inverse_norm;  // direction, 1 / |direction|
  std::vector<float> ground_t, ground_x, ground_y, ground_lod;  // GroundDistance, hit, LOD

  explicit RowRays(int width)
      : dx(width + 3), dy(width + 3), dz(width + 3), inverse_norm(width + 3), ground_t(width + 3),
        ground_x(width + 3), ground_y(width + 3), ground_lod(width + 3) {}
};

#if defined(__SSE4_1__)
inline __m128 FastLog2x4(__m128 x) {  // FastLog2 lane by lane, same arithmetic
  const __m128i bits = _mm_castps_si128(x);
  const __m128 exponent =
      _mm_cvtepi32_ps(_mm_sub_epi32(_mm_srli_epi32(bits, 23), _mm_set1_epi32(127)));
  const __m128 m = _mm_sub_ps(
      _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)),
                                    _mm_set1_epi32(0x3f800000))),
      _mm_set1_ps(1.0f));
  __m128 poly = _mm_add_ps(_mm_set1_ps(0.32363037f), _mm_mul_ps(m, _mm_set1_ps(-0.084285093f)));
  poly = _mm_add_ps(_mm_set1_ps(-0.67808149f), _mm_mul_ps(m, poly));
  poly = _mm_add_ps(_mm_set1_ps(1.4385468f), _mm_mul_ps(m, poly));
  return _mm_add_ps(exponent, _mm_mul_ps(m, poly));
}
#endif

// The ground hit of ray x of `rays` from its direction (dx, dy, dz)[x] and origin o, as
// GroundDistance and PrepareGround compute it: inverse_norm, ground_t, ground_x, ground_y and
// ground_lod at x. `ground_below`: p has a ground and o is above it.
inline void GroundOfRay(const ShadeParams& p, const float o[3], bool ground_below, int x, RowRays* rays) {
  const float dx = rays->dx[x], dy = rays->dy[x], dz = rays->dz[x];
  const float inverse_norm = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
  const float t = ground_below && dz < 0 ? -o[2] / dz : kInf;
  rays->inverse_norm[x] = inverse_norm;
  rays->ground_t[x] = t;
  rays->ground_x[x] = o[0] + t * dx;
  rays->ground_y[x] = o[1] + t * dy;
  rays->ground_lod[x] = FootprintLog2(t, -dz * inverse_norm) + p.ground_lod_offset;
}

// Column x of TraceRowToGround, one ray (a_x = a[x]): its scalar form.
inline void TraceColumnToGround(const ShadeParams& p, const float o[3], const float base[3], const float column0[3],
                                float a_x, int x, RowRays* row) {
  row->dx[x] = base[0] + column0[0] * a_x;
  row->dy[x] = base[1] + column0[1] * a_x;
  row->dz[x] = base[2] + column0[2] * a_x;
  GroundOfRay(p, o, p.ground_texture != nullptr && o[2] > 0, x, row);
}

#if defined(__SSE4_1__)
// GroundOfRay for rays [x, x + 4) with directions dx, dy, dz: the same arithmetic, four lanes.
inline void GroundOfFourRays(const ShadeParams& p, const float o[3], bool ground_below, __m128 dx, __m128 dy,
                             __m128 dz, int x, RowRays* rays) {
  const __m128 inf = _mm_set1_ps(kInf);
  const __m128 norm_sq = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
  const __m128 inverse_norm = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(norm_sq));
  __m128 t = inf;
  if (ground_below) {
    t = _mm_blendv_ps(inf, _mm_div_ps(_mm_set1_ps(-o[2]), dz), _mm_cmplt_ps(dz, _mm_setzero_ps()));
  }
  const __m128 cos_incidence =
      _mm_max_ps(_mm_mul_ps(_mm_xor_ps(dz, _mm_set1_ps(-0.0f)), inverse_norm), _mm_set1_ps(0.05f));
  const __m128 lod = _mm_add_ps(
      _mm_mul_ps(_mm_set1_ps(0.5f), FastLog2x4(_mm_div_ps(_mm_mul_ps(t, t), cos_incidence))),
      _mm_set1_ps(p.ground_lod_offset));
  _mm_storeu_ps(&rays->inverse_norm[x], inverse_norm);
  _mm_storeu_ps(&rays->ground_t[x], t);
  _mm_storeu_ps(&rays->ground_x[x], _mm_add_ps(_mm_set1_ps(o[0]), _mm_mul_ps(t, dx)));
  _mm_storeu_ps(&rays->ground_y[x], _mm_add_ps(_mm_set1_ps(o[1]), _mm_mul_ps(t, dy)));
  _mm_storeu_ps(&rays->ground_lod[x], lod);
}
#endif

// Fills `row` for columns [0, width): direction base + column0 * a[x] from origin o, and the
// ground hit as GroundDistance / PrepareGround compute it (the hit and LOD are meaningless
// where ground_t is +inf). `a` needs room for three entries past width. Eight columns at a
// time with AVX2 where the CPU has it (shading_avx2.cc), then four with SSE4.1: the same
// arithmetic, so the same bits.
inline void TraceRowToGround(const ShadeParams& p, const float o[3], const float base[3],
                             const float column0[3], const float* a, int width, RowRays* row) {
  const bool ground_below = p.ground_texture != nullptr && o[2] > 0;
  int x = 0;
  if (base::CpuHasAvx2()) {
    x = TraceRowToGroundAvx2(ground_below, p.ground_lod_offset, o, base, column0, a, width,
                             {row->dx.data(), row->dy.data(), row->dz.data(), row->inverse_norm.data(),
                              row->ground_t.data(), row->ground_x.data(), row->ground_y.data(),
                              row->ground_lod.data()});
  }
#if defined(__SSE4_1__)
  for (; x < width; x += 4) {
    const __m128 ax = _mm_loadu_ps(a + x);
    const __m128 dx = _mm_add_ps(_mm_set1_ps(base[0]), _mm_mul_ps(_mm_set1_ps(column0[0]), ax));
    const __m128 dy = _mm_add_ps(_mm_set1_ps(base[1]), _mm_mul_ps(_mm_set1_ps(column0[1]), ax));
    const __m128 dz = _mm_add_ps(_mm_set1_ps(base[2]), _mm_mul_ps(_mm_set1_ps(column0[2]), ax));
    _mm_storeu_ps(&row->dx[x], dx);
    _mm_storeu_ps(&row->dy[x], dy);
    _mm_storeu_ps(&row->dz[x], dz);
    GroundOfFourRays(p, o, ground_below, dx, dy, dz, x, row);
  }
#endif
  for (; x < width; ++x) TraceColumnToGround(p, o, base, column0, a[x], x, row);
}

// The ground hits of rays [0, n) of `rays` from their directions dx, dy, dz (set by the
// caller; rays that lie on no row, such as the anti-aliasing sub-samples): GroundOfRay for
// each, four at a time where the build has SSE4.1, so the same bits.
inline void TraceRaysToGround(const ShadeParams& p, const float o[3], int n, RowRays* rays) {
  const bool ground_below = p.ground_texture != nullptr && o[2] > 0;
  int x = 0;
#if defined(__SSE4_1__)
  for (; x + 4 <= n; x += 4) {
    GroundOfFourRays(p, o, ground_below, _mm_loadu_ps(&rays->dx[x]), _mm_loadu_ps(&rays->dy[x]),
                     _mm_loadu_ps(&rays->dz[x]), x, rays);
  }
#endif
  for (; x < n; ++x) GroundOfRay(p, o, ground_below, x, rays);
}

// A row's object surfaces, structure of arrays (index = column), and what PrepareSurfaceRow
// makes of them; meaningful only where the row's object t is finite.
struct RowSurfaces {
  std::vector<float> normal_x, normal_y, normal_z, u_m, v_m;  // ObjectSurface
  std::vector<float> lod, light;                              // TexturedHit

  explicit RowSurfaces(int width)
      : normal_x(width), normal_y(width), normal_z(width), u_m(width), v_m(width), lod(width), light(width) {}
  ObjectSurface Surface(int x) const { return {{normal_x[x], normal_y[x], normal_z[x]}, u_m[x], v_m[x]}; }
  SurfaceColumns Columns() { return {normal_x.data(), normal_y.data(), normal_z.data(), u_m.data(), v_m.data()}; }
  void Set(int x, const ObjectSurface& s) {
    normal_x[x] = s.normal[0], normal_y[x] = s.normal[1], normal_z[x] = s.normal[2];
    u_m[x] = s.u_m, v_m[x] = s.v_m;
  }
};

// PrepareSurface's lod and light for columns [x0, x1) of `row` at object distances t[x]: the
// same arithmetic, four columns at a time where the build has SSE4.1, so the same bits. Columns
// where t[x] is +inf get values that mean nothing.
inline void PrepareSurfaceRow(const ShadeParams& p, const RowRays& row, const float* t, int x0, int x1,
                              RowSurfaces* s) {
  int x = x0;
  if (base::CpuHasAvx2()) {
    const SurfaceLight light{{p.light[0], p.light[1], p.light[2]}, p.ambient, p.object_lod_offset};
    x = PrepareSurfaceRowAvx2(light, row.dx.data(), row.dy.data(), row.dz.data(), row.inverse_norm.data(), t,
                              s->normal_x.data(), s->normal_y.data(), s->normal_z.data(), x0, x1, s->lod.data(),
                              s->light.data());
  }
#if defined(__SSE4_1__)
  const __m128 sign = _mm_set1_ps(-0.0f), one = _mm_set1_ps(1.0f), zero = _mm_setzero_ps();
  const __m128 light0 = _mm_set1_ps(p.light[0]), light1 = _mm_set1_ps(p.light[1]), light2 = _mm_set1_ps(p.light[2]);
  const __m128 ambient = _mm_set1_ps(p.ambient), lit = _mm_set1_ps(1.0f - p.ambient);
  for (; x + 4 <= x1; x += 4) {
    const __m128 nx = _mm_loadu_ps(&s->normal_x[x]), ny = _mm_loadu_ps(&s->normal_y[x]);
    const __m128 nz = _mm_loadu_ps(&s->normal_z[x]);
    const __m128 inverse_n = _mm_div_ps(
        one, _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, nx), _mm_mul_ps(ny, ny)), _mm_mul_ps(nz, nz))));
    const __m128 n_dot_d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, _mm_loadu_ps(&row.dx[x])),
                                                 _mm_mul_ps(ny, _mm_loadu_ps(&row.dy[x]))),
                                      _mm_mul_ps(nz, _mm_loadu_ps(&row.dz[x])));
    const __m128 cos_incidence =
        _mm_mul_ps(_mm_andnot_ps(sign, n_dot_d), _mm_mul_ps(inverse_n, _mm_loadu_ps(&row.inverse_norm[x])));
    const __m128 n_dot_l =
        _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, light0), _mm_mul_ps(ny, light1)), _mm_mul_ps(nz, light2));
    const __m128 diffuse = _mm_max_ps(_mm_mul_ps(n_dot_l, inverse_n), zero);  // std::max(0, .)
    const __m128 tx = _mm_loadu_ps(t + x);
    const __m128 footprint = _mm_div_ps(_mm_mul_ps(tx, tx), _mm_max_ps(_mm_set1_ps(0.05f), cos_incidence));
    const __m128 lod = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(0.5f), FastLog2x4(footprint)), _mm_set1_ps(p.object_lod_offset));
    _mm_storeu_ps(&s->lod[x], lod);
    _mm_storeu_ps(&s->light[x], _mm_add_ps(ambient, _mm_mul_ps(lit, diffuse)));
  }
#endif
  for (; x < x1; ++x) {
    const TexturedHit hit = PrepareSurface(p, row.dx[x], row.dy[x], row.dz[x], row.inverse_norm[x], t[x], s->Surface(x));
    s->lod[x] = hit.lod;
    s->light[x] = hit.light;
  }
}

// For lanes i < n of a packet with valid[i] != 0, valid[i] = -1 when MayHitObject, else 0;
// the other lanes become 0. `n` is a multiple of 4 or the lanes past it are ignored (0).
inline void CullRays(const ObjectBound& b, const float o[3], const float* dx, const float* dy,
                     const float* dz, int n, int* valid) {
#if defined(__SSE4_1__)
  // MayHitObject's arithmetic, four lanes at a time.
  const __m128 sign = _mm_set1_ps(-0.0f), tiny = _mm_set1_ps(1e-20f), zero = _mm_setzero_ps();
  const __m128 ox = _mm_set1_ps(o[0]), oy = _mm_set1_ps(o[1]);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const __m128 d[3] = {_mm_loadu_ps(dx + i), _mm_loadu_ps(dy + i), _mm_loadu_ps(dz + i)};
    __m128 t0 = zero, t1 = _mm_set1_ps(kInf);
    for (int axis = 0; axis < 3; ++axis) {
      const __m128 small = _mm_cmplt_ps(_mm_andnot_ps(sign, d[axis]), tiny);
      const __m128 safe = _mm_blendv_ps(d[axis], _mm_or_ps(_mm_and_ps(sign, d[axis]), tiny), small);
      const __m128 inverse = _mm_div_ps(_mm_set1_ps(1.0f), safe);
      const __m128 origin = _mm_set1_ps(o[axis]);
      const __m128 near = _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(b.lo[axis]), origin), inverse);
      const __m128 far = _mm_mul_ps(_mm_sub_ps(_mm_set1_ps(b.hi[axis]), origin), inverse);
      t0 = _mm_max_ps(t0, _mm_min_ps(near, far));
      t1 = _mm_min_ps(t1, _mm_max_ps(near, far));
    }
    const __m128 a = _mm_add_ps(_mm_mul_ps(d[0], d[0]), _mm_mul_ps(d[1], d[1]));
    const __m128 half_b = _mm_add_ps(_mm_mul_ps(ox, d[0]), _mm_mul_ps(oy, d[1]));
    const __m128 cross = _mm_sub_ps(_mm_mul_ps(ox, d[1]), _mm_mul_ps(oy, d[0]));
    const __m128 slack = _mm_sub_ps(_mm_mul_ps(_mm_set1_ps(b.radius_sq), a), _mm_mul_ps(cross, cross));
    const __m128 root = _mm_sqrt_ps(_mm_max_ps(slack, zero));
    const __m128 minus_b = _mm_xor_ps(half_b, sign);
    __m128 hit = _mm_and_ps(_mm_cmple_ps(t0, t1), _mm_cmpge_ps(slack, zero));
    hit = _mm_and_ps(hit, _mm_cmple_ps(_mm_sub_ps(minus_b, root), _mm_mul_ps(t1, a)));
    hit = _mm_and_ps(hit, _mm_cmpge_ps(_mm_add_ps(minus_b, root), _mm_mul_ps(t0, a)));
    const __m128i active = _mm_cmpeq_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(valid + i)),
                                           _mm_setzero_si128());
    _mm_storeu_si128(reinterpret_cast<__m128i*>(valid + i),
                     _mm_andnot_si128(active, _mm_castps_si128(hit)));
  }
  for (; i < n; ++i) valid[i] = valid[i] != 0 && MayHitObject(b, o, dx[i], dy[i], dz[i]) ? -1 : 0;
#else
  for (int i = 0; i < n; ++i) valid[i] = valid[i] != 0 && MayHitObject(b, o, dx[i], dy[i], dz[i]) ? -1 : 0;
#endif
}

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_SHADING_H_
