// The map: map points, keyframes and the covisibility graph (ORB-SLAM2 section II / ORB-SLAM
// III). Containers are ordered by id so every pass over the map is deterministic.
//
// Not thread-safe: the single-threaded pipeline owns it.
#ifndef UAVRECON_SIM_SLAM_MAP_H_
#define UAVRECON_SIM_SLAM_MAP_H_

#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "sim/slam/frame.h"
#include "sim/slam/sorted_id_map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

struct MapPoint {
  int64_t id = 0;
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();
  Descriptor descriptor{};               // the most distinctive of its observations
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // mean viewing direction (unit)
  SortedIdMap observations;              // keyframe id -> keypoint index
  int visible = 1;                       // frames whose frustum contained it
  int found = 1;                         // frames that matched it as an inlier
  int64_t first_keyframe_id = 0;
  int64_t reference_keyframe_id = 0;
  double min_distance_m = 0, max_distance_m = 0;  // scale-invariance range
  int64_t last_seen_frame_id = -1;  // last frame that matched it as an inlier
  bool triangulated = false;  // made from two keyframes' rays, not one stereo keypoint
  double first_depth_m = 0;   // depth in the keyframe that made it, at creation
};

struct KeyFrame {
  int64_t id = 0;
  Frame frame;  // keypoints, descriptors, stereo, pose, map point ids (outlier flags unused)
  SortedIdMap covisibility;  // other keyframe id -> shared map points
};

class Map {
 public:
  Map() = default;
  // Not copyable (the id indexes point into the containers' nodes); moves keep the nodes.
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;
  Map(Map&&) = default;
  Map& operator=(Map&&) = default;

  // Ordered by id. Points and keyframes are added and erased only through the methods below
  // (which keep the id indexes of FindPoint and FindKeyFrame); their fields may be changed
  // through these references.
  std::map<int64_t, MapPoint>& points() { return points_; }
  const std::map<int64_t, MapPoint>& points() const { return points_; }
  std::map<int64_t, KeyFrame>& keyframes() { return keyframes_; }
  const std::map<int64_t, KeyFrame>& keyframes() const { return keyframes_; }

  KeyFrame& AddKeyFrame(const Frame& frame);
  // A new point at `position_world` seen by keypoint `index` of keyframe `keyframe_id`.
  MapPoint& AddMapPoint(const Eigen::Vector3d& position_world, int64_t keyframe_id, int index,
                        const PyramidScales& scales);

  void AddObservation(int64_t point_id, int64_t keyframe_id, int index);
  // Removes one observation; a point left with fewer than 2 observations is erased.
  void EraseObservation(int64_t point_id, int64_t keyframe_id);
  void EraseMapPoint(int64_t point_id);
  void EraseKeyFrame(int64_t keyframe_id);

  // Recomputes the distinctive descriptor, mean normal and distance range of a point.
  void UpdatePoint(int64_t point_id, const PyramidScales& scales);
  // Recomputes keyframe `id`'s covisibility weights (and its neighbours' entries for it).
  void UpdateConnections(int64_t keyframe_id);
  // Up to `n` neighbours by descending weight (ties: ascending id).
  std::vector<int64_t> BestCovisible(int64_t keyframe_id, int n) const;

  // Map points of a keyframe that still exist.
  int TrackedPoints(int64_t keyframe_id, int min_observations) const;

  int64_t next_point_id() const { return next_point_id_; }

  // The point with id `point_id`, or nullptr when it was erased or never made (any id,
  // negative ones too): one array read where points().find walks a tree of ~20k nodes
  // (issue 20: on a whole helix mission this took the frame from 34.4 to 32.2 ms).
  const MapPoint* FindPoint(int64_t point_id) const {
    return point_id >= 0 && point_id < static_cast<int64_t>(point_by_id_.size()) ? point_by_id_[point_id] : nullptr;
  }
  MapPoint* FindPoint(int64_t point_id) {
    return const_cast<MapPoint*>(static_cast<const Map*>(this)->FindPoint(point_id));
  }
  // The same for keyframes; KeyFrameAt throws std::out_of_range for an id without one, as
  // keyframes().at does.
  const KeyFrame* FindKeyFrame(int64_t keyframe_id) const {
    return keyframe_id >= 0 && keyframe_id < static_cast<int64_t>(keyframe_by_id_.size())
               ? keyframe_by_id_[keyframe_id]
               : nullptr;
  }
  KeyFrame* FindKeyFrame(int64_t keyframe_id) {
    return const_cast<KeyFrame*>(static_cast<const Map*>(this)->FindKeyFrame(keyframe_id));
  }
  const KeyFrame& KeyFrameAt(int64_t keyframe_id) const;

 private:
  std::map<int64_t, MapPoint> points_;
  // Index = point id; the node of points_ (std::map nodes never move), nullptr once erased.
  std::vector<MapPoint*> point_by_id_;
  std::vector<KeyFrame*> keyframe_by_id_;  // likewise for keyframes_
  std::map<int64_t, KeyFrame> keyframes_;
  int64_t next_point_id_ = 0;
  int64_t next_keyframe_id_ = 0;
};

// Pyramid level at which a point at `distance_m` should be seen, given its max distance.
int PredictLevel(const MapPoint& point, double distance_m, const PyramidScales& scales);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_MAP_H_
