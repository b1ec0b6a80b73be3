#include "sim/eval/surface_metrics.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace uavrecon::eval {

SurfaceMetrics::SurfaceMetrics(std::vector<Eigen::Vector3f> ground_truth_samples,
                               SurfaceDistanceFn distance, double recall_threshold_m,
                               double precision_threshold_m)
    : samples_(std::move(ground_truth_samples)),
      distance_(std::move(distance)),
      recall_threshold_m_(recall_threshold_m),
      precision_threshold_m_(precision_threshold_m) {}

SurfaceMetrics::~SurfaceMetrics() = default;

SurfaceScores SurfaceMetrics::Evaluate(std::span<const Eigen::Vector3f> cloud) const {
  SurfaceScores scores;
  scores.points = static_cast<int64_t>(cloud.size());
  if (cloud.empty()) return scores;

  int64_t precise = 0;
  for (const Eigen::Vector3f& p : cloud) {
    if (distance_(p.cast<double>()) <= precision_threshold_m_) ++precise;
  }
  scores.precision = static_cast<double>(precise) / cloud.size();

  // Recall: nearest reconstructed point of every ground-truth sample (kd-tree on the cloud).
  auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  points->reserve(cloud.size());
  for (const Eigen::Vector3f& p : cloud) points->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(points);
  std::vector<int> index(1);
  std::vector<float> squared_distance(1);
  const float threshold_sq = static_cast<float>(recall_threshold_m_ * recall_threshold_m_);
  int64_t covered = 0;
  for (const Eigen::Vector3f& s : samples_) {
    if (tree.nearestKSearch(pcl::PointXYZ(s.x(), s.y(), s.z()), 1, index, squared_distance) > 0 &&
        squared_distance[0] <= threshold_sq) {
      ++covered;
    }
  }
  scores.recall = samples_.empty() ? 0.0 : static_cast<double>(covered) / samples_.size();
  const double sum = scores.recall + scores.precision;
  scores.f_score = sum > 0 ? 2 * scores.recall * scores.precision / sum : 0.0;
  return scores;
}

}  // namespace uavrecon::eval
