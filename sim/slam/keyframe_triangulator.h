// New map points by triangulation between a new keyframe and its covisible keyframes (ORB-SLAM
// T-RO 2015 section VI-C "New Map Point Creation", kept by ORB-SLAM2 for stereo, III-D).
//
// Contract: for every keypoint of the new keyframe that has no map point, matches are searched
// among the keypoints without a map point of its N best covisible keyframes (neighbours whose
// centre is closer than the stereo baseline are skipped, ORB-SLAM2). A match must lie within
// the chi-square (1 dof, 3.84 sigma^2 of the neighbour keypoint's level) band around the
// epipolar line given by the two known poses, have a Hamming distance <= 50 (ORB-SLAM's low
// threshold) and pass a 0.8 ratio test against the second best candidate on that line. Among
// the keypoint's matches in the neighbours the one with the widest ray parallax is
// triangulated (linear DLT on normalised coordinates) and accepted if
//   - the rays' cos parallax is in (0, 0.9998) and, where either keypoint has a stereo depth,
//     below the cos of that stereo parallax (the two views say more than the stereo pair),
//   - the point is in front of both cameras,
//   - the reprojection chi-square passes in both (5.991, 2 dof; 7.815 with the disparity of a
//     stereo keypoint, the weighting of reprojection_error.h),
//   - the distance ratio agrees with the level scale ratio within 1.5 x the scale factor.
// The keypoint's other matches that also pass the depth and chi-square tests become further
// observations (ours: ORB-SLAM finds them later by fusion); the point is refined by
// Gauss-Newton over all of them, re-tested, and kept only if at least `min_views` keyframes
// still agree (ours, see TriangulationOptions::min_views). Ours too: a point nearer than the
// stereo close depth needs a stereo keypoint among its views; without one it is most likely
// an occlusion corner seen by one camera of the pair, which slides with the viewpoint. On the
// helix this rule took the triangulated points' 95th-percentile error from 5.7 to 4.6 cm. Deterministic: keyframes by
// covisibility (ties by id), keypoints by index.
#ifndef UAVRECON_SIM_SLAM_KEYFRAME_TRIANGULATOR_H_
#define UAVRECON_SIM_SLAM_KEYFRAME_TRIANGULATOR_H_

#include <cstdint>
#include <vector>

#include "sim/slam/map.h"
#include "sim/slam/types.h"

namespace uavrecon::slam {

struct TriangulationOptions {
  // ORB-SLAM VI-C: the 10 best covisible keyframes (ORB-SLAM2 uses 10 for stereo too).
  int neighbours = 10;
  int max_descriptor_distance = kDescriptorDistanceLow;
  double ratio = 0.8;
  double max_cos_parallax = 0.9998;
  double scale_consistency = 1.5;  // x the pyramid scale factor
  // Ours: keyframes (the new one included) that must agree on a new point. Two views always
  // agree on a wrong match along the epipolar line; a third one rarely does. With 2 the
  // triangulated points' 95th-percentile error on the helix was 7.2 cm (2.8% > 10 cm).
  int min_views = 3;
  // New-keyframe keypoints with a stereo depth below this are left to tracking (0: none).
  double close_depth_m = 0;
};

struct TriangulationStats {
  int matches = 0;       // keypoint pairs that passed the epipolar and descriptor tests
  int created = 0;       // new map points
  int extra_observations = 0;
};

// Adds the new points to `map` (first keyframe = `keyframe_id`) and returns their ids.
std::vector<int64_t> TriangulateNewPoints(int64_t keyframe_id, const StereoCameraModel& camera,
                                          const PyramidScales& scales,
                                          const TriangulationOptions& options, Map* map,
                                          TriangulationStats* stats);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_KEYFRAME_TRIANGULATOR_H_
