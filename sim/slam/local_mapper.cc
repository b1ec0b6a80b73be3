#include "sim/slam/local_mapper.h"

#include <chrono>
#include <vector>

namespace uavrecon::slam {

LocalMappingStats LocalMapper::ProcessKeyFrame(int64_t keyframe_id,
                                               const std::set<int64_t>& new_point_ids) {
  LocalMappingStats stats;
  // ORB-SLAM VI-A: tracked points gain this keyframe as an observation.
  KeyFrame& kf = map_->keyframes().at(keyframe_id);
  for (int i = 0; i < kf.frame.size(); ++i) {
    const int64_t pid = kf.frame.map_point_ids[i];
    if (pid < 0) continue;
    const MapPoint* point = map_->FindPoint(pid);
    if (point == nullptr) {
      kf.frame.map_point_ids[i] = -1;
      continue;
    }
    if (!point->observations.count(keyframe_id)) {
      map_->AddObservation(pid, keyframe_id, i);
      map_->UpdatePoint(pid, scales_);
    }
  }
  recent_points_.insert(new_point_ids.begin(), new_point_ids.end());
  map_->UpdateConnections(keyframe_id);

  stats.culled_points = CullRecentPoints(keyframe_id);

  // ORB-SLAM VI-C: new points from the covisible keyframes; they start on probation.
  if (triangulation_.neighbours > 0 && map_->keyframes().size() > 1) {
    const std::vector<int64_t> triangulated = TriangulateNewPoints(
        keyframe_id, camera_, scales_, triangulation_, map_, &stats.triangulation);
    recent_points_.insert(triangulated.begin(), triangulated.end());
    if (!triangulated.empty()) map_->UpdateConnections(keyframe_id);
  }

  const auto start = std::chrono::steady_clock::now();
  if (map_->keyframes().size() > 1) {
    stats.bundle_adjustment = LocalBundleAdjust(keyframe_id, camera_, scales_, map_);
  }
  stats.bundle_adjustment_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  stats.culled_keyframes = CullRedundantKeyFrames(keyframe_id);
  return stats;
}

// ORB-SLAM VI-B: a recent point must be found in more than 25% of the frames that should see
// it, and once two keyframes have passed it must be seen by at least 3 keyframes; after three
// keyframes it leaves probation.
int LocalMapper::CullRecentPoints(int64_t keyframe_id) {
  int culled = 0;
  std::vector<int64_t> leave;
  for (int64_t pid : recent_points_) {
    const MapPoint* point = map_->FindPoint(pid);
    if (point == nullptr) {
      leave.push_back(pid);
      continue;
    }
    const MapPoint& p = *point;
    const double ratio = static_cast<double>(p.found) / p.visible;
    const int64_t age = keyframe_id - p.first_keyframe_id;
    if (ratio < 0.25 || (age >= 2 && p.observations.size() < 3)) {
      map_->EraseMapPoint(pid);
      leave.push_back(pid);
      ++culled;
    } else if (age >= 3) {
      leave.push_back(pid);
    }
  }
  for (int64_t pid : leave) recent_points_.erase(pid);
  return culled;
}

// ORB-SLAM VI-E: a keyframe whose points are 90% seen by at least three other keyframes at
// the same or a finer scale is redundant. Keyframe 0 anchors the map and is kept.
int LocalMapper::CullRedundantKeyFrames(int64_t keyframe_id) {
  int culled = 0;
  const std::vector<int64_t> neighbours = map_->BestCovisible(keyframe_id, 1 << 20);
  for (int64_t kf_id : neighbours) {
    if (kf_id == 0 || kf_id == keyframe_id) continue;
    auto kf_it = map_->keyframes().find(kf_id);
    if (kf_it == map_->keyframes().end()) continue;
    const Frame& f = kf_it->second.frame;
    int total = 0, redundant = 0;
    for (int i = 0; i < f.size(); ++i) {
      const int64_t pid = f.map_point_ids[i];
      if (pid < 0) continue;
      const MapPoint* point = map_->FindPoint(pid);
      if (point == nullptr) continue;
      ++total;
      if (point->observations.size() <= 3) continue;
      const int level = f.keypoints[i].octave;
      int seen = 0;
      for (const auto& [other, index] : point->observations) {
        if (other == kf_id) continue;
        if (map_->KeyFrameAt(other).frame.keypoints[index].octave <= level + 1) ++seen;
        if (seen >= 3) break;
      }
      if (seen >= 3) ++redundant;
    }
    if (total > 0 && redundant > 0.9 * total) {
      map_->EraseKeyFrame(kf_id);
      ++culled;
    }
  }
  // Connections of the survivors changed when keyframes went away.
  if (culled > 0) map_->UpdateConnections(keyframe_id);
  return culled;
}

}  // namespace uavrecon::slam
