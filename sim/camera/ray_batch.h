// Shading of rays that do not lie along one image row, in batches (internal to sim/camera):
// the anti-aliasing sub-samples of silhouette pixels (renderer.cc). Each ray gets what
// ShadeSample (shading.h) gives it one ray at a time, bit for bit, but through the row
// kernels the primary rays use: the ground hits four rays at a time (TraceRaysToGround),
// PrepareSurfaceRow's object lighting (AVX2 or SSE4.1), ClassifyRow's classes and the
// textures' batch samplers.
// One ray at a time, the sub-samples were 0.6 ms of the reference pair's ~6 ms (issue 20).
#ifndef UAVRECON_SIM_CAMERA_RAY_BATCH_H_
#define UAVRECON_SIM_CAMERA_RAY_BATCH_H_

#include <cstdint>
#include <vector>

#include "sim/camera/row_classes.h"
#include "sim/camera/shading.h"

namespace uavrecon::camera::internal {

// Up to `capacity` rays from one origin, structure of arrays (index = ray), with the scratch
// ShadeRayBatch needs. The caller fills, for rays [0, n): rays.dx, rays.dy, rays.dz (world
// directions with optical z = 1, as the renderer's), object_t (the object hit's distance,
// +inf for none) and, where object_t is finite, column i of `surfaces` (normal, u, v).
struct RayBatch {
  explicit RayBatch(int capacity);
  int capacity() const { return capacity_; }

  RowRays rays;
  std::vector<float> object_t;
  RowSurfaces surfaces;

  // ShadeRayBatch's own.
  std::vector<uint8_t> grey, surface_class;
  std::vector<TexturedHit> object_hits, ground_hits;
  std::vector<int> object_x, ground_x;
  std::vector<float> albedo;

 private:
  int capacity_;
};

// radiance[i] for rays i in [0, n) of `batch` (filled as RayBatch says; n <= capacity):
// what ShadeSample(shade, origin, dx[i], dy[i], dz[i], object_t[i], surfaces.Surface(i), ...)
// returns, the same bits. Overwrites the batch's ground and lighting columns and its scratch.
void ShadeRayBatch(const ShadeParams& shade, const float origin[3], int n, RayBatch* batch, float* radiance);

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_RAY_BATCH_H_
