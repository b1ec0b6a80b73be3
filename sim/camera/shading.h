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

// An object hit at distance t on triangle `prim` with barycentrics (u, v); `inverse_norm` =
// 1 / |direction|.
inline TexturedHit PrepareObject(const ShadeParams& p, float dx, float dy, float dz,
                                 float inverse_norm, float t, uint32_t prim, float u, float v) {
  const TriangleShading& r = p.triangles[prim];
  const float nx = r.n0[0] + u * r.dn1[0] + v * r.dn2[0];
  const float ny = r.n0[1] + u * r.dn1[1] + v * r.dn2[1];
  const float nz = r.n0[2] + u * r.dn1[2] + v * r.dn2[2];
  const float inverse_n = 1.0f / std::sqrt(nx * nx + ny * ny + nz * nz);
  const float cos_incidence = std::abs(nx * dx + ny * dy + nz * dz) * (inverse_n * inverse_norm);
  const float diffuse =
      std::max(0.0f, (nx * p.light[0] + ny * p.light[1] + nz * p.light[2]) * inverse_n);
  return {r.uv0[0] + u * r.duv1[0] + v * r.duv2[0], r.uv0[1] + u * r.duv1[1] + v * r.duv2[1],
          FootprintLog2(t, cos_incidence) + p.object_lod_offset,
          p.ambient + (1.0f - p.ambient) * diffuse};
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

// Radiance seen along one ray from `o` with direction d, given Embree's object hit (object_t =
// +inf for none). Sets the class and the z-depth (+inf for sky).
inline float ShadeSample(const ShadeParams& p, const float o[3], float dx, float dy, float dz,
                         float object_t, uint32_t prim, float u, float v, SampleClass* surface,
                         float* depth) {
  const float ground_t = GroundDistance(p, o[2], dz);
  if (object_t < ground_t) {
    *surface = SampleClass::kObject;
    *depth = object_t;
    const float inverse_norm = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    const TexturedHit hit = PrepareObject(p, dx, dy, dz, inverse_norm, object_t, prim, u, v);
    return p.object_texture->SampleAtLod(hit.u_m, hit.v_m, hit.lod) * hit.light;
  }
  if (ground_t < kInf) {
    *surface = SampleClass::kGround;
    *depth = ground_t;
    const float inverse_norm = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    TexturedHit hit;
    float plain;
    if (!PrepareGround(p, o[0], o[1], dx, dy, dz, inverse_norm, ground_t, &hit, &plain)) return plain;
    return p.ground_texture->SampleAtLod(hit.u_m, hit.v_m, hit.lod) * hit.light;
  }
  *surface = SampleClass::kSky;
  *depth = kInf;
  return p.sky;
}

// 8-bit grey level of a radiance in [0, 1] (rounded, clipped).
inline uint8_t ToGrey(float shade_01) {
  const float level = std::clamp(255.0f * shade_01, 0.0f, 255.0f);
  return static_cast<uint8_t>(static_cast<int>(level + 0.5f));
}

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

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_SHADING_H_
