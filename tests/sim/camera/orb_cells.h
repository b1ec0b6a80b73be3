// Texture richness as SLAM sees it, shared by the camera tests: ORB keypoints on the object in
// a rendered view, counted once per occupied 16x16-pixel cell so that clusters count once.
#ifndef UAVRECON_TESTS_SIM_CAMERA_ORB_CELLS_H_
#define UAVRECON_TESTS_SIM_CAMERA_ORB_CELLS_H_

#include <vector>

#include <opencv2/features2d.hpp>

#include "sim/camera/renderer.h"

namespace uavrecon::camera {

// Renders the left image of `renderer` from body pose `T_world_body` and counts the cells.
inline int OccupiedObjectOrbCells(StereoRenderer& renderer, const Eigen::Isometry3d& T_world_body) {
  RenderedView view;
  renderer.RenderView(T_world_body * renderer.T_body_camera(), false, 0, &view);
  auto orb = cv::ORB::create(1000, 1.2f, 8, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31, 20);
  std::vector<cv::KeyPoint> keypoints;
  orb->detect(view.image, keypoints);
  constexpr int kCell = 16;
  cv::Mat occupied = cv::Mat::zeros(view.image.rows / kCell + 1, view.image.cols / kCell + 1, CV_8U);
  for (const auto& kp : keypoints) {
    const int x = static_cast<int>(kp.pt.x), y = static_cast<int>(kp.pt.y);
    if (view.surface_class.at<uint8_t>(y, x) != static_cast<uint8_t>(SurfaceClass::kObject)) continue;
    occupied.at<uint8_t>(y / kCell, x / kCell) = 1;
  }
  return cv::countNonZero(occupied);
}

}  // namespace uavrecon::camera

#endif  // UAVRECON_TESTS_SIM_CAMERA_ORB_CELLS_H_
