#include "sim/slam/frame.h"

#include <algorithm>
#include <cmath>

namespace uavrecon::slam {

KeypointGrid::KeypointGrid(const std::vector<cv::KeyPoint>& keypoints, int width_px,
                           int height_px)
    : cols_((width_px + kCell_px - 1) / kCell_px), rows_((height_px + kCell_px - 1) / kCell_px) {
  cells_.resize(cols_ * rows_);
  for (int i = 0; i < static_cast<int>(keypoints.size()); ++i) {
    const int cx = std::clamp(static_cast<int>(keypoints[i].pt.x / kCell_px), 0, cols_ - 1);
    const int cy = std::clamp(static_cast<int>(keypoints[i].pt.y / kCell_px), 0, rows_ - 1);
    cells_[cy * cols_ + cx].push_back(i);
  }
}

std::vector<int> KeypointGrid::FeaturesInArea(const std::vector<cv::KeyPoint>& keypoints, double u,
                                              double v, double radius_px, int min_level,
                                              int max_level) const {
  std::vector<int> out;
  if (cols_ == 0) return out;
  const int x0 = std::max(0, static_cast<int>(std::floor((u - radius_px) / kCell_px)));
  const int x1 = std::min(cols_ - 1, static_cast<int>(std::floor((u + radius_px) / kCell_px)));
  const int y0 = std::max(0, static_cast<int>(std::floor((v - radius_px) / kCell_px)));
  const int y1 = std::min(rows_ - 1, static_cast<int>(std::floor((v + radius_px) / kCell_px)));
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (int i : cells_[cy * cols_ + cx]) {
        const auto& k = keypoints[i];
        if (k.octave < min_level || (max_level >= 0 && k.octave > max_level)) continue;
        if (std::abs(k.pt.x - u) > radius_px || std::abs(k.pt.y - v) > radius_px) continue;
        out.push_back(i);
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::Vector3d Frame::UnprojectStereo(int i, const StereoCameraModel& camera) const {
  const double z = depth_m[i];
  const Eigen::Vector3d p_camera((keypoints[i].pt.x - camera.cx_px) * z / camera.fx_px,
                                 (keypoints[i].pt.y - camera.cy_px) * z / camera.fy_px, z);
  return T_camera_world.inverse() * p_camera;
}

}  // namespace uavrecon::slam
