// Matching by projection (ORB-SLAM V-B, V-D; ORB-SLAM2 stereo variant): map points are
// projected with a pose guess and matched by Hamming distance to keypoints near the
// projection, at a pyramid level consistent with the point's distance; stereo keypoints must
// also agree in right-image u.
#ifndef UAVRECON_SIM_SLAM_PROJECTION_MATCHER_H_
#define UAVRECON_SIM_SLAM_PROJECTION_MATCHER_H_

#include <cstdint>
#include <vector>

#include "sim/slam/frame.h"
#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

// Matches the map points of `last` (inliers only) into `current` using current's pose guess.
// Search radius `radius_factor` x the scale of the last keypoint's level. Fills
// current->map_point_ids; returns the number of matches. Deterministic.
int SearchFromLastFrame(const Frame& last, const Map& map, const StereoCameraModel& camera,
                        const PyramidScales& scales, double radius_factor, Frame* current);

// Projects `point_ids` (not already matched in `frame`) into `frame`; points inside the
// frustum and scale range get `visible` incremented (when count_visible) and are matched with
// radius `radius_factor` x view-angle factor x level scale, a ratio test 0.8 between the two
// best candidates of the same level. Returns the number of new matches.
int SearchLocalPoints(const std::vector<int64_t>& point_ids, const StereoCameraModel& camera,
                      const PyramidScales& scales, double radius_factor, bool count_visible,
                      Map* map, Frame* frame);

// Pixel of a camera-frame point; false if behind the camera or outside the image.
bool ProjectToImage(const Eigen::Vector3d& p_camera, const StereoCameraModel& camera, double* u,
                    double* v);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_PROJECTION_MATCHER_H_
