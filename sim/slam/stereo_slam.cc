#include "sim/slam/stereo_slam.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <set>
#include <utility>

#include <opencv2/core/utility.hpp>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "sim/spec/validate.h"
#include "sim/slam/tracking.h"

namespace uavrecon::slam {

StereoSlam::StereoSlam(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StereoSlam::~StereoSlam() = default;

absl::StatusOr<std::unique_ptr<StereoSlam>> StereoSlam::Create(
    const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
    const Eigen::Isometry3d& T_world_camera_first) {
  return Create(spec, camera, T_world_camera_first, StereoSlamOptions{});
}

absl::StatusOr<std::unique_ptr<StereoSlam>> StereoSlam::Create(
    const uavrecon::v1::SlamSpec& spec, const StereoCameraModel& camera,
    const Eigen::Isometry3d& T_world_camera_first, const StereoSlamOptions& options) {
  if (camera.width_px <= 0 || camera.height_px <= 0 || camera.fx_px <= 0 || camera.fy_px <= 0 ||
      camera.baseline_m <= 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("camera model: size ", camera.width_px, "x", camera.height_px, ", fx ",
                     camera.fx_px, ", fy ", camera.fy_px, ", baseline_m ", camera.baseline_m,
                     " must all be positive"));
  }
  // The spec's rules for the SLAM section (sim/spec/section_rules.cc).
  if (absl::Status rules = spec::ValidateSlamSpec(spec); !rules.ok()) return rules;
  cv::setNumThreads(1);
  auto impl = std::make_unique<Impl>(spec, camera, T_world_camera_first, options);
  return std::unique_ptr<StereoSlam>(new StereoSlam(std::move(impl)));
}

FrameResult StereoSlam::Track(const cv::Mat& left, const cv::Mat& right, double timestamp_s) {
  return impl_->tracker.Track(left, right, timestamp_s);
}

const OrbExtractor& StereoSlam::extractor() const { return impl_->tracker.extractor(); }

FrameResult StereoSlam::TrackFeatures(OrbFeatures left, OrbFeatures right, double timestamp_s) {
  return impl_->tracker.TrackFeatures(std::move(left), std::move(right), timestamp_s);
}

std::vector<MapPointSnapshot> StereoSlam::MapPoints() const {
  std::vector<MapPointSnapshot> out;
  const Map& map = impl_->tracker.map();
  out.reserve(map.points().size());
  for (const auto& [id, p] : map.points()) {
    MapPointSnapshot s;
    s.id = id;
    s.origin = p.triangulated ? MapPointOrigin::kTriangulated : MapPointOrigin::kStereo;
    s.first_keyframe_id = p.first_keyframe_id;
    s.first_depth_m = p.first_depth_m;
    s.position_world_m = p.position_world;
    std::memcpy(s.descriptor.data(), p.descriptor.data(), 32);
    s.normal = p.normal;
    s.observing_keyframes = static_cast<int>(p.observations.size());
    s.found = p.found;
    s.visible = p.visible;
    out.push_back(s);
  }
  return out;
}

std::vector<KeyFrameSnapshot> StereoSlam::KeyFrames() const {
  std::vector<KeyFrameSnapshot> out;
  const Map& map = impl_->tracker.map();
  for (const auto& [id, kf] : map.keyframes()) {
    KeyFrameSnapshot s;
    s.id = id;
    s.timestamp_s = kf.frame.timestamp_s;
    s.T_world_camera = kf.frame.T_camera_world.inverse();
    for (int64_t pid : kf.frame.map_point_ids) {
      if (pid >= 0 && map.points().count(pid)) ++s.map_points;
    }
    out.push_back(s);
  }
  return out;
}

int StereoSlam::num_map_points() const {
  return static_cast<int>(impl_->tracker.map().points().size());
}
int StereoSlam::num_keyframes() const {
  return static_cast<int>(impl_->tracker.map().keyframes().size());
}
uavrecon::v1::TrackingState StereoSlam::state() const { return impl_->tracker.state(); }

double MaxTranslationStdWithFewCloseInliers_m(const StereoCameraModel& camera) {
  return kMaxTranslationStdWithFewCloseInliers_m * kReferenceFocalLength_px / camera.fx_px;
}

std::string DescribeTrackingLoss(const FrameResult& frame, double close_depth_m, double max_translation_std_m) {
  return absl::StrFormat(
      "%d tracked inliers (%d needed), %d of them closer than %.1f m (%d needed, or a position "
      "known to %.0f mm: it was %s); %d keypoints, %d with close stereo depth; %.0f%% of the view "
      "has no close stereo point (sky, ground beyond %.1f m, or untextured surface)",
      frame.tracked_inliers, kMinTrackedInliers, frame.close_inliers, close_depth_m, kMinTrackedCloseInliers,
      1000.0 * max_translation_std_m,
      std::isfinite(frame.translation_std_m) ? absl::StrFormat("%.1f mm", 1000.0 * frame.translation_std_m)
                                             : std::string("unknown"),
      frame.keypoints, frame.close_stereo_keypoints, 100.0 * frame.view_without_close_depth, close_depth_m);
}

}  // namespace uavrecon::slam
