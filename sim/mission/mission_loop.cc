#include "sim/mission/mission_loop.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "sim/eval/icp_fitness.h"
#include "sim/eval/trajectory_metrics.h"
#include "sim/geometry/angles.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/mission/result_files.h"
#include "sim/mission/stage_clock.h"
#include "sim/numerics/numerics_report.h"
#include "sim/planner/external_planner.h"
#include "sim/spec/validate.h"

namespace uavrecon::mission::internal {
namespace {

namespace v1 = uavrecon::v1;

void ToProto(const Eigen::Isometry3d& T, v1::Pose* pose) {
  const Eigen::Quaterniond q(T.linear());
  pose->mutable_position_m()->set_x(T.translation().x());
  pose->mutable_position_m()->set_y(T.translation().y());
  pose->mutable_position_m()->set_z(T.translation().z());
  pose->mutable_orientation()->set_x(q.x());
  pose->mutable_orientation()->set_y(q.y());
  pose->mutable_orientation()->set_z(q.z());
  pose->mutable_orientation()->set_w(q.w());
}

// The stage totals over `frames` camera frames, in milliseconds per frame.
v1::StageTimes PerFrame(const StageTimes& totals, int64_t frames) {
  v1::StageTimes per_frame;
  per_frame.set_camera_frames(frames);
  const double ms = frames > 0 ? 1e3 / static_cast<double>(frames) : 0.0;
  per_frame.set_render_ms(totals.render_s * ms);
  per_frame.set_orb_ms(totals.orb_s * ms);
  per_frame.set_stereo_ms(totals.stereo_s * ms);
  per_frame.set_tracking_ms(totals.tracking_s * ms);
  per_frame.set_local_mapping_ms(totals.local_mapping_s * ms);
  per_frame.set_bundle_adjustment_ms(totals.bundle_adjustment_s * ms);
  per_frame.set_planner_ms(totals.planner_s * ms);
  per_frame.set_eval_ms(totals.eval_s * ms);
  per_frame.set_physics_ms(totals.physics_s * ms);
  per_frame.set_total_ms(totals.total_s * ms);
  per_frame.set_dense_ms(totals.dense_s * ms);
  return per_frame;
}

int64_t PeakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<int64_t>(usage.ru_maxrss) * 1024;
}

// The vehicle's obstacle: the analytic object, or the mesh's triangles for MESH.
vehicle::ObstacleShape Obstacle(const v1::MissionSpec& spec, const world::Scene& scene) {
  vehicle::ObstacleShape obstacle = vehicle::ObstacleFromObjectSpec(spec.scene().object());
  if (obstacle.kind == vehicle::ObstacleShape::Kind::kMesh) {
    const auto& mesh = scene.object_mesh();
    obstacle.vertices = mesh.vertices;
    for (const auto& t : mesh.triangles) {
      obstacle.triangle_indices.insert(obstacle.triangle_indices.end(), t.begin(), t.end());
    }
  }
  return obstacle;
}

}  // namespace

v1::MissionEvent* EventSink::Begin(double sim_time_s) {
  event_.Clear();
  event_.set_sequence(++sequence_);
  event_.set_sim_time_s(sim_time_s);
  return &event_;
}

void EventSink::Send() {
  if (observer_ != nullptr) observer_->OnEvent(event_);
}

void EventSink::State(double sim_time_s, v1::Mission::State state, v1::FlightPhase phase,
                      const std::string& reason) {
  auto* change = Begin(sim_time_s)->mutable_state_change();
  change->set_state(state);
  change->set_phase(phase);
  change->set_reason(reason);
  Send();
}

absl::StatusOr<std::unique_ptr<MissionLoop>> MissionLoop::Create(const v1::MissionSpec& spec,
                                                                 const RunOptions& options,
                                                                 MissionObserver* observer,
                                                                 const CancelToken* cancel) {
  std::unique_ptr<MissionLoop> loop(new MissionLoop(spec, options, observer));
  if (absl::Status built = loop->Build(cancel); !built.ok()) return built;
  return loop;
}

