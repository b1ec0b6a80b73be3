// Local mapping (ORB-SLAM2 III-D, ORB-SLAM VI): runs once per new keyframe, in the caller's
// thread: inserts the keyframe's tracked points as observations, culls recent map points
// that tracking does not confirm, runs local bundle adjustment and culls redundant keyframes.
#ifndef UAVRECON_SIM_SLAM_LOCAL_MAPPER_H_
#define UAVRECON_SIM_SLAM_LOCAL_MAPPER_H_

#include <cstdint>
#include <set>

#include "sim/slam/local_bundle_adjuster.h"
#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

struct LocalMappingStats {
  int culled_points = 0;
  int culled_keyframes = 0;
  LocalBundleAdjustmentStats bundle_adjustment;
  double bundle_adjustment_ms = 0;  // reporting only
};

// Not thread-safe; `map` must outlive the mapper.
class LocalMapper {
 public:
  LocalMapper(Map* map, const StereoCameraModel& camera, const PyramidScales& scales)
      : map_(map), camera_(camera), scales_(scales) {}

  // `keyframe_id` was just added by tracking; `new_point_ids` are the points it created.
  LocalMappingStats ProcessKeyFrame(int64_t keyframe_id, const std::set<int64_t>& new_point_ids);

 private:
  int CullRecentPoints(int64_t keyframe_id);
  int CullRedundantKeyFrames(int64_t keyframe_id);

  Map* map_;
  StereoCameraModel camera_;
  PyramidScales scales_;
  std::set<int64_t> recent_points_;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_LOCAL_MAPPER_H_
