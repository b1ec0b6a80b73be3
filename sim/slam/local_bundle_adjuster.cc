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

// The keyframes and points of one local BA. Points and keyframes are reached through the
// map's id arrays (Map::FindPoint, FindKeyFrame), not its trees: the same elements, found
// without walking ~20k nodes for each of ~10k ids (issue 20). Sorted ids, so the problem (and
// so the result) depends on the map alone.
struct LocalWindow {
  std::vector<int64_t> local_kfs;       // the keyframe and its best covisible ones
  std::vector<int64_t> local_points;    // every point they see
  std::vector<MapPoint*> point_ptrs;    // local_points[i]'s point, until one is erased
  std::vector<int64_t> window_kfs;      // local, then the fixed ones that see a point
  std::vector<KeyFrame*> pose_keyframe;  // pose (index into window_kfs) -> keyframe
  std::vector<int> pose_index;          // keyframe id -> pose, -1 outside the window

  // The anchor keyframe is never moved.
  bool is_free(int64_t id) const {
    return id != 0 && std::binary_search(local_kfs.begin(), local_kfs.end(), id);
  }
};

LocalWindow MakeLocalWindow(int64_t keyframe_id, Map* map) {
  LocalWindow w;
  w.local_kfs = map->BestCovisible(keyframe_id, kMaxLocalKeyFrames);
  w.local_kfs.push_back(keyframe_id);
  SortUnique(&w.local_kfs);
  for (int64_t kf_id : w.local_kfs) {
    for (int64_t pid : map->KeyFrameAt(kf_id).frame.map_point_ids) {
      if (map->FindPoint(pid) != nullptr) w.local_points.push_back(pid);
    }
  }
  SortUnique(&w.local_points);
  w.point_ptrs.reserve(w.local_points.size());
  for (int64_t pid : w.local_points) w.point_ptrs.push_back(map->FindPoint(pid));
  w.window_kfs = w.local_kfs;
  for (const MapPoint* point : w.point_ptrs) {
    for (const auto& [kf_id, index] : point->observations) w.window_kfs.push_back(kf_id);
  }
  SortUnique(&w.window_kfs);
  w.pose_index.assign(w.window_kfs.back() + 1, -1);
  for (int64_t id : w.window_kfs) {
    w.pose_index[id] = static_cast<int>(w.pose_keyframe.size());
    w.pose_keyframe.push_back(map->FindKeyFrame(id));
    if (w.pose_keyframe.back() == nullptr) throw std::out_of_range(absl::StrCat("no keyframe ", id));
  }
  return w;
}

// The window's poses and, when at least one of them is free, its points with all their
// observations. Fills `stats` but for removed_observations.
BundleProblem MakeProblem(const LocalWindow& w, const PyramidScales& scales, LocalBundleAdjustmentStats* stats) {
  BundleProblem problem;
  for (size_t pose = 0; pose < w.window_kfs.size(); ++pose) {
    problem.T_camera_world.push_back(w.pose_keyframe[pose]->frame.T_camera_world);
    const bool free = w.is_free(w.window_kfs[pose]);
    problem.pose_fixed.push_back(free ? 0 : 1);
    if (free) ++stats->local_keyframes;
  }
  stats->fixed_keyframes = static_cast<int>(w.window_kfs.size()) - stats->local_keyframes;
  stats->points = static_cast<int>(w.local_points.size());
  if (stats->local_keyframes == 0) return problem;
  for (const MapPoint* point : w.point_ptrs) {
    const int point_index = static_cast<int>(problem.points_world.size());
    problem.points_world.push_back(point->position_world);
    for (const auto& [kf_id, index] : point->observations) {
      const int pose = w.pose_index[kf_id];
      const Frame& frame = w.pose_keyframe[pose]->frame;
      const auto& k = frame.keypoints[index];
      problem.observations.push_back({pose, point_index, k.pt.x, k.pt.y,
                                      frame.u_right[index] >= 0 ? frame.u_right[index] : -1.0,
                                      std::sqrt(scales.inv_sigma2[k.octave])});
    }
  }
  stats->observations = static_cast<int>(problem.observations.size());
  return problem;
}

// Removes the observations of the window's points that fail the chi-square test (ORB-SLAM2's
// outlier handling) and updates the points left; returns how many failed.
int RemoveFailingObservations(const LocalWindow& w, const StereoCameraModel& camera,
                              const PyramidScales& scales, Map* map) {
  std::vector<std::pair<int64_t, int64_t>> to_erase;  // (point, keyframe)
  for (size_t i = 0; i < w.local_points.size(); ++i) {
    const MapPoint* point = w.point_ptrs[i];
    for (const auto& [kf_id, index] : point->observations) {
      bool stereo, behind;
      const double chi2 = KeyFrameObservationChi2(*w.pose_keyframe[w.pose_index[kf_id]], index,
                                                  point->position_world, camera, scales, &stereo, &behind);
      if (behind || chi2 > (stereo ? kChi2Stereo : kChi2Mono)) to_erase.push_back({w.local_points[i], kf_id});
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
  for (int64_t pid : w.local_points) {
    if (map->FindPoint(pid) != nullptr) map->UpdatePoint(pid, scales);
  }
  return static_cast<int>(to_erase.size());
}

}  // namespace

LocalBundleAdjustmentStats LocalBundleAdjust(int64_t keyframe_id, const StereoCameraModel& camera,
                                             const PyramidScales& scales, Map* map) {
  LocalBundleAdjustmentStats stats;
  const LocalWindow w = MakeLocalWindow(keyframe_id, map);
  BundleProblem problem = MakeProblem(w, scales, &stats);
  if (stats.local_keyframes == 0) return stats;
  SolveBundleAdjustment(camera, kMaxIterations, &problem);
  for (int64_t id : w.local_kfs) {
    const int pose = w.pose_index[id];
    if (w.is_free(id)) w.pose_keyframe[pose]->frame.T_camera_world = problem.T_camera_world[pose];
  }
  for (size_t i = 0; i < w.local_points.size(); ++i) w.point_ptrs[i]->position_world = problem.points_world[i];
  stats.removed_observations = RemoveFailingObservations(w, camera, scales, map);
  return stats;
}

}  // namespace uavrecon::slam