namespace {

// CANCELLED naming the set-up stage the cancellation was seen after, or OK.
absl::Status CancelledAfter(const CancelToken* cancel, const char* stage) {
  if (cancel == nullptr || !cancel->cancelled()) return absl::OkStatus();
  return absl::CancelledError(absl::StrCat("cancelled during set-up, after ", stage));
}

}  // namespace

MissionLoop::MissionLoop(const v1::MissionSpec& spec, const RunOptions& options, MissionObserver* observer)
    : spec_(spec), options_(options), observer_(observer), events_(observer) {}

absl::Status MissionLoop::Build(const CancelToken* cancel) {
  // The costly stages are the scene (mesh load, BVH), the ground truth (sampling) and the
  // known-model baseline's plan (ray casting); a cancel is honoured between stages, whose cost
  // admission bounds (sim/spec/cost.h), while the ground truth is sampled (seconds at the
  // sample limit) and while the plan ray casts.
  if (absl::Status s = CancelledAfter(cancel, "none of its stages"); !s.ok()) return s;
  auto scene = world::Scene::Create(spec_.scene(), spec_.seed(), options_.base_dir);
  if (!scene.ok()) return scene.status();
  scene_ = std::move(*scene);
  if (absl::Status s = CancelledAfter(cancel, "building the scene"); !s.ok()) return s;
  auto vehicle = vehicle::Hexarotor::Create(spec_.vehicle(), Obstacle(spec_, *scene_), spec_.seed());
  if (!vehicle.ok()) return vehicle.status();
  vehicle_ = std::move(*vehicle);
  auto renderer = camera::StereoRenderer::Create(spec_.camera(), scene_.get(), spec_.seed());
  if (!renderer.ok()) return renderer.status();
  renderer_ = std::move(*renderer);
  const vehicle::VehicleState start = vehicle_->state();
  // The map is anchored at the known take-off pose (docs/architecture.md).
  auto slam = slam::StereoSlam::Create(spec_.slam(), renderer_->intrinsics(),
                                       start.T_world_body() * renderer_->T_body_camera());
  if (!slam.ok()) return slam.status();
  slam_ = std::move(*slam);
  if (spec_.dense().enabled()) {
    // The model is built where the map is scored and planned on: the planner's crop box.
    dense::FusionRegion region;
    region.radius_m = spec_.planner().polar_radius_m() - spec_.planner().crop_box().radial_margin_m();
    region.min_z_m = spec_.planner().crop_box().min_z_m();
    region.max_z_m = spec_.planner().crop_box().max_z_m();
    auto dense = dense::DenseMapper::Create(spec_.dense(), renderer_->intrinsics(), region);
    if (!dense.ok()) return dense.status();
    dense_ = std::move(*dense);
  }
  if (spec_.planner().strategy() == v1::COVERAGE_NBV && dense_ != nullptr) {
    occupancy::OccupancyOptions options;
    options.resolution_m = spec_.planner().coverage().occupancy_resolution_m();
    options.pixel_step = spec_.planner().coverage().ray_pixel_step();
    options.max_range_m = spec_.dense().max_depth_m();
    auto occupancy = occupancy::OccupancyMap::Create(options, renderer_->intrinsics());
    if (!occupancy.ok()) return occupancy.status();
    occupancy_ = std::move(*occupancy);
  }
  planner::PlannerCamera planner_camera;
  const geometry::StereoCameraModel& intrinsics = renderer_->intrinsics();
  planner_camera.vertical_half_fov_rad = std::atan2(intrinsics.cy_px, intrinsics.fy_px);
  planner_camera.model = intrinsics;
  planner_camera.T_body_camera = renderer_->T_body_camera();
  planner_camera.close_range_m = spec_.slam().max_depth_baselines() * spec_.camera().baseline_m();
  const double start_yaw_rad = geometry::DegToRad(spec_.vehicle().start_pose().yaw_deg());
  // The ground truth before the planner: the known-model baseline (issue 24) plans its tour
  // from it, the samples the mission is scored on.
  world::SurfaceSamples truth = MissionGroundTruth(spec_, *scene_, cancel);
  if (absl::Status s = CancelledAfter(cancel, "sampling the ground truth"); !s.ok()) return s;
  if (spec_.planner().strategy() == v1::KNOWN_MODEL_COVERAGE) {
    if (absl::Status planned = PlanKnownModelTour(truth, planner_camera, start.position_m, start_yaw_rad, cancel);
        !planned.ok()) {
      return planned;
    }
  }
  const planner::ExternalSessionInfo external_session{options_.mission_name, spec_.seed(), spec_.camera(),
                                                      spec_.vehicle().collision_radius_m()};
  auto planner = planner::CreatePlanner(spec_.planner(), start.position_m, start_yaw_rad, 0.0, planner_camera,
                                        known_plan_.has_value() ? &known_plan_->tour : nullptr,
                                        options_.external_planner, &external_session);
  if (!planner.ok()) return planner.status();
  planner_ = std::move(*planner);
  if (absl::Status s = CancelledAfter(cancel, "making the vehicle, camera, SLAM and planner"); !s.ok()) return s;
  metrics_ = MissionSurfaceMetrics(spec_, *scene_, std::move(truth.points_m));
  if (!spec_.eval().reference_cloud_path().empty()) {
    auto reference = ReadPlyCloud(spec::ResolveSpecPath(options_.base_dir, spec_.eval().reference_cloud_path()));
    if (!reference.ok()) return reference.status();
    for (const auto& p : *reference) reference_cloud_.push_back(p.position_m);
  }
  return absl::OkStatus();
}

