#include "sim/slam/projection_matcher.h"

#include <algorithm>
#include <cmath>

#include "absl/container/flat_hash_set.h"

namespace uavrecon::slam {

bool ProjectToImage(const Eigen::Vector3d& p_camera, const StereoCameraModel& camera, double* u,
                    double* v) {
  if (p_camera.z() <= 0.0) return false;
  *u = camera.fx_px * p_camera.x() / p_camera.z() + camera.cx_px;
  *v = camera.fy_px * p_camera.y() / p_camera.z() + camera.cy_px;
  return *u >= 0 && *v >= 0 && *u <= camera.width_px - 1 && *v <= camera.height_px - 1;
}

int SearchFromLastFrame(const Frame& last, const Map& map, const StereoCameraModel& camera,
                        const PyramidScales& scales, double radius_factor, Frame* current) {
  absl::flat_hash_set<int64_t> already;  // membership only
  already.reserve(current->map_point_ids.size());
  for (int64_t id : current->map_point_ids) {
    if (id >= 0) already.insert(id);
  }
  int matches = 0;
  for (int i = 0; i < last.size(); ++i) {
    const int64_t pid = last.map_point_ids[i];
    if (pid < 0 || last.outlier[i] || already.count(pid)) continue;
    const MapPoint* point = map.FindPoint(pid);
    if (point == nullptr) continue;
    const Eigen::Vector3d pc = current->T_camera_world * point->position_world;
    double u, v;
    if (!ProjectToImage(pc, camera, &u, &v)) continue;
    const int level = last.keypoints[i].octave;
    const double radius = radius_factor * scales.scale[level];
    const std::vector<int> candidates = current->grid.FeaturesInArea(
        current->keypoints, u, v, radius, std::max(0, level - 1), level + 1);
    const double ur = u - camera.bf() / pc.z();
    int best_distance = kDescriptorDistanceHigh + 1, best = -1;
    for (int j : candidates) {
      if (current->map_point_ids[j] >= 0) continue;
      if (current->u_right[j] >= 0 && std::abs(ur - current->u_right[j]) > radius) continue;
      const int d = HammingDistance(point->descriptor, current->descriptors[j]);
      if (d < best_distance) {
        best_distance = d;
        best = j;
      }
    }
    if (best >= 0) {
      current->map_point_ids[best] = pid;
      already.insert(pid);
      ++matches;
    }
  }
  return matches;
}

int SearchLocalPoints(const std::vector<int64_t>& point_ids, const StereoCameraModel& camera,
                      const PyramidScales& scales, double radius_factor, bool count_visible,
                      Map* map, Frame* frame) {
  absl::flat_hash_set<int64_t> already;  // membership only
  already.reserve(frame->map_point_ids.size());
  for (int64_t id : frame->map_point_ids) {
    if (id >= 0) already.insert(id);
  }
  const Eigen::Vector3d centre = frame->CameraCentre_world();
  int matches = 0;
  for (int64_t pid : point_ids) {
    if (already.count(pid)) continue;
    MapPoint* point = map->FindPoint(pid);
    if (point == nullptr) continue;
    MapPoint& p = *point;
    const Eigen::Vector3d pc = frame->T_camera_world * p.position_world;
    double u, v;
    if (!ProjectToImage(pc, camera, &u, &v)) continue;
    const Eigen::Vector3d ray = p.position_world - centre;
    const double distance = ray.norm();
    if (distance < 0.8 * p.min_distance_m || distance > 1.2 * p.max_distance_m) continue;
    const double view_cos = ray.dot(p.normal) / distance;
    if (view_cos < 0.5) continue;
    const int level = PredictLevel(p, distance, scales);
    if (count_visible) ++p.visible;

    const double radius = radius_factor * (view_cos > 0.998 ? 2.5 : 4.0) * scales.scale[level];
    const std::vector<int> candidates =
        frame->grid.FeaturesInArea(frame->keypoints, u, v, radius, std::max(0, level - 1), level);
    const double ur = u - camera.bf() / pc.z();
    int best = -1, best_distance = 256, second_distance = 256, best_level = -1, second_level = -1;
    for (int j : candidates) {
      if (frame->map_point_ids[j] >= 0) continue;
      if (frame->u_right[j] >= 0 && std::abs(ur - frame->u_right[j]) > radius) continue;
      const int d = HammingDistance(p.descriptor, frame->descriptors[j]);
      if (d < best_distance) {
        second_distance = best_distance;
        second_level = best_level;
        best_distance = d;
        best_level = frame->keypoints[j].octave;
        best = j;
      } else if (d < second_distance) {
        second_distance = d;
        second_level = frame->keypoints[j].octave;
      }
    }
    if (best < 0 || best_distance > kDescriptorDistanceHigh) continue;
    if (best_level == second_level && best_distance > 0.8 * second_distance) continue;
    frame->map_point_ids[best] = pid;
    already.insert(pid);
    ++matches;
  }
  return matches;
}

}  // namespace uavrecon::slam
