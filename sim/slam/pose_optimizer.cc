#include "sim/slam/pose_optimizer.h"

#include <cmath>
#include <vector>

#include <ceres/ceres.h>

#include "sim/slam/reprojection_error.h"

namespace uavrecon::slam {

int OptimizePose(const Map& map, const StereoCameraModel& camera, const PyramidScales& scales,
                 Frame* frame) {
  struct Match {
    int index;
    Eigen::Vector3d p_world;
    bool stereo;
  };
  std::vector<Match> matches;
  frame->outlier.assign(frame->size(), 0);
  for (int i = 0; i < frame->size(); ++i) {
    const int64_t pid = frame->map_point_ids[i];
    if (pid < 0) continue;
    auto it = map.points().find(pid);
    if (it == map.points().end()) {
      frame->map_point_ids[i] = -1;
      continue;
    }
    matches.push_back({i, it->second.position_world, frame->u_right[i] >= 0});
  }
  if (matches.size() < 3) {
    for (const auto& m : matches) frame->outlier[m.index] = 1;
    return 0;
  }

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.max_num_iterations = 10;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;

  int inliers = 0;
  for (int round = 0; round < 4; ++round) {
    const Eigen::Isometry3d T0 = frame->T_camera_world;
    double delta[6] = {0, 0, 0, 0, 0, 0};
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    int residuals = 0;
    for (const auto& m : matches) {
      if (frame->outlier[m.index]) continue;
      const auto& k = frame->keypoints[m.index];
      const double inv_sigma = std::sqrt(scales.inv_sigma2[k.octave]);
      const Eigen::Vector3d p0 = T0 * m.p_world;
      if (m.stereo) {
        ReprojectionError<true> base(camera, k.pt.x, k.pt.y, frame->u_right[m.index], inv_sigma, T0);
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PoseOnlyReprojectionError<true>, 3, 6>(
                new PoseOnlyReprojectionError<true>(base, p0)),
            new ceres::HuberLoss(std::sqrt(kChi2Stereo)), delta);
      } else {
        ReprojectionError<false> base(camera, k.pt.x, k.pt.y, -1, inv_sigma, T0);
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PoseOnlyReprojectionError<false>, 2, 6>(
                new PoseOnlyReprojectionError<false>(base, p0)),
            new ceres::HuberLoss(std::sqrt(kChi2Mono)), delta);
      }
      ++residuals;
    }
    if (residuals < 3) break;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    frame->T_camera_world = ApplyIncrement(delta, T0);

    // Classify every match (outliers may come back) with the chi-square test.
    inliers = 0;
    for (const auto& m : matches) {
      const auto& k = frame->keypoints[m.index];
      const Eigen::Vector3d pc = frame->T_camera_world * m.p_world;
      bool outlier = pc.z() <= 0;
      if (!outlier) {
        const double chi2 = ObservationChi2(camera, pc, k.pt.x, k.pt.y, frame->u_right[m.index],
                                            scales.inv_sigma2[k.octave], m.stereo);
        outlier = chi2 > (m.stereo ? kChi2Stereo : kChi2Mono);
      }
      frame->outlier[m.index] = outlier ? 1 : 0;
      if (!outlier) ++inliers;
    }
    if (inliers < 10) break;
  }
  return inliers;
}

}  // namespace uavrecon::slam