absl::Status MissionLoop::PlanKnownModelTour(const world::SurfaceSamples& truth,
                                              const planner::PlannerCamera& camera,
                                              const Eigen::Vector3d& start_position_m, double start_yaw_rad,
                                              const CancelToken* cancel) {
  const world::SurfaceSamples inside = CropSamplesForEvaluation(truth, spec_.planner());
  auto plan = known_model::PlanKnownModelCoverage(spec_, *scene_, inside.points_m, inside.normals, camera,
                                                  start_position_m, start_yaw_rad, CancelPoll(cancel));
  if (plan.status().code() == absl::StatusCode::kCancelled) {
    return absl::CancelledError("cancelled during set-up, while planning the known-model tour");
  }
  if (!plan.ok()) return plan.status();
  known_plan_ = std::move(*plan);
  return absl::OkStatus();
}

MissionResult MissionLoop::Run(const CancelToken* cancel) {
  wall_start_ = Clock::now();
  dt_s_ = 1.0 / spec_.vehicle().physics_rate_hz();
  steps_per_frame_ = std::llround(spec_.vehicle().physics_rate_hz() / spec_.camera().frame_rate_hz());
  steps_per_plan_ = std::max<int64_t>(1, std::llround(spec_.planner().update_period_s() / dt_s_));
  steps_per_metrics_ = std::max<int64_t>(1, std::llround(spec_.eval().metrics_period_s() / dt_s_));
  max_steps_ = std::llround(spec_.limits().max_sim_time_s() / dt_s_);
  phase_ = planner_->phase();
  estimated_body_position_m_ = vehicle_->state().position_m;
  T_camera_body_ = renderer_->T_body_camera().inverse();
  pipeline_ = std::make_unique<FramePipeline>(renderer_.get(), slam_.get(), options_.threads,
                                              options_.frame_sink, &result_.stage_times);
  dense_lane_ = std::make_unique<JobLane>(options_.threads == 2 && dense_ != nullptr);
  events_.State(0, v1::Mission::RUNNING, phase_, "mission started");
  for (int64_t step = 0;; ++step) {
    t_s_ = step * dt_s_;
    if (step % steps_per_frame_ == 0 && !OnCameraFrame(step, cancel)) break;
    if (step % steps_per_plan_ == 0 && step > 0 && !OnPlannerTick()) break;
    if (step % steps_per_metrics_ == 0 && step > 0 && !OnMetricsTick(cancel)) break;
    if (!OnLimits(step)) break;
    if (!OnPhysicsStep()) break;
  }
  // The frame still in flight when the mission ended (at a planner or metrics tick) is tracked
  // and applied; it cannot change how the mission ended. SLAM's state is final after this.
  Settle();
  return Summarise();
}

