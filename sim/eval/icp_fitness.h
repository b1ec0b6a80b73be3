// ICP comparison of two clouds, with the thesis's fitness (section 2.4): after aligning the
// source to the reference with ICP, the number of reference points that have a source point
// within d_max, divided by the number of reference points. PCL's getFitnessScore() (a mean
// squared distance in m^2, not a ratio) is reported under its own name.
#ifndef UAVRECON_SIM_EVAL_ICP_FITNESS_H_
#define UAVRECON_SIM_EVAL_ICP_FITNESS_H_

#include <functional>
#include <span>

#include <Eigen/Geometry>

#include "absl/status/statusor.h"

namespace uavrecon::eval {

struct IcpComparison {
  double fitness = 0;                      // thesis 2.4: N_k / N_p, in [0, 1]
  double pcl_mean_squared_distance_m2 = 0; // pcl::Registration::getFitnessScore()
  bool converged = false;
  Eigen::Matrix4d source_to_reference = Eigen::Matrix4d::Identity();
  int64_t source_points = 0;
  int64_t reference_points = 0;
};

// INVALID_ARGUMENT when either cloud has fewer than 3 points or d_max is not positive.
// Deterministic. Thread-safe (no shared state).
absl::StatusOr<IcpComparison> CompareClouds(std::span<const Eigen::Vector3f> source,
                                            std::span<const Eigen::Vector3f> reference,
                                            double max_correspondence_m);

// The thesis's fitness without alignment: reference points with a source point within d_max
// (near_points.h: the same answer as PCL's kd-tree nearest search, found on a grid).
// `cancelled`, when given, is polled every 4096 reference points (a few million ground-truth
// samples take seconds); once it returns true the search stops and the result means nothing.
double OverlapFraction(std::span<const Eigen::Vector3f> source,
                       std::span<const Eigen::Vector3f> reference, double max_correspondence_m,
                       const std::function<bool()>& cancelled = nullptr);

}  // namespace uavrecon::eval

#endif  // UAVRECON_SIM_EVAL_ICP_FITNESS_H_
