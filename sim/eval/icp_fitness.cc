#include "sim/eval/icp_fitness.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "absl/strings/str_cat.h"
#include "sim/eval/near_points.h"

namespace uavrecon::eval {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(std::span<const Eigen::Vector3f> points) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const auto& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return cloud;
}

double OverlapOfPcl(const pcl::PointCloud<pcl::PointXYZ>::Ptr& source,
                    const pcl::PointCloud<pcl::PointXYZ>::Ptr& reference, double max_correspondence_m,
                    const std::function<bool()>& cancelled = nullptr) {
  constexpr size_t kPointsPerPoll = 4096;
  if (source->empty() || reference->empty()) return 0.0;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(source);
  std::vector<int> index(1);
  std::vector<float> squared_distance(1);
  const float threshold_sq = static_cast<float>(max_correspondence_m * max_correspondence_m);
  int64_t matched = 0;
  for (size_t i = 0; i < reference->size(); ++i) {
    if (cancelled && i % kPointsPerPoll == 0 && cancelled()) break;
    const pcl::PointXYZ& p = reference->points[i];
    if (tree.nearestKSearch(p, 1, index, squared_distance) > 0 && squared_distance[0] <= threshold_sq) ++matched;
  }
  return static_cast<double>(matched) / reference->size();
}

}  // namespace

double OverlapFraction(std::span<const Eigen::Vector3f> source, std::span<const Eigen::Vector3f> reference,
                       double max_correspondence_m, const std::function<bool()>& cancelled) {
  constexpr size_t kPointsPerPoll = 4096;
  if (source.empty() || reference.empty()) return 0.0;
  if (!(max_correspondence_m > 0)) return OverlapOfPcl(ToPcl(source), ToPcl(reference), max_correspondence_m, cancelled);
  const NearPointIndex index(source, max_correspondence_m);
  int64_t matched = 0;
  for (size_t i = 0; i < reference.size(); ++i) {
    if (cancelled && i % kPointsPerPoll == 0 && cancelled()) break;
    if (index.AnyWithin(reference[i])) ++matched;
  }
  return static_cast<double>(matched) / reference.size();
}

absl::StatusOr<IcpComparison> CompareClouds(std::span<const Eigen::Vector3f> source,
                                            std::span<const Eigen::Vector3f> reference,
                                            double max_correspondence_m) {
  if (source.size() < 3 || reference.size() < 3) {
    return absl::InvalidArgumentError(absl::StrCat("ICP needs at least 3 points in each cloud, got ",
                                                   source.size(), " and ", reference.size()));
  }
  if (!(max_correspondence_m > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("max_correspondence_m must be > 0, got ", max_correspondence_m));
  }
  const auto source_cloud = ToPcl(source), reference_cloud = ToPcl(reference);
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setInputSource(source_cloud);
  icp.setInputTarget(reference_cloud);
  // Pairs farther than a few d_max are not the same surface; 50 iterations is PCL practice.
  icp.setMaxCorrespondenceDistance(5 * max_correspondence_m);
  icp.setMaximumIterations(50);
  icp.setTransformationEpsilon(1e-10);
  icp.setEuclideanFitnessEpsilon(1e-12);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned);

  IcpComparison result;
  result.converged = icp.hasConverged();
  result.source_to_reference = icp.getFinalTransformation().cast<double>();
  result.pcl_mean_squared_distance_m2 = icp.getFitnessScore(max_correspondence_m * max_correspondence_m);
  result.fitness = OverlapOfPcl(std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(aligned), reference_cloud,
                                max_correspondence_m);
  result.source_points = static_cast<int64_t>(source.size());
  result.reference_points = static_cast<int64_t>(reference.size());
  return result;
}

}  // namespace uavrecon::eval
