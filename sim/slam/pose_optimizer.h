// Motion-only bundle adjustment of one frame (ORB-SLAM2 III-B): the frame's pose is refined
// against its matched map points (fixed) by Levenberg-Marquardt with a Huber loss, in 4
// rounds of at most 10 iterations; after each round every match is classified by the
// chi-square test (5.991 for monocular, 7.815 for stereo keypoints) and outliers are left out
// of the next round. The residuals are those of reprojection_error.h; ours is a small
// hand-written solver on the 6-DoF increment with analytic Jacobians and IRLS Huber weights
// (Ceres with automatic derivatives cost 14% of all tracking instructions, callgrind).
#ifndef UAVRECON_SIM_SLAM_POSE_OPTIMIZER_H_
#define UAVRECON_SIM_SLAM_POSE_OPTIMIZER_H_

#include "sim/slam/frame.h"
#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

// Refines frame->T_camera_world (from its current value) and sets frame->outlier for every
// matched keypoint. Returns the number of inliers. Single-threaded, deterministic.
int OptimizePose(const Map& map, const StereoCameraModel& camera, const PyramidScales& scales,
                 Frame* frame);

// How well the frame's inliers fix its position (issue 18): the largest standard deviation, in
// metres, of the camera centre under 1 px (level-scaled) keypoint noise, from the inverse of
// the Gauss-Newton information matrix of the inlier residuals at the current pose (the
// marginal of the translation, so what the rotation leaves uncertain counts too). Infinity
// when fewer than 3 inliers or the matrix is singular. Far points give small disparities and
// so weak depth: a view of sky and far ground has few inliers and a large value.
double PoseTranslationStd_m(const Map& map, const StereoCameraModel& camera, const PyramidScales& scales,
                            const Frame& frame);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_POSE_OPTIMIZER_H_
