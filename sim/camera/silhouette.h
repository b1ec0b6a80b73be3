// The pixels the renderer's edge anti-aliasing re-renders (renderer.h, camera
// edge_samples_per_pixel): where the surface class (sky, ground, object) changes, the one
// sample per pixel leaves a staircase that stereo matching and ORB see as texture.
#ifndef UAVRECON_SIM_CAMERA_SILHOUETTE_H_
#define UAVRECON_SIM_CAMERA_SILHOUETTE_H_

#include <vector>

#include <opencv2/core.hpp>

namespace uavrecon::camera::internal {

// The side of the tiles SilhouettePixels orders its pixels by: a tile is one 16-ray packet.
constexpr int kSilhouetteTile = 4;

// The silhouette pixels of `surface_class` (CV_8UC1, not empty): those whose class differs
// from a 4-neighbour's, the image's end pixels counting as their own neighbours beyond the
// border. As y * cols + x, in kSilhouetteTile x kSilhouetteTile tiles taken row by row, and
// row-major within each tile, so that the samples of a packet are neighbours (coherent rays).
std::vector<int> SilhouettePixels(const cv::Mat& surface_class);

}  // namespace uavrecon::camera::internal

#endif  // UAVRECON_SIM_CAMERA_SILHOUETTE_H_
