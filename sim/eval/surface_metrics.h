// Reconstruction quality against ground truth (docs/architecture.md, "Metrics"):
//   recall@tau    share of ground-truth surface samples within tau of a reconstructed point
//   precision@tau share of reconstructed points within tau of the true surface
//   F-score       2PR / (P + R)
// The family used by Tanks and Temples. Only the evaluation sees ground truth.
#ifndef UAVRECON_SIM_EVAL_SURFACE_METRICS_H_
#define UAVRECON_SIM_EVAL_SURFACE_METRICS_H_

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace uavrecon::eval {

struct SurfaceScores {
  int64_t points = 0;     // reconstructed points evaluated
  double recall = 0;      // in [0, 1]
  double precision = 0;   // in [0, 1]; 0 when there are no points
  double f_score = 0;     // 0 when recall + precision is 0
};

// Exact distance from a point to the true surface (e.g. world::Scene::DistanceToSurface_m).
using SurfaceDistanceFn = std::function<double(const Eigen::Vector3d&)>;

class SurfaceMetrics {
 public:
  // `ground_truth_samples` are uniform area samples of the visible surface. Thread-safe after
  // construction (Evaluate is const and allocates its own search structures).
  SurfaceMetrics(std::vector<Eigen::Vector3f> ground_truth_samples, SurfaceDistanceFn distance,
                 double recall_threshold_m, double precision_threshold_m);
  ~SurfaceMetrics();

  // `cancelled` as for OverlapFraction: once it returns true the scores mean nothing.
  SurfaceScores Evaluate(std::span<const Eigen::Vector3f> cloud,
                         const std::function<bool()>& cancelled = nullptr) const;

  size_t ground_truth_size() const { return samples_.size(); }

 private:
  std::vector<Eigen::Vector3f> samples_;
  SurfaceDistanceFn distance_;
  double recall_threshold_m_;
  double precision_threshold_m_;
};

}  // namespace uavrecon::eval

#endif  // UAVRECON_SIM_EVAL_SURFACE_METRICS_H_