bool MissionLoop::OnCameraFrame(int64_t step, const CancelToken* cancel) {
  if (cancel != nullptr && cancel->cancelled()) {
    if (!Settle()) return false;
    End(v1::Mission::CANCELLED, v1::CANCELLED_BY_USER, "cancelled");
    return false;
  }
  // A planner tick before the next frame reads the map as it is now, after the previous frame:
  // taken while SLAM is idle, so the tick need not wait for this frame's tracking.
  const bool plan_before_next_frame = (step + steps_per_frame_ - 1) / steps_per_plan_ > (step - 1) / steps_per_plan_;
  const SlamIdle copy_map = [this, plan_before_next_frame] {
    if (!plan_before_next_frame) return;
    const Clock::time_point start = Clock::now();
    map_for_planner_.clear();
    for (const auto& point : slam_->MapPoints()) {
      map_for_planner_.push_back({point.position_world_m.cast<float>(), point.observing_keyframes});
    }
    result_.stage_times.planner_s += SecondsSince(start);
  };
  const WhileSlamBusy depth_ahead = [this](int64_t index, const camera::StereoFrame& images) {
    if (dense_ != nullptr && dense_lane_->own_thread()) DepthAhead(index, images);
  };
  return pipeline_->Process(vehicle_->state(), t_s_, frame_index_++, apply_frame_, copy_map, depth_ahead);
}

bool MissionLoop::OnPlannerTick() {
  const occupancy::OccupancyMap* fused_occupancy = FusedOccupancy();  // COVERAGE_NBV only
  const Clock::time_point start = Clock::now();
  planner_map_ = map_for_planner_;
  if (spec_.planner().map_source() == v1::DENSE) {
    RefreshDensePlannerMap();
    const Clock::time_point planning = Clock::now();
    planner_->Update({t_s_, dense_planner_map_, estimated_body_position_m_, fused_occupancy, tracked_.state});
    result_.stage_times.planner_s += SecondsSince(planning);
  } else {
    planner_->Update({t_s_, planner_map_, estimated_body_position_m_, fused_occupancy, tracked_.state});
    result_.stage_times.planner_s += SecondsSince(start);
  }
  if (auto plan = planner_->TakeNewPlan()) {
    *events_.Begin(t_s_)->mutable_nbv_plan() = *plan;
    events_.Send();
    result_.nbv_plans.push_back(std::move(*plan));
  }
  if (planner_->phase() != phase_) {
    phase_ = planner_->phase();
    events_.State(t_s_, v1::Mission::RUNNING, phase_, absl::StrCat("phase ", v1::FlightPhase_Name(phase_)));
  }
  if (!planner_->done()) return true;
  if (planner_->termination_reason() == v1::PLANNER_FAILED) {
    End(v1::Mission::FAILED, v1::PLANNER_FAILED, planner_->failure());
  } else {
    End(v1::Mission::SUCCEEDED, planner_->termination_reason(), "");
  }
  return false;
}

