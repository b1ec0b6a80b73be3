// Local mapping (ORB-SLAM2 III-D, ORB-SLAM VI): runs once per new keyframe, in the caller's
// thread: inserts the keyframe's tracked points as observations (VI-A), culls recent map
// points that tracking does not confirm (VI-B), triangulates new points with the covisible
// keyframes (VI-C, keyframe_triangulator.h), runs local bundle adjustment (VI-D) and culls
// redundant keyframes (VI-E).
#ifndef UAVRECON_SIM_SLAM_LOCAL_MAPPER_H_
#define UAVRECON_SIM_SLAM_LOCAL_MAPPER_H_

#include <cstdint>
#include <set>

#include "sim/slam/keyframe_triangulator.h"
#include "sim/slam/local_bundle_adjuster.h"
#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

struct LocalMappingStats {
  int culled_points = 0;
  int culled_keyframes = 0;
  TriangulationStats triangulation;
  LocalBundleAdjustmentStats bundle_adjustment;
  double bundle_adjustment_ms = 0;  // reporting only
};

// Not thread-safe; `map` must outlive the mapper.
class LocalMapper {
 public:
  // `triangulation.neighbours` <= 0 turns keyframe triangulation off.
  LocalMapper(Map* map, const StereoCameraModel& camera, const PyramidScales& scales,
              const TriangulationOptions& triangulation = {})
      : map_(map), camera_(camera), scales_(scales), triangulation_(triangulation) {}

  // `keyframe_id` was just added by tracking; `new_point_ids` are the points it created.
  LocalMappingStats ProcessKeyFrame(int64_t keyframe_id, const std::set<int64_t>& new_point_ids);

 private:
  int CullRecentPoints(int64_t keyframe_id);
  int CullRedundantKeyFrames(int64_t keyframe_id);

  Map* map_;
  StereoCameraModel camera_;
  PyramidScales scales_;
  TriangulationOptions triangulation_;
  std::set<int64_t> recent_points_;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_LOCAL_MAPPER_H_
