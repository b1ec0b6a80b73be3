#include "sim/world/ground_truth.h"

#include <cmath>
#include <random>

namespace uavrecon::world {

SurfaceSamples SampleMeshSurface(const TriangleMesh& mesh, double density_per_m2, uint64_t seed,
                                 const std::function<bool()>& cancelled) {
  constexpr size_t kSamplesPerPoll = 4096;
  SurfaceSamples samples;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (cancelled && cancelled()) return samples;
    const auto& t = mesh.triangles[i];
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>(), b = mesh.vertices[t[1]].cast<double>(),
                          c = mesh.vertices[t[2]].cast<double>();
    const Eigen::Vector3d face_normal = (b - a).cross(c - a);
    const bool on_ground = std::max({a.z(), b.z(), c.z()}) < 1e-3;
    if (on_ground && face_normal.z() < 0) continue;
    const double expected = 0.5 * face_normal.norm() * density_per_m2;
    int count = static_cast<int>(std::floor(expected));
    if (unit(rng) < expected - count) ++count;
    for (int k = 0; k < count; ++k) {
      if (cancelled && (k + 1) % kSamplesPerPoll == 0 && cancelled()) return samples;
      // Uniform point in the triangle by the square-root parametrisation.
      const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
      const double wa = 1 - r1, wb = r1 * (1 - r2), wc = r1 * r2;
      samples.points_m.push_back((wa * a + wb * b + wc * c).cast<float>());
      const Eigen::Vector3d n = wa * mesh.normals[t[0]].cast<double>() +
                                wb * mesh.normals[t[1]].cast<double>() +
                                wc * mesh.normals[t[2]].cast<double>();
      samples.normals.push_back(n.normalized().cast<float>());
    }
  }
  return samples;
}

}  // namespace uavrecon::world
