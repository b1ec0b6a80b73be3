// The dense model's part of MissionLoop (mission_loop.h): keyframes fused through the dense
// lane, the readers that drain it, the periodic dense planner map and scores, and the final
// model. Split from mission_loop.cc, which holds the loop itself.
#include <map>
#include <optional>
#include <utility>

#include "absl/strings/str_format.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/mission/mission_loop.h"
#include "sim/mission/stage_clock.h"

namespace uavrecon::mission::internal {
namespace {
namespace v1 = uavrecon::v1;
}  // namespace

void MissionLoop::FuseKeyFrame(const TrackedFrame& frame) {
  std::optional<cv::Mat> depth_m;
  if (depth_ahead_ && depth_ahead_->index == frame.index && depth_ahead_->depth_m.ok()) {
    depth_m = *std::move(depth_ahead_->depth_m);
  }
  depth_ahead_.reset();
  cv::Mat left, right;  // the pair, when the job must make the depth itself
  if (!depth_m) {
    const bool copy = dense_lane_->own_thread();
    left = copy ? frame.images->left.clone() : frame.images->left;
    right = copy ? frame.images->right.clone() : frame.images->right;
  }
  dense_lane_->Submit([this, timestamp_s = frame.slam.timestamp_s, left = std::move(left), right = std::move(right),
                       depth_m = std::move(depth_m), T_world_camera = frame.slam.T_world_camera]() mutable {
    const Clock::time_point start = Clock::now();
    // The pair is the camera's own CV_8UC1 size (and a depth made ahead is its StereoDepth),
    // and the pose is SLAM's valid estimate: the only things AddKeyFrame refuses.
    cv::Mat* whole_depth = occupancy_ != nullptr ? &keyframe_depth_m_ : nullptr;
    if (depth_m) {
      (void)dense_->AddKeyFrameDepth(timestamp_s, *std::move(depth_m), T_world_camera, whole_depth);
    } else {
      (void)dense_->AddKeyFrame(timestamp_s, left, right, T_world_camera, whole_depth);
    }
    // The depth map is the camera's size with depths >= 0 and the pose SLAM's valid estimate:
    // nothing InsertDepth refuses.
    if (occupancy_ != nullptr && !keyframe_depth_m_.empty()) {
      (void)occupancy_->InsertDepth(keyframe_depth_m_, T_world_camera);
    }
    dense_fusion_s_ += SecondsSince(start);
  });
}

void MissionLoop::DepthAhead(int64_t index, const camera::StereoFrame& images) {
  const Clock::time_point start = Clock::now();
  depth_ahead_ = DepthMadeAhead{index, dense_->StereoDepth(images.left, images.right)};
  depth_ahead_s_ += SecondsSince(start);
}

dense::DenseMapper& MissionLoop::FusedDense() {
  if (dense_lane_ != nullptr) dense_lane_->Drain();
  result_.stage_times.dense_s += dense_fusion_s_ + depth_ahead_s_;
  dense_fusion_s_ = 0;
  depth_ahead_s_ = 0;
  return *dense_;
}

const occupancy::OccupancyMap* MissionLoop::FusedOccupancy() {
  if (occupancy_ == nullptr) return nullptr;
  FusedDense();
  return occupancy_.get();
}

// The final dense model: fused again from the keyframes' final poses (by timestamp), then
// extracted and scored like the sparse map.
void MissionLoop::FinishDense() {
  if (dense_ == nullptr) return;
  dense::DenseMapper& dense = FusedDense();
  if (reason_ == v1::SLAM_LOST) {
    // SLAM lost the vehicle, so the poses its keyframes were fused at are not to be trusted
    // (on glass they were 0.3-0.5 m off before it said so, and the model's precision was
    // 0.67): no dense model, rather than a wrong one. The sparse map stays, as it always has.
    auto* log = events_.Begin(t_s_)->mutable_log();
    log->set_severity(v1::LogLine::WARNING);
    log->set_text(absl::StrFormat("dense model discarded (%d keyframes fused): SLAM lost track, its poses are "
                                  "not trusted", dense.keyframes()));
    events_.Send();
    return;
  }
  const Clock::time_point start = Clock::now();
  if (spec_.dense().refuse_at_end()) {
    std::map<double, Eigen::Isometry3d> final_poses;
    for (const auto& kf : slam_->KeyFrames()) final_poses[kf.timestamp_s] = kf.T_world_camera;
    dense.Refuse([&final_poses](double t_s) -> std::optional<Eigen::Isometry3d> {
      const auto it = final_poses.find(t_s);
      if (it == final_poses.end()) return std::nullopt;
      return it->second;
    });
  }
  dense::DenseSurface surface = dense.TakeSurface();  // the model is not read again
  result_.dense_cloud = std::move(surface.cloud);
  result_.dense_mesh = std::move(surface.mesh);
  result_.stage_times.dense_s += SecondsSince(start);
  v1::MissionSummary& summary = result_.summary;
  summary.set_dense_points(static_cast<int64_t>(result_.dense_cloud.points_m.size()));
  summary.set_mesh_triangles(static_cast<int64_t>(result_.dense_mesh.triangles.size()));
  summary.set_dense_keyframes(dense.keyframes());
  // A cancelled mission is not scored again, as the sparse map: its latest scores stand.
  const eval::SurfaceScores scores =
      final_state_ == v1::Mission::CANCELLED ? dense_scores_ : ScoreDenseCloud(result_.dense_cloud.points_m, {});
  summary.set_dense_recall(scores.recall);
  summary.set_dense_precision(scores.precision);
  summary.set_dense_f_score(scores.f_score);
}

eval::SurfaceScores MissionLoop::ScoreDenseCloud(const std::vector<Eigen::Vector3f>& points_m,
                                                 const std::function<bool()>& cancelled) {
  std::vector<Eigen::Vector3f> cropped;
  for (const auto& p : points_m) {
    if (InsideEvaluationCrop(p, spec_.planner())) cropped.push_back(p);
  }
  return metrics_->Evaluate(cropped, cancelled);
}

void MissionLoop::UpdateDenseScores(const std::function<bool()>& cancelled) {
  dense::DenseMapper& dense = FusedDense();  // before the clock: the fusion time is booked there
  const Clock::time_point start = Clock::now();
  const double period_s = spec_.dense().metrics_period_s();
  while (next_dense_scores_s_ <= t_s_) next_dense_scores_s_ += period_s;
  const eval::SurfaceScores scores = ScoreDenseCloud(dense.ExtractPoints(), cancelled);
  if (!cancelled || !cancelled()) dense_scores_ = scores;  // incomplete scores are not kept
  result_.stage_times.dense_s += SecondsSince(start);
}

void MissionLoop::RefreshDensePlannerMap() {
  if (t_s_ < next_dense_planner_map_s_) return;
  dense::DenseMapper& dense = FusedDense();  // before the clock: the fusion time is booked there
  const Clock::time_point start = Clock::now();
  while (next_dense_planner_map_s_ <= t_s_) next_dense_planner_map_s_ += spec_.planner().dense_map_period_s();
  const std::vector<Eigen::Vector3f> points_m = dense.ExtractPoints();
  dense_planner_map_.clear();
  dense_planner_map_.reserve(points_m.size());
  // Each surface sample counts once: the density planners' NoP counts become surface area.
  for (const Eigen::Vector3f& p : points_m) dense_planner_map_.push_back({p, 1});
  result_.stage_times.dense_s += SecondsSince(start);
}

}  // namespace uavrecon::mission::internal
