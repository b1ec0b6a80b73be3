// Absolute trajectory error (ATE) of estimated against true camera positions at the same
// timestamps: the RMSE raw (the SLAM map is anchored at the take-off pose, so map and world
// share one frame) and after the best rigid alignment (Umeyama 1991, no scale).
#ifndef UAVRECON_SIM_EVAL_TRAJECTORY_METRICS_H_
#define UAVRECON_SIM_EVAL_TRAJECTORY_METRICS_H_

#include <span>

#include <Eigen/Core>

namespace uavrecon::eval {

struct AteResult {
  double rmse_raw_m = 0;
  double rmse_aligned_m = 0;
  int64_t pairs = 0;
};

// `estimated[i]` and `truth[i]` are positions at the same time. Requires equal sizes; an empty
// input gives zeros. Alignment needs at least 3 pairs (otherwise aligned = raw).
AteResult AbsoluteTrajectoryError(std::span<const Eigen::Vector3d> estimated,
                                  std::span<const Eigen::Vector3d> truth);

}  // namespace uavrecon::eval

#endif  // UAVRECON_SIM_EVAL_TRAJECTORY_METRICS_H_
