#include "sim/slam/map.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "absl/container/inlined_vector.h"
#include "absl/strings/str_cat.h"

namespace uavrecon::slam {

KeyFrame& Map::AddKeyFrame(const Frame& frame) {
  const int64_t id = next_keyframe_id_++;
  KeyFrame& kf = keyframes_[id];
  keyframe_by_id_.resize(static_cast<size_t>(next_keyframe_id_), nullptr);
  keyframe_by_id_[id] = &kf;
  kf.id = id;
  kf.frame = frame;
  return kf;
}

MapPoint& Map::AddMapPoint(const Eigen::Vector3d& position_world, int64_t keyframe_id, int index,
                           const PyramidScales& scales) {
  const int64_t id = next_point_id_++;
  MapPoint& p = points_[id];
  point_by_id_.resize(static_cast<size_t>(next_point_id_), nullptr);
  point_by_id_[id] = &p;
  p.id = id;
  p.position_world = position_world;
  p.first_keyframe_id = keyframe_id;
  p.reference_keyframe_id = keyframe_id;
  KeyFrame& kf = keyframes_.at(keyframe_id);
  p.observations[keyframe_id] = index;
  kf.frame.map_point_ids[index] = id;
  p.first_depth_m = (kf.frame.T_camera_world * position_world).z();
  UpdatePoint(id, scales);
  return p;
}

void Map::AddObservation(int64_t point_id, int64_t keyframe_id, int index) {
  MapPoint* point = FindPoint(point_id);
  if (point == nullptr) throw std::out_of_range(absl::StrCat("no map point ", point_id));
  point->observations[keyframe_id] = index;
  keyframes_.at(keyframe_id).frame.map_point_ids[index] = point_id;
}

void Map::EraseObservation(int64_t point_id, int64_t keyframe_id) {
  MapPoint* point = FindPoint(point_id);
  if (point == nullptr) return;
  MapPoint& p = *point;
  auto obs = p.observations.find(keyframe_id);
  if (obs == p.observations.end()) return;
  auto kf = keyframes_.find(keyframe_id);
  if (kf != keyframes_.end()) kf->second.frame.map_point_ids[obs->second] = -1;
  p.observations.erase(obs);
  if (p.reference_keyframe_id == keyframe_id && !p.observations.empty()) {
    p.reference_keyframe_id = p.observations.begin()->first;
  }
  if (p.observations.size() < 2) EraseMapPoint(point_id);
}

void Map::EraseMapPoint(int64_t point_id) {
  auto it = points_.find(point_id);
  if (it == points_.end()) return;
  for (const auto& [kf_id, index] : it->second.observations) {
    auto kf = keyframes_.find(kf_id);
    if (kf != keyframes_.end() && kf->second.frame.map_point_ids[index] == point_id) {
      kf->second.frame.map_point_ids[index] = -1;
    }
  }
  point_by_id_[point_id] = nullptr;
  points_.erase(it);
}

void Map::EraseKeyFrame(int64_t keyframe_id) {
  auto it = keyframes_.find(keyframe_id);
  if (it == keyframes_.end()) return;
  const std::vector<int64_t> ids = it->second.frame.map_point_ids;
  for (int64_t pid : ids) {
    if (pid >= 0) EraseObservation(pid, keyframe_id);
  }
  for (const auto& [other, weight] : it->second.covisibility) {
    auto o = keyframes_.find(other);
    if (o != keyframes_.end()) o->second.covisibility.erase(keyframe_id);
  }
  keyframe_by_id_[keyframe_id] = nullptr;
  keyframes_.erase(keyframe_id);
}

void Map::UpdatePoint(int64_t point_id, const PyramidScales& scales) {
  MapPoint* point = FindPoint(point_id);
  if (point == nullptr) throw std::out_of_range(absl::StrCat("no map point ", point_id));
  MapPoint& p = *point;
  if (p.observations.empty()) return;
  // Distinctive descriptor: least median distance to the others (ORB-SLAM III-C). The
  // buffers live on the stack for up to 16 observations (most points have fewer): this runs
  // for every point of every local BA.
  absl::InlinedVector<const Descriptor*, 16> descriptors;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& [kf_id, index] : p.observations) {
    const Frame& f = KeyFrameAt(kf_id).frame;
    descriptors.push_back(&f.descriptors[index]);
    const Eigen::Vector3d ray = p.position_world - f.CameraCentre_world();
    normal += ray.normalized();
  }
  // The distances are symmetric with a zero diagonal, so each pair is computed once, and the
  // median is selected rather than sorted for (the same value: issue 20, the sorts were 1% of
  // a helix mission).
  const int n = static_cast<int>(descriptors.size());
  absl::InlinedVector<int, 256> pairwise(static_cast<size_t>(n) * n, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      pairwise[static_cast<size_t>(i) * n + j] = pairwise[static_cast<size_t>(j) * n + i] =
          HammingDistance(*descriptors[i], *descriptors[j]);
    }
  }
  int best = 0, best_median = 1 << 30;
  absl::InlinedVector<int, 16> distances(n);
  for (int i = 0; i < n; ++i) {
    std::copy_n(pairwise.begin() + static_cast<ptrdiff_t>(i) * n, n, distances.begin());
    std::nth_element(distances.begin(), distances.begin() + (n - 1) / 2, distances.end());
    const int median = distances[(n - 1) / 2];
    if (median < best_median) {
      best_median = median;
      best = i;
    }
  }
  p.descriptor = *descriptors[best];
  p.normal = normal.normalized();
  const Frame& ref = KeyFrameAt(p.reference_keyframe_id).frame;
  const int level = ref.keypoints[p.observations.at(p.reference_keyframe_id)].octave;
  const double distance = (p.position_world - ref.CameraCentre_world()).norm();
  p.max_distance_m = distance * scales.scale[level];
  p.min_distance_m = p.max_distance_m / scales.scale.back();
}

