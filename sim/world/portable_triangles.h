// The object's triangles for Embree, with every hit decided by our own arithmetic, so that
// images are the same bytes on every x86-64 CPU (docs/determinism.md). Internal to sim/world.
//
// Why not Embree's own triangles: Embree picks its kernels at run time (SSE4.2, AVX, AVX2 or
// AVX-512), builds a BVH of a different width for each, and its triangle test divides with
// rcpps plus one Newton step, whose last bits also differ between CPU vendors. A ray passing
// within about 1e-7 of an edge or a silhouette then hits another triangle, or none, on another
// machine; one grey level later SLAM builds another map. (Measured: the suite's short cuboid
// mission gave precision@5 cm 0.62 with Embree's AVX2 kernels and 0.80 with its SSE4.2 ones.)
//
// How: the triangles are Embree user geometry. Embree builds and traverses its BVH over our
// bounding boxes, padded by 0.1 mm so that no rounding of traversal skips a triangle a ray
// hits, and calls our test for each candidate. The test is Moller-Trumbore (Moller and Trumbore,
// "Fast, minimum storage ray/triangle intersection", 1997) in IEEE double with true division,
// two rays at a time in SSE2: no FMA, no approximation, the same bits on every x86-64 CPU.
// Barycentrics are accepted within 1e-9 outside the triangle, so a ray on a shared edge hits
// at least one of its two triangles (no cracks). A candidate replaces the current hit when its
// t (as float) is smaller, or equal with a smaller primitive id, so the closest hit does not
// depend on the order in which traversal visits candidates. The hit (primitive, t, u, v) is a
// function of the ray and the mesh only; u and v follow Embree's convention
// (p = (1 - u - v) v0 + u v1 + v v2). Ng is the unnormalised e1 x e2.
//
// Slivers get several boxes: a triangle whose bounding box is longer than four times its width
// (the cylinder's 4.5 m x 8.7 mm wall strips, the fan of its top) is covered by pieces of that
// length along the box's longest axis, each piece a BVH primitive whose test is the whole
// triangle's. Embree's spatial splits do the same for its own triangles; without them a ray
// met dozens of full-height strips. Several pieces may report the same triangle: same t, same
// id, so the result does not change.
#ifndef UAVRECON_SIM_WORLD_PORTABLE_TRIANGLES_H_
#define UAVRECON_SIM_WORLD_PORTABLE_TRIANGLES_H_

#include <embree3/rtcore.h>

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "sim/world/mesh.h"

namespace uavrecon::world::internal {

class PortableTriangles {
 public:
  explicit PortableTriangles(const TriangleMesh& mesh);
  PortableTriangles(const PortableTriangles&) = delete;
  PortableTriangles& operator=(const PortableTriangles&) = delete;

  // Attaches the triangles to the empty `scene` as geometry 0 and commits it; hits report
  // primID i for mesh.triangles[i]. Embree's callbacks read this object: it must outlive
  // `scene`. Call once.
  absl::Status BuildScene(RTCDevice device, RTCScene scene);

  // For Embree's callbacks. Vertex 0 and the edges e1 = v1 - v0, e2 = v2 - v0 of triangle
  // `i`, 9 doubles; the triangle of BVH primitive `piece`; the box of a piece (lower xyz,
  // upper xyz), until the scene is built.
  const double* packed(uint32_t i) const { return packed_.data() + kDoublesPerTriangle * i; }
  uint32_t triangle_of_piece(unsigned piece) const { return piece_triangle_[piece]; }
  const float* piece_box(unsigned piece) const { return piece_boxes_.data() + 6 * piece; }

 private:
  static constexpr int kDoublesPerTriangle = 9;
  std::vector<double> packed_;
  std::vector<uint32_t> piece_triangle_;  // compact: read for every candidate
  std::vector<float> piece_boxes_;         // only while Embree builds its BVH
};

}  // namespace uavrecon::world::internal

#endif  // UAVRECON_SIM_WORLD_PORTABLE_TRIANGLES_H_
