// Tracking thread of ORB-SLAM2 (III-A, III-D; ORB-SLAM V), run inline: builds the stereo
// frame, initialises the map from the first frame's stereo points, tracks with the
// constant-velocity model and the local map, relocalises when lost, decides keyframes and
// hands them to local mapping. Internal to sim/slam; use StereoSlam.
#ifndef UAVRECON_SIM_SLAM_TRACKING_H_
#define UAVRECON_SIM_SLAM_TRACKING_H_

#include <cstdint>
#include <optional>
#include <set>
#include <vector>

#include "sim/slam/frame.h"
#include "sim/slam/local_mapper.h"
#include "sim/slam/map.h"
#include "sim/slam/orb_extractor.h"
#include "sim/slam/relocalizer.h"
#include "sim/slam/stereo_slam.h"

namespace uavrecon::slam {

struct TrackingOptions {
  // ORB-SLAM2 III-A: a stereo point is "close" below this depth.
  double close_depth_m = 4.4;
  // Issue 18: fewer close inliers than kMinTrackedCloseInliers are accepted while the position
  // std is at most this: kMaxTranslationStdWithFewCloseInliers_m scaled by the reference focal
  // length over the camera's (the std is at 1 px noise, and a pixel's angle scales with 1/f).
  double max_translation_std_m = 0.007;
  // Minimum stereo points of the first frame to initialise the map (ORB-SLAM2 uses 500 with
  // 1200 features; we scale down with the textured share of our images).
  int min_initial_stereo_points = 150;
  // New keyframe when tracked inliers < this share of the reference keyframe's points.
  double keyframe_tracked_ratio = 0.9;
  // A keyframe at the latest after this many frames (ORB-SLAM2: the frame rate).
  int max_frames_between_keyframes = 10;
  // Frames after a keyframe during which local mapping counts as busy (see NeedNewKeyFrame).
  int mapping_busy_frames = 3;
};

// Builds a Frame (features, stereo, grid) from a rectified pair. Reports ORB and stereo times.
Frame BuildStereoFrame(const OrbExtractor& extractor, const StereoCameraModel& camera,
                       const cv::Mat& left, const cv::Mat& right, double timestamp_s,
                       int64_t frame_id, StageTimings* timings);
// The same from features already extracted from the pair; reports the stereo time.
Frame BuildStereoFrame(const OrbExtractor& extractor, const StereoCameraModel& camera,
                       OrbFeatures left, OrbFeatures right, double timestamp_s, int64_t frame_id,
                       StageTimings* timings);

class Tracker {
 public:
  Tracker(const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
          const Eigen::Isometry3d& T_world_camera_first, const StereoSlamOptions& options);

  FrameResult Track(const cv::Mat& left, const cv::Mat& right, double timestamp_s);
  FrameResult TrackFeatures(OrbFeatures left, OrbFeatures right, double timestamp_s);
  const OrbExtractor& extractor() const { return extractor_; }

  const Map& map() const { return map_; }
  uavrecon::v1::TrackingState state() const { return state_; }

 private:
  bool Initialize(Frame* frame);
  bool TrackWithMotionModel(Frame* frame, int steps);
  // Returns the number of inliers after matching the local map.
  int TrackLocalMap(Frame* frame, double radius_factor);
  void UpdateLocalMap(const Frame& frame);
  bool NeedNewKeyFrame(const Frame& frame, int inliers) const;
  void CreateKeyFrame(Frame* frame, FrameResult* result);
  void DropOutliers(Frame* frame) const;
  // Matched keypoints (outliers dropped) with a stereo depth below the close depth.
  int CloseInliers(const Frame& frame) const;
  // Fills the close stereo keypoints and the share of the view without them.
  void DescribeView(const Frame& frame, FrameResult* result) const;
  // Where the camera can be at `timestamp_s`: the last good pose plus a bounded flight.
  std::optional<PositionPrior> PriorFor(double timestamp_s) const;

  StereoCameraModel camera_;
  OrbExtractor extractor_;
  TrackingOptions options_;
  Eigen::Isometry3d T_camera_world_first_;
  Map map_;
  LocalMapper mapper_;

  uavrecon::v1::TrackingState state_ = uavrecon::v1::NOT_INITIALIZED;
  int64_t frame_count_ = 0;
  Frame last_frame_;
  std::optional<Eigen::Isometry3d> velocity_;  // T_current_last of the last step
  double last_dt_s_ = 0;                       // interval of the last regular step
  Eigen::Vector3d last_good_centre_ = Eigen::Vector3d::Zero();
  double last_good_time_s_ = -1;
  int64_t reference_keyframe_id_ = -1;
  int64_t last_keyframe_frame_id_ = -1;
  int64_t last_relocalization_frame_id_ = -1000;
  std::vector<int64_t> local_keyframes_;
  std::vector<int64_t> local_points_;
  // Per map point id: the UpdateLocalMap call that last listed it (ORB-SLAM2's
  // mnTrackReferenceForFrame), so the ~80k ids of the local keyframes are deduplicated with an
  // array read each instead of a set lookup.
  std::vector<int64_t> listed_in_update_;
  int64_t local_map_updates_ = 0;
  std::vector<int64_t> nearby_keyframes_;  // local keyframes found by proximity only
};

struct StereoSlam::Impl {
  Impl(const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
       const Eigen::Isometry3d& T_world_camera_first, const StereoSlamOptions& options)
      : tracker(spec, camera, T_world_camera_first, options) {}
  Tracker tracker;
};

}  // namespace uavrecon::slam

#endif  // UAVRECON_SIM_SLAM_TRACKING_H_
