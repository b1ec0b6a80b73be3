#include "sim/slam/local_bundle_adjuster.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "absl/strings/str_cat.h"
#include "sim/slam/bundle_adjustment.h"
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

void SortUnique(std::vector<int64_t>* ids) {
  std::sort(ids->begin(), ids->end());
  ids->erase(std::unique(ids->begin(), ids->end()), ids->end());
}

}  // namespace

LocalBundleAdjustmentStats LocalBundleAdjust(int64_t keyframe_id, const StereoCameraModel& camera,
                                             const PyramidScales& scales, Map* map) {
  LocalBundleAdjustmentStats stats;
  // Points and keyframes are reached through the map's id arrays (Map::FindPoint), not its
  // trees: the same elements, found without walking ~20k nodes for each of ~10k ids (issue 20).
  // The window: sorted ids, so the problem (and so the result) depends on the map alone.
  std::vector<int64_t> local_kfs = map->BestCovisible(keyframe_id, kMaxLocalKeyFrames);
  local_kfs.push_back(keyframe_id);
  SortUnique(&local_kfs);
  std::vector<int64_t> local_points;
  for (int64_t kf_id : local_kfs) {
    for (int64_t pid : map->KeyFrameAt(kf_id).frame.map_point_ids) {
      if (map->FindPoint(pid) != nullptr) local_points.push_back(pid);
    }
  }
  SortUnique(&local_points);
  std::vector<MapPoint*> local_point_ptrs;  // local_points[i]'s point, until one is erased
  local_point_ptrs.reserve(local_points.size());
  for (int64_t pid : local_points) local_point_ptrs.push_back(map->FindPoint(pid));
  std::vector<int64_t> window_kfs = local_kfs;  // local, then the fixed ones that see a point
  for (const MapPoint* point : local_point_ptrs) {
    for (const auto& [kf_id, index] : point->observations) window_kfs.push_back(kf_id);
  }
  SortUnique(&window_kfs);
  // The anchor keyframe is never moved.
  const auto is_free = [&](int64_t id) {
    return id != 0 && std::binary_search(local_kfs.begin(), local_kfs.end(), id);
  };
  BundleProblem problem;
  std::vector<int> pose_index(window_kfs.back() + 1, -1);  // keyframe id -> pose
  std::vector<KeyFrame*> window;                           // pose -> keyframe
  for (int64_t id : window_kfs) {
    pose_index[id] = static_cast<int>(problem.T_camera_world.size());
    window.push_back(map->FindKeyFrame(id));
    if (window.back() == nullptr) throw std::out_of_range(absl::StrCat("no keyframe ", id));
    problem.T_camera_world.push_back(window.back()->frame.T_camera_world);
    problem.pose_fixed.push_back(is_free(id) ? 0 : 1);
    if (is_free(id)) ++stats.local_keyframes;
  }
  stats.fixed_keyframes = static_cast<int>(window_kfs.size()) - stats.local_keyframes;
  stats.points = static_cast<int>(local_points.size());
  if (stats.local_keyframes == 0) return stats;

  for (const MapPoint* point : local_point_ptrs) {
    const int point_index = static_cast<int>(problem.points_world.size());
    problem.points_world.push_back(point->position_world);
    for (const auto& [kf_id, index] : point->observations) {
      const int pose = pose_index[kf_id];
      const Frame& frame = window[pose]->frame;
      const auto& k = frame.keypoints[index];
      problem.observations.push_back({pose, point_index, k.pt.x, k.pt.y,
                                      frame.u_right[index] >= 0 ? frame.u_right[index] : -1.0,
                                      std::sqrt(scales.inv_sigma2[k.octave])});
    }
  }
  stats.observations = static_cast<int>(problem.observations.size());
  SolveBundleAdjustment(camera, kMaxIterations, &problem);

  for (int64_t id : local_kfs) {
    if (is_free(id)) window[pose_index[id]]->frame.T_camera_world = problem.T_camera_world[pose_index[id]];
  }
  for (size_t i = 0; i < local_points.size(); ++i) local_point_ptrs[i]->position_world = problem.points_world[i];

  // Remove observations that fail the chi-square test (ORB-SLAM2's outlier handling).
  std::vector<std::pair<int64_t, int64_t>> to_erase;  // (point, keyframe)
  for (size_t i = 0; i < local_points.size(); ++i) {
    const MapPoint* point = local_point_ptrs[i];
    for (const auto& [kf_id, index] : point->observations) {
      bool stereo, behind;
      const double chi2 = KeyFrameObservationChi2(*window[pose_index[kf_id]], index, point->position_world,
                                                  camera, scales, &stereo, &behind);
      if (behind || chi2 > (stereo ? kChi2Stereo : kChi2Mono)) to_erase.push_back({local_points[i], kf_id});
    }
  }
  for (const auto& [pid, kf_id] : to_erase) {
    const MapPoint* point = map->FindPoint(pid);
    if (point == nullptr) continue;
    if (point->observations.size() <= 1) {
      map->EraseMapPoint(pid);
    } else {
      map->EraseObservation(pid, kf_id);
    }
  }
  stats.removed_observations = static_cast<int>(to_erase.size());
  for (int64_t pid : local_points) {
    if (map->FindPoint(pid) != nullptr) map->UpdatePoint(pid, scales);
  }
  return stats;
}

}  // namespace uavrecon::slam