bool MissionLoop::OnMetricsTick(const CancelToken* cancel) {
  const Clock::time_point start = Clock::now();
  CropForEvaluation(planner_map_, spec_.planner(), &eval_cloud_);
  // A dense ground truth takes seconds to score against: a cancel may not wait for it.
  std::function<bool()> cancelled;
  if (cancel != nullptr) cancelled = [cancel] { return cancel->cancelled(); };
  const eval::SurfaceScores scores = metrics_->Evaluate(eval_cloud_, cancelled);
  if (cancel != nullptr && cancel->cancelled()) {  // the scores are incomplete: not reported
    result_.stage_times.eval_s += SecondsSince(start);
    End(v1::Mission::CANCELLED, v1::CANCELLED_BY_USER, "cancelled");
    return false;
  }
  result_.stage_times.eval_s += SecondsSince(start);
  if (dense_ != nullptr && spec_.dense().metrics_period_s() > 0 && t_s_ >= next_dense_scores_s_) {
    UpdateDenseScores(cancelled);
    if (cancel != nullptr && cancel->cancelled()) {
      End(v1::Mission::CANCELLED, v1::CANCELLED_BY_USER, "cancelled");
      return false;
    }
  }
  v1::MetricsSample sample = Sample(scores);
  sample.set_wall_time_s(WallSeconds());
  sample.set_real_time_factor(t_s_ / std::max(WallSeconds(), 1e-9));
  *events_.Begin(t_s_)->mutable_metrics() = sample;
  events_.Send();
  result_.metrics.push_back(std::move(sample));
  if (observer_ != nullptr && observer_->WantsMapSnapshots()) {
    snapshot_.clear();
    for (const planner::MapPoint& p : planner_map_) snapshot_.push_back({p.position_m, p.observations});
    observer_->OnMapSnapshot(snapshot_);
  }
  return true;
}

// The metrics sample of this tick, without its wall-clock fields. Reads the map as the last
// planner tick saw it.
v1::MetricsSample MissionLoop::Sample(const eval::SurfaceScores& scores) {
  const double ate_rmse_m = eval::AbsoluteTrajectoryError(ate_estimated_, ate_true_).rmse_raw_m;
  const vehicle::VehicleState state = vehicle_->state();
  v1::MetricsSample sample;
  sample.set_sim_time_s(t_s_);
  sample.set_map_points(static_cast<int64_t>(planner_map_.size()));
  sample.set_recall(scores.recall);
  sample.set_precision(scores.precision);
  sample.set_f_score(scores.f_score);
  sample.set_ate_rmse_m(ate_rmse_m);
  sample.set_path_length_m(state.path_length_m);
  sample.set_energy_j(state.energy_j);
  sample.set_phase(phase_);
  ToProto(state.T_world_body(), sample.mutable_true_pose());
  if (tracked_.pose_valid()) ToProto(tracked_.T_world_camera * T_camera_body_, sample.mutable_estimated_pose());
  sample.set_tracking_state(tracked_.state);
  sample.set_keyframes(tracked_.num_keyframes);
  sample.set_pending_nbvs(planner_->pending_nbvs());
  sample.set_dense_points(dense_scores_.points);
  sample.set_dense_recall(dense_scores_.recall);
  sample.set_dense_precision(dense_scores_.precision);
  sample.set_dense_f_score(dense_scores_.f_score);
  return sample;
}

bool MissionLoop::OnLimits(int64_t step) {
  if (step >= max_steps_) {
    if (!Settle()) return false;
    End(v1::Mission::SUCCEEDED, v1::MAX_SIM_TIME, "");
    return false;
  }
  if (step % steps_per_frame_ == 0 && WallSeconds() > spec_.limits().max_wall_time_s()) {
    if (!Settle()) return false;
    End(v1::Mission::FAILED, v1::MAX_WALL_TIME,
        absl::StrFormat("wall time limit of %.0f s reached at sim time %.1f s", spec_.limits().max_wall_time_s(), t_s_));
    return false;
  }
  return true;
}

