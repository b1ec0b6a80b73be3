#include "sim/eval/surface_metrics.h"

#include "sim/eval/icp_fitness.h"

namespace uavrecon::eval {

SurfaceMetrics::SurfaceMetrics(std::vector<Eigen::Vector3f> ground_truth_samples,
                               SurfaceDistanceFn distance, double recall_threshold_m,
                               double precision_threshold_m)
    : samples_(std::move(ground_truth_samples)),
      distance_(std::move(distance)),
      recall_threshold_m_(recall_threshold_m),
      precision_threshold_m_(precision_threshold_m) {}

SurfaceMetrics::~SurfaceMetrics() = default;

SurfaceScores SurfaceMetrics::Evaluate(std::span<const Eigen::Vector3f> cloud,
                                       const std::function<bool()>& cancelled) const {
  SurfaceScores scores;
  scores.points = static_cast<int64_t>(cloud.size());
  if (cloud.empty()) return scores;

  int64_t precise = 0;
  for (const Eigen::Vector3f& p : cloud) {
    if (distance_(p.cast<double>()) <= precision_threshold_m_) ++precise;
  }
  scores.precision = static_cast<double>(precise) / cloud.size();

  // Recall is the overlap of the ground truth with the cloud: the thesis's fitness measure
  // (icp_fitness.h) with the samples as reference and no alignment.
  scores.recall = OverlapFraction(cloud, samples_, recall_threshold_m_, cancelled);
  const double sum = scores.recall + scores.precision;
  scores.f_score = sum > 0 ? 2 * scores.recall * scores.precision / sum : 0.0;
  return scores;
}

}  // namespace uavrecon::eval
