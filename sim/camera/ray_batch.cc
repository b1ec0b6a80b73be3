#include "sim/camera/ray_batch.h"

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
