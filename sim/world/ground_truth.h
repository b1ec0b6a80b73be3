// Ground-truth surface samples for evaluation (docs/architecture.md, "Metrics"): points drawn
// uniformly by area over the object's visible surface, with their normals.
#ifndef UAVRECON_SIM_WORLD_GROUND_TRUTH_H_
#define UAVRECON_SIM_WORLD_GROUND_TRUTH_H_

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

#include "sim/world/mesh.h"

namespace uavrecon::world {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points_m;
  std::vector<Eigen::Vector3f> normals;  // interpolated vertex normals, unit
};

// About `density_per_m2` samples per square metre: each triangle gets floor(area * density)
// samples plus one more with probability equal to the fraction, placed uniformly inside it.
// Triangles lying on the ground and facing down (the face the object rests on) are skipped.
// Deterministic for a mesh and seed. Thread-safe.
// `cancelled`, when given, is polled before each triangle and every 4096 samples (sampling at
// the server's sample limit takes seconds); once it returns true, sampling stops and returns
// what it has drawn, which the caller is to discard.
SurfaceSamples SampleMeshSurface(const TriangleMesh& mesh, double density_per_m2, uint64_t seed,
                                 const std::function<bool()>& cancelled = nullptr);

}  // namespace uavrecon::world

#endif  // UAVRECON_SIM_WORLD_GROUND_TRUTH_H_