bool MissionLoop::OnPhysicsStep() {
  const Clock::time_point start = Clock::now();
  vehicle_->Step(planner_->SetpointAt(t_s_));
  result_.stage_times.physics_s += SecondsSince(start);
  if (vehicle_->collisions().empty()) return true;
  if (!Settle()) return false;
  const auto& c = vehicle_->collisions().front();
  End(v1::Mission::FAILED, v1::COLLISION,
      absl::StrFormat("collision with the object at t = %.3f s at (%.3f, %.3f, %.3f) m", c.sim_time_s,
                      c.contact_point_m.x(), c.contact_point_m.y(), c.contact_point_m.z()));
  return false;
}

bool MissionLoop::ApplyFrame(const TrackedFrame& frame) {
  const slam::FrameResult& r = frame.slam;
  tracked_ = r;
  result_.true_trajectory.push_back({r.timestamp_s, frame.T_world_camera_true});
  if (r.pose_valid()) {
    if (dense_ != nullptr && r.keyframe_inserted && frame.images != nullptr) FuseKeyFrame(frame);
    without_pose_s_ = 0;
    result_.estimated_trajectory.push_back({r.timestamp_s, r.T_world_camera});
    estimated_body_position_m_ = (r.T_world_camera * T_camera_body_).translation();
    ate_estimated_.push_back(r.T_world_camera.translation());
    ate_true_.push_back(frame.T_world_camera_true.translation());
    return true;
  }
  if (frame.index == 0) return true;  // not initialised yet: no limit runs
  if (without_pose_s_ == 0) {
    first_without_pose_ = r;
    first_without_pose_z_m_ = frame.T_world_camera_true.translation().z();
  }
  without_pose_s_ += 1.0 / spec_.camera().frame_rate_hz();
  if (without_pose_s_ <= spec_.limits().max_slam_lost_s() || ended_) return true;
  // Issue 18: the message says what the frames measured, not a guess about the texture.
  const double close_depth_m = spec_.slam().max_depth_baselines() * spec_.camera().baseline_m();
  End(v1::Mission::FAILED, v1::SLAM_LOST,
      absl::StrFormat("SLAM had no pose for %.1f s (state %s) at t = %.1f s. The first frame without a pose "
                      "(t = %.1f s, camera at z = %.2f m) had %s",
                      without_pose_s_, v1::TrackingState_Name(r.state), r.timestamp_s,
                      first_without_pose_.timestamp_s, first_without_pose_z_m_,
                      slam::DescribeTrackingLoss(first_without_pose_, close_depth_m,
                                                 slam::MaxTranslationStdWithFewCloseInliers_m(
                                                     renderer_->intrinsics()))));
  t_s_ = r.timestamp_s;  // the mission ends at the frame that exceeded the limit
  return false;
}

bool MissionLoop::Settle() { return pipeline_->Settle(apply_frame_); }

void MissionLoop::End(v1::Mission::State state, v1::TerminationReason reason, std::string error) {
  ended_ = true;
  final_state_ = state;
  reason_ = reason;
  error_ = std::move(error);
}

double MissionLoop::WallSeconds() const { return SecondsSince(wall_start_); }

eval::SurfaceScores MissionLoop::LastScores() const {
  eval::SurfaceScores scores;
  scores.points = static_cast<int64_t>(eval_cloud_.size());
  if (result_.metrics.empty()) return scores;
  scores.recall = result_.metrics.back().recall();
  scores.precision = result_.metrics.back().precision();
  scores.f_score = result_.metrics.back().f_score();
  return scores;
}

