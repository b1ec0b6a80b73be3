// Relocalisation when tracking is lost (ORB-SLAM V-C; ORB-SLAM2 uses the same): candidate
// keyframes are scored by descriptor matches between the frame and the keyframe's map points
// (brute force with a ratio test, standing in for the bag-of-words query), then the best
// candidates are tried with PnP RANSAC (cv::solvePnPRansac, EPnP), the pose is refined by
// motion-only BA and, if needed, more matches are searched by projection.
#ifndef UAVRECON_SIM_SLAM_RELOCALIZER_H_
#define UAVRECON_SIM_SLAM_RELOCALIZER_H_

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sim/slam/frame.h"
#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

// On success sets frame->T_camera_world and its map point matches (inliers only) and returns
// true; on failure leaves the frame without matches. Deterministic (fixed RANSAC seed).
// `candidates` restricts the keyframes tried (empty: every keyframe); ORB-SLAM2's tracking
// against the reference keyframe uses the same path with that one keyframe.
// `prior` (ours, not ORB-SLAM's): the camera centre is known to lie within radius_m of
// centre_world (last good pose plus the distance a vehicle can fly since). Repeated texture
// can otherwise make a far-away place look identical; poses outside it are rejected.
struct PositionPrior {
  Eigen::Vector3d centre_world;
  double radius_m;
};
bool Relocalize(const StereoCameraModel& camera, const PyramidScales& scales, Map* map,
                Frame* frame, const std::vector<int64_t>& candidates = {},
                const std::optional<PositionPrior>& prior = std::nullopt);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_RELOCALIZER_H_
