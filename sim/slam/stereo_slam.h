// Stereo visual SLAM after ORB-SLAM2 (Mur-Artal and Tardos, IEEE T-RO 2017), written from the
// paper: ORB features on a pyramid, stereo matching along rectified rows, tracking with a
// constant-velocity model and the local map, pose-only optimisation, keyframes and map points
// by ORB-SLAM2's rules, local bundle adjustment (our own Schur-complement solver), culling,
// relocalisation by PnP RANSAC.
// No loop closing. The map is anchored by the known pose of the first frame, so it lives in
// the world frame.
//
// The facade takes rectified CV_8UC1 stereo pairs with timestamps and the camera model; it
// knows nothing of the world, the vehicle or ground truth.
//
// Threading: one StereoSlam is used from one thread at a time, except ExtractFeatures and
// extractor(), which are const and may be used on other threads at any time (a caller can
// extract the next pair's features while Track runs, or one image's levels on two threads). Local mapping runs inside Track() (the spec's `mapping_thread`
// must be false, which keeps the map bit-for-bit deterministic:
// the same frames give the same map and poses; TrackFeatures of ExtractFeatures' output gives
// exactly what Track gives). Stage timings are
// measured with std::chrono::steady_clock for reporting only; they never influence results.
#ifndef UAVRECON_SIM_SLAM_STEREO_SLAM_H_
#define UAVRECON_SIM_SLAM_STEREO_SLAM_H_

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "absl/status/statusor.h"
#include "sim/slam/orb_extractor.h"
#include "sim/slam/types.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::slam {

struct StageTimings {
  double orb_ms = 0;               // both images
  double stereo_ms = 0;
  double tracking_ms = 0;          // motion model + local map + pose optimisation (+ reloc)
  double local_mapping_ms = 0;     // keyframe insertion, culling and BA (0 without keyframe)
  double bundle_adjustment_ms = 0; // the local BA part of local mapping
};

struct FrameResult {
  int64_t frame_index = 0;  // counts Track() calls from 0
  double timestamp_s = 0;
  // NOT_INITIALIZED until the first frame with enough stereo points; OK; LOST (no pose);
  // RELOCALIZED on the frame where relocalisation recovered the pose.
  uavrecon::v1::TrackingState state = uavrecon::v1::NOT_INITIALIZED;
  // Valid (and meaningful) only when state is OK or RELOCALIZED.
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  int keypoints = 0;
  int stereo_keypoints = 0;
  int tracked_inliers = 0;
  // Of the tracked inliers, those with a stereo depth below the close depth (ORB-SLAM2 III-A,
  // slam.max_depth_baselines x baseline); tracking needs 100 (docs/slam.md).
  int close_inliers = 0;
  // Keypoints with a stereo depth below the close depth, tracked or not.
  int close_stereo_keypoints = 0;
  // Share of the image, in a grid of 8 x 6 cells, whose cells hold no close stereo keypoint:
  // sky, ground beyond the close depth, or surface without texture. What a lost frame saw.
  double view_without_close_depth = 0.0;
  // PoseTranslationStd_m of the tracked pose (pose_optimizer.h): how well the inliers fix the
  // position, metres at 1 px noise. Computed only for frames with fewer close inliers than
  // tracking's minimum (where it decides); infinity otherwise and when not tracked.
  double translation_std_m = std::numeric_limits<double>::infinity();
  bool keyframe_inserted = false;
  int num_map_points = 0;
  int num_keyframes = 0;
  StageTimings timings;

  bool pose_valid() const {
    return state == uavrecon::v1::OK || state == uavrecon::v1::RELOCALIZED;
  }
};

// How a map point was first made (ORB-SLAM2 III-D).
enum class MapPointOrigin {
  kStereo,        // one keyframe's close stereo keypoint
  kTriangulated,  // two keyframes' rays (ORB-SLAM VI-C)
};

struct MapPointSnapshot {
  int64_t id = 0;
  MapPointOrigin origin = MapPointOrigin::kStereo;
  int64_t first_keyframe_id = 0;  // the keyframe that created it (may have been culled since)
  double first_depth_m = 0;       // its depth in that keyframe when it was created
  Eigen::Vector3d position_world_m = Eigen::Vector3d::Zero();
  std::array<uint8_t, 32> descriptor{};  // rBRIEF bits, bit i in byte i / 8, LSB first
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // mean viewing direction (unit)
  int observing_keyframes = 0;
  int found = 0;
  int visible = 0;
};

struct KeyFrameSnapshot {
  int64_t id = 0;
  double timestamp_s = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  int map_points = 0;
};

// Choices of ours that the spec does not carry (for tests and experiments).
struct StereoSlamOptions {
  // New map points by triangulation with the covisible keyframes (ORB-SLAM VI-C).
  bool triangulate_with_keyframes = true;
};

class StereoSlam {
 public:
  // INVALID_ARGUMENT for a camera model that cannot work (non-positive size, focal length or
  // baseline) or a SLAM section that breaks the spec's rules (spec::ValidateSlamSpec, the same
  // FindSpecProblems applies). `T_world_camera_first` is the
  // left camera's pose at the first frame: it anchors the map in the world frame.
  // Calls cv::setNumThreads(1) (process-wide) so OpenCV runs single-threaded.
  static absl::StatusOr<std::unique_ptr<StereoSlam>> Create(
      const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
      const Eigen::Isometry3d& T_world_camera_first);
  static absl::StatusOr<std::unique_ptr<StereoSlam>> Create(
      const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
      const Eigen::Isometry3d& T_world_camera_first, const StereoSlamOptions& options);
  ~StereoSlam();

  // Processes the next rectified pair (CV_8UC1, the camera model's size). Timestamps must
  // increase; dropped frames are allowed (tracking then relocalises if it must).
  FrameResult Track(const cv::Mat& left, const cv::Mat& right, double timestamp_s);

  // Track in two parts: ORB features of each image with extractor() (const, thread-safe, no
  // effect on the map; in parts if need be, OrbExtractor::BeginExtraction), then the pair's
  // stereo matching, tracking and mapping. timings.orb_ms is 0 in the result of TrackFeatures
  // (the caller timed the extraction).
  const OrbExtractor& extractor() const;
  FrameResult TrackFeatures(OrbFeatures left, OrbFeatures right, double timestamp_s);

  // Snapshots of the current map, ordered by id.
  std::vector<MapPointSnapshot> MapPoints() const;
  std::vector<KeyFrameSnapshot> KeyFrames() const;
  int num_map_points() const;
  int num_keyframes() const;
  uavrecon::v1::TrackingState state() const;

 private:
  struct Impl;
  explicit StereoSlam(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// What a frame without a pose measured, for the SLAM_LOST message (issue 18): its tracked
// and close inliers against the thresholds tracking needs (docs/slam.md), its keypoints and
// close stereo keypoints, its position std against `max_translation_std_m`, and the share of
// the view with no close stereo point (sky, ground beyond `close_depth_m`, untextured
// surface). Names no texture: the cause is what was seen.
std::string DescribeTrackingLoss(const FrameResult& frame, double close_depth_m, double max_translation_std_m);

// The position std below which tracking accepts fewer than 100 close inliers, for `camera`
// (kMaxTranslationStdWithFewCloseInliers_m scaled by kReferenceFocalLength_px / fx).
double MaxTranslationStdWithFewCloseInliers_m(const StereoCameraModel& camera);

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_STEREO_SLAM_H_