MissionResult MissionLoop::Summarise() {
  FinishDense();
  for (const auto& point : slam_->MapPoints()) {
    result_.cloud.push_back({point.position_world_m.cast<float>(), point.observing_keyframes});
  }
  CropForEvaluation(result_.cloud, spec_.planner(), &eval_cloud_);
  const eval::SurfaceScores scores = final_state_ == v1::Mission::CANCELLED ? LastScores() : metrics_->Evaluate(eval_cloud_);
  const eval::AteResult ate = eval::AbsoluteTrajectoryError(ate_estimated_, ate_true_);
  const vehicle::VehicleState state = vehicle_->state();
  v1::MissionSummary& summary = result_.summary;
  summary.set_termination_reason(reason_);
  summary.set_sim_time_s(t_s_);
  summary.set_wall_time_s(WallSeconds());
  result_.stage_times.total_s = summary.wall_time_s();
  summary.set_real_time_factor(t_s_ / std::max(summary.wall_time_s(), 1e-9));
  summary.set_map_points(static_cast<int64_t>(result_.cloud.size()));
  summary.set_recall(scores.recall);
  summary.set_precision(scores.precision);
  summary.set_f_score(scores.f_score);
  // A discarded dense model (SLAM_LOST) reached no level, whatever it scored on the way.
  const bool has_dense = summary.dense_keyframes() > 0;
  auto time_to = [&](double share, bool dense) {
    if (dense && !has_dense) return -1.0;
    for (const auto& sample : result_.metrics) {
      if ((dense ? sample.dense_recall() : sample.recall()) >= share) return sample.sim_time_s();
    }
    return -1.0;
  };
  summary.set_time_to_recall_90_s(time_to(0.90, false));
  summary.set_time_to_recall_95_s(time_to(0.95, false));
  summary.set_time_to_recall_99_s(time_to(0.99, false));
  summary.set_time_to_dense_recall_90_s(time_to(0.90, true));
  summary.set_time_to_dense_recall_95_s(time_to(0.95, true));
  summary.set_time_to_dense_recall_99_s(time_to(0.99, true));
  if (known_plan_.has_value()) {
    summary.set_planner_knew_object(true);
    summary.set_planned_coverage(known_plan_->tour.planned_coverage);
  }
  if (const auto* external = dynamic_cast<const planner::ExternalPlanner*>(planner_.get())) {
    summary.set_external_planner_name(external->planner_name());
    summary.set_planner_done_reason(external->done_reason());
  }
  summary.set_ate_rmse_m(ate.rmse_raw_m);
  summary.set_ate_rmse_aligned_m(ate.rmse_aligned_m);
  summary.set_path_length_m(state.path_length_m);
  summary.set_energy_j(state.energy_j);
  int nbvs = 0;
  for (const auto& plan : result_.nbv_plans) nbvs += plan.views_size();
  summary.set_nbv_count(nbvs);
  for (const auto& c : vehicle_->collisions()) {
    auto* collision = summary.add_collisions();
    collision->set_sim_time_s(c.sim_time_s);
    collision->mutable_contact_point_m()->set_x(c.contact_point_m.x());
    collision->mutable_contact_point_m()->set_y(c.contact_point_m.y());
    collision->mutable_contact_point_m()->set_z(c.contact_point_m.z());
  }
  summary.set_keyframes(slam_->num_keyframes());
  summary.set_icp_fitness(-1.0);
  if (!reference_cloud_.empty() && eval_cloud_.size() >= 3) {
    auto icp = eval::CompareClouds(eval_cloud_, reference_cloud_, spec_.eval().icp_max_correspondence_m());
    if (icp.ok()) summary.set_icp_fitness(icp->fitness);
  }
  summary.set_peak_resident_bytes(PeakResidentBytes());
  *summary.mutable_stage_ms_per_frame() = PerFrame(result_.stage_times, frame_index_);
  *summary.mutable_numerics() = numerics::DescribeProcessNumerics();
  summary.mutable_numerics()->set_ray_kernels(scene_->ray_kernels());
  summary.set_message(error_.empty() ? absl::StrCat("ended: ", v1::TerminationReason_Name(reason_)) : error_);
  result_.state = final_state_;
  result_.error = error_;

  events_.State(t_s_, final_state_, phase_, summary.message());
  auto* completion = events_.Begin(t_s_)->mutable_completion();
  completion->set_state(final_state_);
  *completion->mutable_summary() = summary;
  completion->set_error(error_);
  events_.Send();
  return std::move(result_);
}

}  // namespace uavrecon::mission::internal
