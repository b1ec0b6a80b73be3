#include "sim/camera/ray_batch.h"

#include <cmath>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

namespace uavrecon::camera::internal {

RayBatch::RayBatch(int capacity)
    : rays(capacity),
      object_t(capacity),
      surfaces(capacity),
      grey(capacity),
      surface_class(capacity),
      object_hits(capacity),
      ground_hits(capacity),
      object_x(capacity),
      ground_x(capacity),
      albedo(capacity),
      capacity_(capacity) {}

namespace {

// Ray x of TraceRaysToGround, one at a time: TraceColumnToGround's arithmetic from a given
// direction (which is GroundDistance's and PrepareGround's).
inline void TraceRayToGround(const ShadeParams& p, const float o[3], bool ground_below, int x, RowRays* rays) {
  const float dx = rays->dx[x], dy = rays->dy[x], dz = rays->dz[x];
  const float inverse_norm = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
  const float t = ground_below && dz < 0 ? -o[2] / dz : kInf;
  rays->inverse_norm[x] = inverse_norm;
  rays->ground_t[x] = t;
  rays->ground_x[x] = o[0] + t * dx;
  rays->ground_y[x] = o[1] + t * dy;
  rays->ground_lod[x] = FootprintLog2(t, -dz * inverse_norm) + p.ground_lod_offset;
}

}  // namespace

void TraceRaysToGround(const ShadeParams& shade, const float o[3], int n, RowRays* rays) {
  const bool ground_below = shade.ground_texture != nullptr && o[2] > 0;
  int x = 0;
#if defined(__SSE4_1__)
  // TraceRowToGround's SSE4.1 loop with the directions loaded instead of made.
  const __m128 inf = _mm_set1_ps(kInf), one = _mm_set1_ps(1.0f);
  for (; x + 4 <= n; x += 4) {
    const __m128 dx = _mm_loadu_ps(&rays->dx[x]), dy = _mm_loadu_ps(&rays->dy[x]);
    const __m128 dz = _mm_loadu_ps(&rays->dz[x]);
    const __m128 norm_sq = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    const __m128 inverse_norm = _mm_div_ps(one, _mm_sqrt_ps(norm_sq));
    __m128 t = inf;
    if (ground_below) {
      t = _mm_blendv_ps(inf, _mm_div_ps(_mm_set1_ps(-o[2]), dz), _mm_cmplt_ps(dz, _mm_setzero_ps()));
    }
    const __m128 cos_incidence =
        _mm_max_ps(_mm_mul_ps(_mm_xor_ps(dz, _mm_set1_ps(-0.0f)), inverse_norm), _mm_set1_ps(0.05f));
    const __m128 lod = _mm_add_ps(
        _mm_mul_ps(_mm_set1_ps(0.5f), FastLog2x4(_mm_div_ps(_mm_mul_ps(t, t), cos_incidence))),
        _mm_set1_ps(shade.ground_lod_offset));
    _mm_storeu_ps(&rays->inverse_norm[x], inverse_norm);
    _mm_storeu_ps(&rays->ground_t[x], t);
    _mm_storeu_ps(&rays->ground_x[x], _mm_add_ps(_mm_set1_ps(o[0]), _mm_mul_ps(t, dx)));
    _mm_storeu_ps(&rays->ground_y[x], _mm_add_ps(_mm_set1_ps(o[1]), _mm_mul_ps(t, dy)));
    _mm_storeu_ps(&rays->ground_lod[x], lod);
  }
#endif
  for (; x < n; ++x) TraceRayToGround(shade, o, ground_below, x, rays);
}

void ShadeRayBatch(const ShadeParams& shade, const float origin[3], int n, RayBatch* batch, float* radiance) {
  TraceRaysToGround(shade, origin, n, &batch->rays);
  PrepareSurfaceRow(shade, batch->rays, batch->object_t.data(), 0, n, &batch->surfaces);
  ClassifiedRow classified;
  classified.image_row = batch->grey.data();
  classified.class_row = batch->surface_class.data();
  classified.object_hits = batch->object_hits.data();
  classified.object_x = batch->object_x.data();
  classified.ground_hits = batch->ground_hits.data();
  classified.ground_x = batch->ground_x.data();
  ClassifyRow(shade, batch->rays, batch->object_t.data(), &batch->surfaces, n, RowLanes::kBest, &classified);
  // ShadeSample's untextured radiances first (the ground beyond the patch and the sky); the
  // textured hits overwrite theirs below.
  const float plain_ground = shade.ground_plain_albedo * shade.ground_light;
  for (int i = 0; i < n; ++i) {
    radiance[i] = batch->surface_class[i] == static_cast<uint8_t>(SampleClass::kSky) ? shade.sky : plain_ground;
  }
  float* albedo = batch->albedo.data();
  shade.object_texture->SampleAtLodInterleaved(&batch->object_hits[0].u_m, classified.object_count, albedo);
  for (int i = 0; i < classified.object_count; ++i) {
    radiance[batch->object_x[i]] = albedo[i] * batch->object_hits[i].light;
  }
  if (classified.ground_count == 0) return;
  shade.ground_texture->SampleAtLodInterleaved(&batch->ground_hits[0].u_m, classified.ground_count, albedo);
  for (int i = 0; i < classified.ground_count; ++i) {
    radiance[batch->ground_x[i]] = albedo[i] * batch->ground_hits[i].light;
  }
}

}  // namespace uavrecon::camera::internal
