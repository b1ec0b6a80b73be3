// Local bundle adjustment (ORB-SLAM2 III-B, ORB-SLAM VI-D): the poses of the current keyframe
// and its covisible keyframes plus every map point they see are refined together; keyframes
// that see those points but are not covisible enter as fixed poses, as does keyframe 0 (the
// anchor of the map in the world frame). Huber loss, then observations failing the
// chi-square test (5.991 / 7.815) are removed from the map.
#ifndef UAVRECON_SIM_SLAM_LOCAL_BUNDLE_ADJUSTER_H_
#define UAVRECON_SIM_SLAM_LOCAL_BUNDLE_ADJUSTER_H_

#include <cstdint>

#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

struct LocalBundleAdjustmentStats {
  int local_keyframes = 0;
  int fixed_keyframes = 0;
  int points = 0;
  int observations = 0;
  int removed_observations = 0;
};

// Single-threaded and deterministic: the problem is built from sorted ids and solved by
// bundle_adjustment.h.
LocalBundleAdjustmentStats LocalBundleAdjust(int64_t keyframe_id, const StereoCameraModel& camera,
                                             const PyramidScales& scales, Map* map);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_LOCAL_BUNDLE_ADJUSTER_H_
