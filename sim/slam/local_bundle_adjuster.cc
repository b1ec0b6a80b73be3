#include "sim/slam/local_bundle_adjuster.h"

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include <ceres/ceres.h>

#include "sim/slam/reprojection_error.h"

namespace uavrecon::slam {
namespace {

constexpr int kMaxIterations = 5;  // ORB-SLAM2 runs 5, then 10 more without outliers
// ORB-SLAM2 optimises every covisible keyframe; we cap the window at the best-connected ones
// (the rest enter as fixed poses) to bound the cost per keyframe.
constexpr int kMaxLocalKeyFrames = 10;

double KeyFrameObservationChi2(const KeyFrame& kf, int index, const Eigen::Vector3d& p_world,
                               const StereoCameraModel& camera, const PyramidScales& scales,
                               bool* stereo, bool* behind) {
  const auto& k = kf.frame.keypoints[index];
  const Eigen::Vector3d pc = kf.frame.T_camera_world * p_world;
  *stereo = kf.frame.u_right[index] >= 0;
  *behind = pc.z() <= 0;
  if (*behind) return 1e9;
  return ObservationChi2(camera, pc, k.pt.x, k.pt.y, kf.frame.u_right[index],
                         scales.inv_sigma2[k.octave], *stereo);
}

}  // namespace

LocalBundleAdjustmentStats LocalBundleAdjust(int64_t keyframe_id, const StereoCameraModel& camera,
                                             const PyramidScales& scales, Map* map) {
  LocalBundleAdjustmentStats stats;
  auto& keyframes = map->keyframes();
  auto& points = map->points();

  std::set<int64_t> local_kfs = {keyframe_id};
  for (int64_t other : map->BestCovisible(keyframe_id, kMaxLocalKeyFrames)) local_kfs.insert(other);
  std::set<int64_t> local_points;
  for (int64_t kf_id : local_kfs) {
    for (int64_t pid : keyframes.at(kf_id).frame.map_point_ids) {
      if (pid >= 0 && points.count(pid)) local_points.insert(pid);
    }
  }
  std::set<int64_t> fixed_kfs;
  for (int64_t pid : local_points) {
    for (const auto& [kf_id, index] : points.at(pid).observations) {
      if (!local_kfs.count(kf_id)) fixed_kfs.insert(kf_id);
    }
  }
  if (local_kfs.count(0)) {
    local_kfs.erase(0);
    fixed_kfs.insert(0);  // the anchor keyframe is never moved
  }
  stats.local_keyframes = static_cast<int>(local_kfs.size());
  stats.fixed_keyframes = static_cast<int>(fixed_kfs.size());
  stats.points = static_cast<int>(local_points.size());
  if (local_kfs.empty()) return stats;

  std::map<int64_t, std::array<double, 6>> deltas;
  std::map<int64_t, Eigen::Isometry3d> T0s;
  std::map<int64_t, std::array<double, 3>> positions;
  for (int64_t id : local_kfs) {
    deltas[id] = {0, 0, 0, 0, 0, 0};
    T0s[id] = keyframes.at(id).frame.T_camera_world;
  }
  for (int64_t id : fixed_kfs) {
    deltas[id] = {0, 0, 0, 0, 0, 0};
    T0s[id] = keyframes.at(id).frame.T_camera_world;
  }

  // One robust loss per residual kind, shared by all residual blocks (it has no state): saves
  // an allocation per observation. Declared before the problem, which must not outlive them.
  ceres::HuberLoss stereo_loss(std::sqrt(kChi2Stereo)), mono_loss(std::sqrt(kChi2Mono));
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (int64_t pid : local_points) {
    const Eigen::Vector3d& p = points.at(pid).position_world;
    positions[pid] = {p.x(), p.y(), p.z()};
  }
  for (int64_t pid : local_points) {
    double* point = positions[pid].data();
    for (const auto& [kf_id, index] : points.at(pid).observations) {
      const KeyFrame& kf = keyframes.at(kf_id);
      const auto& k = kf.frame.keypoints[index];
      const double inv_sigma = std::sqrt(scales.inv_sigma2[k.octave]);
      double* delta = deltas.at(kf_id).data();
      if (kf.frame.u_right[index] >= 0) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<ReprojectionError<true>, 3, 6, 3>(
                new ReprojectionError<true>(camera, k.pt.x, k.pt.y, kf.frame.u_right[index],
                                            inv_sigma, T0s.at(kf_id))),
            &stereo_loss, delta, point);
      } else {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<ReprojectionError<false>, 2, 6, 3>(
                new ReprojectionError<false>(camera, k.pt.x, k.pt.y, -1, inv_sigma,
                                             T0s.at(kf_id))),
            &mono_loss, delta, point);
      }
      ++stats.observations;
    }
  }
  for (int64_t id : fixed_kfs) {
    if (problem.HasParameterBlock(deltas.at(id).data())) {
      problem.SetParameterBlockConstant(deltas.at(id).data());
    }
  }

  ceres::Solver::Options options;
  // At most 11 free poses: the reduced camera system is at most 66 x 66, which a dense
  // Cholesky solves faster than the sparse one (measured with callgrind, docs/slam.md).
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.num_threads = 1;
  options.max_num_iterations = kMaxIterations;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  for (int64_t id : local_kfs) {
    keyframes.at(id).frame.T_camera_world = ApplyIncrement(deltas.at(id).data(), T0s.at(id));
  }
  for (int64_t pid : local_points) {
    const auto& p = positions.at(pid);
    points.at(pid).position_world = Eigen::Vector3d(p[0], p[1], p[2]);
  }

  // Remove observations that fail the chi-square test (ORB-SLAM2's outlier handling).
  std::vector<std::pair<int64_t, int64_t>> to_erase;  // (point, keyframe)
  for (int64_t pid : local_points) {
    for (const auto& [kf_id, index] : points.at(pid).observations) {
      bool stereo, behind;
      const double chi2 = KeyFrameObservationChi2(keyframes.at(kf_id), index, points.at(pid).position_world,
                                          camera, scales, &stereo, &behind);
      if (behind || chi2 > (stereo ? kChi2Stereo : kChi2Mono)) to_erase.push_back({pid, kf_id});
    }
  }
  for (const auto& [pid, kf_id] : to_erase) {
    if (!points.count(pid)) continue;
    if (points.at(pid).observations.size() <= 1) {
      map->EraseMapPoint(pid);
    } else {
      map->EraseObservation(pid, kf_id);
    }
  }
  stats.removed_observations = static_cast<int>(to_erase.size());
  for (int64_t pid : local_points) {
    if (points.count(pid)) map->UpdatePoint(pid, scales);
  }
  return stats;
}

}  // namespace uavrecon::slam
