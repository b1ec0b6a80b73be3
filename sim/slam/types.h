// Small shared types of the stereo SLAM module: the camera model it is given, the ORB
// descriptor, the image pyramid's scale tables and the constants of ORB-SLAM2.
//
// sim/slam knows nothing of the world, the vehicle or ground truth (docs/architecture.md, "Dependency direction"): it sees
// rectified stereo grey images, their timestamps and this camera model only.
#ifndef UAVRECON_SIM_SLAM_TYPES_H_
#define UAVRECON_SIM_SLAM_TYPES_H_

#include <array>
#include <cstdint>
#include <vector>

#include "sim/geometry/stereo_camera_model.h"

namespace uavrecon::slam {

// The ideal rectified pinhole stereo pair SLAM is given (the renderer's own type).
using geometry::StereoCameraModel;

// 256-bit binary descriptor (rBRIEF), compared by Hamming distance.
using Descriptor = std::array<uint64_t, 4>;

inline int HammingDistance(const Descriptor& a, const Descriptor& b) {
  return __builtin_popcountll(a[0] ^ b[0]) + __builtin_popcountll(a[1] ^ b[1]) +
         __builtin_popcountll(a[2] ^ b[2]) + __builtin_popcountll(a[3] ^ b[3]);
}

// Scale of each pyramid level (level 0 = full resolution) and the measurement variance of a
// keypoint detected there (ORB-SLAM2 III-B: sigma = scale of the level, in pixels).
struct PyramidScales {
  std::vector<double> scale;        // scale_factor^level
  std::vector<double> inv_sigma2;   // 1 / scale^2
  double scale_factor = 1.2;
  double log_scale_factor = 0.0;

  int levels() const { return static_cast<int>(scale.size()); }
};

PyramidScales MakePyramidScales(int levels, double scale_factor);

// ORB-SLAM2 constants (paper and the reference notes).
inline constexpr int kDescriptorDistanceHigh = 100;  // accept a projection match
inline constexpr int kDescriptorDistanceLow = 50;    // accept a relocalisation match
inline constexpr double kChi2Mono = 5.991;           // 95%, 2 dof
inline constexpr double kChi2Stereo = 7.815;         // 95%, 3 dof
inline constexpr int kMinTrackedInliers = 30;        // tracking is lost below this
// Ours, after ORB-SLAM2 III-A (close stereo points constrain translation, far ones mostly
// rotation) and its "close points" figure of 100 (III-D): tracking is also lost when fewer
// than this many inliers are close stereo points (depth < max_depth_baselines x baseline).
// A pose held mainly by far or monocular points is not trusted. See docs/slam.md.
inline constexpr int kMinTrackedCloseInliers = 100;
// Issue 18: the close-inlier minimum does not apply while the inliers still fix the position
// to this standard deviation (PoseTranslationStd_m at 1 px noise). A view past an object (its
// narrow top at 3.7 m, far ground behind) kept 89-99 close inliers at 5.0-6.4 mm, 3-6 cm off;
// glass over gravel, where the pose follows horizon corners, had 94 close inliers at 8.2 mm
// (helix) and 9.4 mm (thesis method) on its first frame under 100, and more from there
// (docs/slam.md, "Looking past an object"): the bound sits between them.
// For the default camera (640 px across 80 deg); scaled by kReferenceFocalLength_px / fx for
// others (at 320x240, 14 mm: there the view past an object had 10.7 mm, glass 15.1 mm).
inline constexpr double kMaxTranslationStdWithFewCloseInliers_m = 0.007;
inline constexpr double kReferenceFocalLength_px = 381.36;

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_TYPES_H_
