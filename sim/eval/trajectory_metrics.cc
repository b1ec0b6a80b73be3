#include "sim/eval/trajectory_metrics.h"

#include <Eigen/Geometry>
#include <cmath>

#include "base/check.h"

namespace uavrecon::eval {

AteResult AbsoluteTrajectoryError(std::span<const Eigen::Vector3d> estimated,
                                  std::span<const Eigen::Vector3d> truth) {
  UAVRECON_CHECK(estimated.size() == truth.size());
  AteResult result;
  const size_t n = std::min(estimated.size(), truth.size());
  result.pairs = static_cast<int64_t>(n);
  if (n == 0) return result;
  double sum_sq = 0;
  for (size_t i = 0; i < n; ++i) sum_sq += (estimated[i] - truth[i]).squaredNorm();
  result.rmse_raw_m = std::sqrt(sum_sq / n);
  result.rmse_aligned_m = result.rmse_raw_m;
  if (n < 3) return result;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (size_t i = 0; i < n; ++i) {
    src.col(i) = estimated[i];
    dst.col(i) = truth[i];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, /*with_scaling=*/false);
  double aligned_sq = 0;
  for (size_t i = 0; i < n; ++i) {
    aligned_sq += (T.topLeftCorner<3, 3>() * src.col(i) + T.topRightCorner<3, 1>() - dst.col(i)).squaredNorm();
  }
  result.rmse_aligned_m = std::sqrt(aligned_sq / n);
  return result;
}

}  // namespace uavrecon::eval