void Map::UpdateConnections(int64_t keyframe_id) {
  KeyFrame& kf = keyframes_.at(keyframe_id);
  SortedIdMap counts;  // in id order, as the loops and the tie below need
  for (int64_t pid : kf.frame.map_point_ids) {
    if (pid < 0) continue;
    const MapPoint* point = FindPoint(pid);
    if (point == nullptr) continue;
    for (const auto& [other, index] : point->observations) {
      if (other != keyframe_id) ++counts[other];
    }
  }
  for (const auto& [other, weight] : kf.covisibility) {
    if (!counts.count(other)) {
      auto o = keyframes_.find(other);
      if (o != keyframes_.end()) o->second.covisibility.erase(keyframe_id);
    }
  }
  kf.covisibility.clear();
  for (const auto& [other, weight] : counts) {
    if (weight < 15) continue;  // ORB-SLAM: edges need at least 15 shared points
    kf.covisibility[other] = weight;
    keyframes_.at(other).covisibility[keyframe_id] = weight;
  }
  if (kf.covisibility.empty() && !counts.empty()) {
    // Keep the strongest link so the graph stays connected.
    auto best = std::max_element(counts.begin(), counts.end(),
                                 [](const auto& a, const auto& b) { return a.second < b.second; });
    kf.covisibility[best->first] = best->second;
    keyframes_.at(best->first).covisibility[keyframe_id] = best->second;
  }
}

std::vector<int64_t> Map::BestCovisible(int64_t keyframe_id, int n) const {
  const KeyFrame& kf = keyframes_.at(keyframe_id);
  std::vector<std::pair<int, int64_t>> ranked;
  for (const auto& [other, weight] : kf.covisibility) ranked.push_back({-weight, other});
  std::sort(ranked.begin(), ranked.end());
  std::vector<int64_t> out;
  for (const auto& r : ranked) {
    if (static_cast<int>(out.size()) >= n) break;
    out.push_back(r.second);
  }
  return out;
}

int Map::TrackedPoints(int64_t keyframe_id, int min_observations) const {
  int count = 0;
  for (int64_t pid : keyframes_.at(keyframe_id).frame.map_point_ids) {
    if (pid < 0) continue;
    const MapPoint* point = FindPoint(pid);
    if (point != nullptr && static_cast<int>(point->observations.size()) >= min_observations) ++count;
  }
  return count;
}

const KeyFrame& Map::KeyFrameAt(int64_t keyframe_id) const {
  const KeyFrame* keyframe = FindKeyFrame(keyframe_id);
  if (keyframe == nullptr) throw std::out_of_range(absl::StrCat("no keyframe ", keyframe_id));
  return *keyframe;
}

int PredictLevel(const MapPoint& point, double distance_m, const PyramidScales& scales) {
  const double ratio = point.max_distance_m / distance_m;
  int level = static_cast<int>(std::ceil(std::log(ratio) / scales.log_scale_factor));
  return std::clamp(level, 0, scales.levels() - 1);
}

}  // namespace uavrecon::slam
