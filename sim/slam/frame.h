// One stereo frame as tracking sees it: left keypoints with descriptors, their stereo
// right-u and depth, the map point each is matched to, and the camera pose (ORB-SLAM2 III-A:
// a keypoint with depth is a stereo keypoint (u_l, v_l, u_r), otherwise monocular (u_l, v_l)).
#ifndef UAVRECON_SIM_SLAM_FRAME_H_
#define UAVRECON_SIM_SLAM_FRAME_H_

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sim/slam/types.h"

namespace uavrecon::slam {

// Keypoint indices bucketed by image position, for radius searches.
class KeypointGrid {
 public:
  KeypointGrid() = default;
  KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, int width_px, int height_px);

  // Indices of keypoints within a square of half-side `radius_px` around (u, v) whose level
  // lies in [min_level, max_level] (max_level < 0: no upper bound). Ascending index order.
  std::vector<int> FeaturesInArea(const std::vector<cv::KeyPoint>& keypoints, double u, double v,
                                  double radius_px, int min_level, int max_level) const;

 private:
  static constexpr int kCell_px = 10;
  int cols_ = 0, rows_ = 0;
  std::vector<std::vector<int>> cells_;
};

struct Frame {
  int64_t id = 0;
  double timestamp_s = 0;
  std::vector<cv::KeyPoint> keypoints;
  std::vector<Descriptor> descriptors;
  std::vector<double> u_right;            // -1: monocular keypoint
  std::vector<double> depth_m;            // -1: monocular keypoint
  std::vector<int64_t> map_point_ids;     // -1: no map point
  std::vector<char> outlier;              // set by pose optimisation
  Eigen::Isometry3d T_camera_world = Eigen::Isometry3d::Identity();
  KeypointGrid grid;

  int size() const { return static_cast<int>(keypoints.size()); }
  Eigen::Vector3d CameraCentre_world() const { return T_camera_world.inverse().translation(); }
  // Back-projects stereo keypoint `i` into the world with the frame's pose.
  Eigen::Vector3d UnprojectStereo(int i, const StereoCameraModel& camera) const;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_FRAME_H_
