// Stereo matching of ORB keypoints along the rows of a rectified pair (ORB-SLAM2 III-A).
//
// For each left keypoint, right keypoints within a row band of two level scales, within one
// pyramid level and inside the disparity range [0, fx] (depth >= one baseline) are compared
// by Hamming distance; the best match is refined to sub-pixel by SAD correlation of an 11x11
// patch on the keypoint's pyramid level with a parabola fit, and matches whose SAD exceeds
// 2.1 x the median are rejected (see the .cc for where the correlation runs). Depth = fx * baseline / disparity.
#ifndef UAVRECON_SIM_SLAM_STEREO_MATCHER_H_
#define UAVRECON_SIM_SLAM_STEREO_MATCHER_H_

#include <vector>

#include "sim/slam/orb_extractor.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

struct StereoMatches {
  // Per left keypoint: right-image u (level-0 px) and depth (m); -1 when unmatched.
  std::vector<double> u_right;
  std::vector<double> depth_m;
  int num_matched = 0;
};

// Pure function of its inputs; thread-safe.
StereoMatches MatchStereo(const OrbFeatures& left, const OrbFeatures& right,
                          const PyramidScales& scales, const StereoCameraModel& camera);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_STEREO_MATCHER_H_
