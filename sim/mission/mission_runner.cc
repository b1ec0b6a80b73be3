#include "sim/mission/mission_runner.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "sim/camera/renderer.h"
#include "sim/eval/icp_fitness.h"
#include "sim/eval/surface_metrics.h"
#include "sim/eval/trajectory_metrics.h"
#include "sim/geometry/angles.h"
#include "sim/geometry/pose.h"
#include "sim/mission/cloud_evaluation.h"
#include "sim/mission/result_files.h"
#include "sim/numerics/numerics_report.h"
#include "sim/planner/coverage_planner.h"
#include "sim/slam/stereo_slam.h"
#include "sim/spec/validate.h"
#include "sim/vehicle/hexarotor.h"
#include "sim/world/mesh_loader.h"
#include "sim/world/scene.h"

namespace uavrecon::mission {
namespace {

namespace v1 = uavrecon::v1;
using Clock = std::chrono::steady_clock;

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

int64_t PeakResidentBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<int64_t>(usage.ru_maxrss) * 1024;
}

Eigen::Isometry3d BodyPose(const vehicle::VehicleState& state) {
  Eigen::Isometry3d T_world_body = Eigen::Isometry3d::Identity();
  T_world_body.translation() = state.position_m;
  T_world_body.linear() = state.orientation.toRotationMatrix();
  return T_world_body;
}

class EventSink {
 public:
  explicit EventSink(MissionObserver* observer) : observer_(observer) {}
  v1::MissionEvent* Begin(double sim_time_s) {
    event_.Clear();
    event_.set_sequence(++sequence_);
    event_.set_sim_time_s(sim_time_s);
    return &event_;
  }
  void Send() {
    if (observer_ != nullptr) observer_->OnEvent(event_);
  }
  void Log(double t, v1::LogLine::Severity severity, const std::string& text) {
    auto* log = Begin(t)->mutable_log();
    log->set_severity(severity);
    log->set_text(text);
    Send();
  }
  void State(double t, v1::Mission::State state, v1::FlightPhase phase, const std::string& reason) {
    auto* change = Begin(t)->mutable_state_change();
    change->set_state(state);
    change->set_phase(phase);
    change->set_reason(reason);
    Send();
  }

 private:
  MissionObserver* observer_;
  v1::MissionEvent event_;
  int64_t sequence_ = 0;
};

struct Mission {
  std::unique_ptr<world::Scene> scene;
  std::unique_ptr<camera::StereoRenderer> renderer;
  std::unique_ptr<vehicle::Hexarotor> vehicle;
  std::unique_ptr<slam::StereoSlam> slam;
  std::unique_ptr<planner::CoveragePlanner> planner;
  std::unique_ptr<eval::SurfaceMetrics> metrics;
  std::vector<Eigen::Vector3f> reference_cloud;
};

absl::StatusOr<Mission> BuildMission(const v1::MissionSpec& spec, const RunOptions& options) {
  Mission m;
  auto scene = world::Scene::Create(spec.scene(), spec.seed(), options.base_dir);
  if (!scene.ok()) return scene.status();
  m.scene = std::move(*scene);

  vehicle::ObstacleShape obstacle = vehicle::ObstacleFromObjectSpec(spec.scene().object());
  if (obstacle.kind == vehicle::ObstacleShape::Kind::kMesh) {
    const auto& mesh = m.scene->object_mesh();
    obstacle.vertices = mesh.vertices;
    for (const auto& t : mesh.triangles) obstacle.triangle_indices.insert(obstacle.triangle_indices.end(), t.begin(), t.end());
  }
  auto vehicle = vehicle::Hexarotor::Create(spec.vehicle(), obstacle, spec.seed());
  if (!vehicle.ok()) return vehicle.status();
  m.vehicle = std::move(*vehicle);

  auto renderer = camera::StereoRenderer::Create(spec.camera(), m.scene.get(), spec.seed());
  if (!renderer.ok()) return renderer.status();
  m.renderer = std::move(*renderer);

  const auto& k = m.renderer->intrinsics();
  slam::StereoCameraModel model;
  model.width_px = k.width_px;
  model.height_px = k.height_px;
  model.fx_px = k.fx_px;
  model.fy_px = k.fy_px;
  model.cx_px = k.cx_px;
  model.cy_px = k.cy_px;
  model.baseline_m = k.baseline_m;
  const vehicle::VehicleState start = m.vehicle->state();
  // The map is anchored at the known take-off pose (ARCHITECTURE.md).
  auto slam = slam::StereoSlam::Create(spec.slam(), model, BodyPose(start) * m.renderer->T_body_camera());
  if (!slam.ok()) return slam.status();
  m.slam = std::move(*slam);

  auto planner = planner::CoveragePlanner::Create(
      spec.planner(), start.position_m, geometry::DegToRad(spec.vehicle().start_pose().yaw_deg()));
  if (!planner.ok()) return planner.status();
  m.planner = std::move(*planner);

  m.metrics = MissionSurfaceMetrics(spec, *m.scene, MissionGroundTruth(spec, *m.scene).points_m);

  if (!spec.eval().reference_cloud_path().empty()) {
    auto reference = ReadPlyCloud(spec::ResolveSpecPath(options.base_dir, spec.eval().reference_cloud_path()));
    if (!reference.ok()) return reference.status();
    for (const auto& p : *reference) m.reference_cloud.push_back(p.position_m);
  }
  return m;
}

}  // namespace

absl::StatusOr<MissionResult> RunMission(const v1::MissionSpec& spec, const RunOptions& options,
                                         MissionObserver* observer, const CancelToken* cancel) {
  spec::ValidationOptions validation;
  validation.base_dir = options.base_dir;
  validation.inspect_mesh = world::InspectMeshFile;
  if (absl::Status valid = spec::ValidateMissionSpec(spec, validation); !valid.ok()) return valid;
  if (options.threads != 1 && options.threads != 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("threads must be 1 or 2, got ", options.threads));
  }
  auto built = BuildMission(spec, options);
  if (!built.ok()) return built.status();
  Mission& m = *built;
  const Clock::time_point wall_start = Clock::now();
  auto wall_s = [&] { return std::chrono::duration<double>(Clock::now() - wall_start).count(); };

  EventSink events(observer);
  MissionResult result;
  const double dt = 1.0 / spec.vehicle().physics_rate_hz();
  const int64_t steps_per_frame = std::llround(spec.vehicle().physics_rate_hz() / spec.camera().frame_rate_hz());
  const int64_t steps_per_plan = std::max<int64_t>(1, std::llround(spec.planner().update_period_s() / dt));
  const int64_t steps_per_metrics = std::max<int64_t>(1, std::llround(spec.eval().metrics_period_s() / dt));
  const int64_t max_steps = std::llround(spec.limits().max_sim_time_s() / dt);

  v1::FlightPhase phase = m.planner->phase();
  events.State(0, v1::Mission::RUNNING, phase, "mission started");
  // Two buffers: with threads = 2, SLAM may still read frame k's images (the ORB pyramid's
  // level 0 shares them) while frame k+1 is rendered.
  camera::StereoFrame frames[2];
  int buffer = 0;
  slam::FrameResult tracked;
  Eigen::Vector3d estimated_body_position = m.vehicle->state().position_m;
  const Eigen::Isometry3d T_camera_body = m.renderer->T_body_camera().inverse();
  double without_pose_s = 0;
  std::vector<Eigen::Vector3d> ate_estimated, ate_true;
  std::vector<planner::MapPoint> planner_map;
  std::vector<Eigen::Vector3f> eval_cloud;
  std::vector<CloudPoint> snapshot;
  v1::TerminationReason reason = v1::TERMINATION_REASON_UNSPECIFIED;
  v1::Mission::State final_state = v1::Mission::SUCCEEDED;
  std::string error;
  int64_t frame_index = 0;
  double t = 0;
  StageTimes& times = result.stage_times;
  auto seconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };

  // SLAM's result for one frame, applied in frame order: trajectories, ATE pairs and the
  // SLAM-lost limit. False when the mission must fail (reason and error set).
  auto apply_tracking = [&](const slam::FrameResult& r, const Eigen::Isometry3d& T_world_camera_true,
                            int64_t index) {
    tracked = r;
    times.orb_s += r.timings.orb_ms * 1e-3;
    times.stereo_s += r.timings.stereo_ms * 1e-3;
    times.tracking_s += r.timings.tracking_ms * 1e-3;
    times.local_mapping_s += r.timings.local_mapping_ms * 1e-3;
    times.bundle_adjustment_s += r.timings.bundle_adjustment_ms * 1e-3;
    result.true_trajectory.push_back({r.timestamp_s, T_world_camera_true});
    if (r.pose_valid()) {
      without_pose_s = 0;
      result.estimated_trajectory.push_back({r.timestamp_s, r.T_world_camera});
      estimated_body_position = (r.T_world_camera * T_camera_body).translation();
      ate_estimated.push_back(r.T_world_camera.translation());
      ate_true.push_back(T_world_camera_true.translation());
    } else if (index > 0) {
      without_pose_s += 1.0 / spec.camera().frame_rate_hz();
      if (without_pose_s > spec.limits().max_slam_lost_s()) {
        final_state = v1::Mission::FAILED;
        reason = v1::SLAM_LOST;
        error = absl::StrFormat("SLAM had no pose for %.1f s (state %s) at t = %.1f s: the %s texture gives too few features to track",
                                without_pose_s, v1::TrackingState_Name(r.state), r.timestamp_s,
                                v1::TextureKind_Name(spec.scene().texture().kind()));
        return false;
      }
    }
    return true;
  };
  // threads = 2: the frame whose tracking runs on the helper thread.
  struct InFlight {
    std::future<slam::FrameResult> result;
    Eigen::Isometry3d T_world_camera_true;
    int64_t index = 0;
  };
  std::optional<InFlight> in_flight;
  // Waits for the frame in flight and applies it; false when the mission must fail.
  auto settle = [&]() {
    if (!in_flight) return true;
    const slam::FrameResult r = in_flight->result.get();
    const InFlight done = std::move(*in_flight);
    in_flight.reset();
    if (apply_tracking(r, done.T_world_camera_true, done.index)) return true;
    t = r.timestamp_s;  // the mission ends at the frame that exceeded the limit
    return false;
  };

  for (int64_t step = 0;; ++step) {
    t = step * dt;
    if (step % steps_per_frame == 0) {
      if (cancel != nullptr && cancel->cancelled()) {
        if (!settle()) break;
        final_state = v1::Mission::CANCELLED;
        reason = v1::CANCELLED_BY_USER;
        error = "cancelled";
        break;
      }
      const vehicle::VehicleState vehicle_state = m.vehicle->state();
      const Eigen::Isometry3d T_world_body = BodyPose(vehicle_state);
      camera::StereoFrame& frame = frames[buffer];
      const int64_t index = frame_index++;
      const Clock::time_point render_start = Clock::now();
      m.renderer->RenderStereo(T_world_body, t, index, false, &frame);
      times.render_s += seconds_since(render_start);
      const Eigen::Isometry3d T_world_camera_true = T_world_body * m.renderer->T_body_camera();
      if (options.threads == 1) {
        if (options.frame_sink) options.frame_sink(frame, vehicle_state, T_world_camera_true);
        if (!apply_tracking(m.slam->Track(frame.left, frame.right, t), T_world_camera_true, index)) break;
      } else {
        // The right image's features on the helper thread, the left's here, while the
        // previous frame's tracking may still run; then that frame is applied and this one
        // handed to the helper.
        auto right_features = std::async(std::launch::async, [&m, &frame] {
          const Clock::time_point start = Clock::now();
          slam::OrbFeatures features = m.slam->ExtractFeatures(frame.right);
          return std::make_pair(std::move(features), std::chrono::duration<double>(Clock::now() - start).count());
        });
        const Clock::time_point orb_start = Clock::now();
        slam::OrbFeatures left_features = m.slam->ExtractFeatures(frame.left);
        times.orb_s += seconds_since(orb_start);
        auto [features, right_s] = right_features.get();
        times.orb_s += right_s;
        if (!settle()) break;
        if (options.frame_sink) options.frame_sink(frame, vehicle_state, T_world_camera_true);
        in_flight = InFlight{
            std::async(std::launch::async,
                       [&m, l = std::move(left_features), r = std::move(features), t]() mutable {
                         return m.slam->TrackFeatures(std::move(l), std::move(r), t);
                       }),
            T_world_camera_true, index};
        buffer = 1 - buffer;
      }
    }

    if (step % steps_per_plan == 0 && step > 0) {
      if (!settle()) break;
      const Clock::time_point planner_start = Clock::now();
      planner_map.clear();
      for (const auto& point : m.slam->MapPoints()) {
        planner_map.push_back({point.position_world_m.cast<float>(), point.observing_keyframes});
      }
      m.planner->Update({t, planner_map, estimated_body_position});
      times.planner_s += seconds_since(planner_start);
      if (auto plan = m.planner->TakeNewPlan()) {
        *events.Begin(t)->mutable_nbv_plan() = *plan;
        events.Send();
        result.nbv_plans.push_back(std::move(*plan));
      }
      if (m.planner->phase() != phase) {
        phase = m.planner->phase();
        events.State(t, v1::Mission::RUNNING, phase, absl::StrCat("phase ", v1::FlightPhase_Name(phase)));
      }
      if (m.planner->done()) {
        reason = m.planner->termination_reason();
        break;
      }
    }

    if (step % steps_per_metrics == 0 && step > 0) {
      if (!settle()) break;
      const Clock::time_point eval_start = Clock::now();
      CropForEvaluation(planner_map, spec.planner(), &eval_cloud);
      const eval::SurfaceScores scores = m.metrics->Evaluate(eval_cloud);
      const double ate_rmse_m = eval::AbsoluteTrajectoryError(ate_estimated, ate_true).rmse_raw_m;
      times.eval_s += seconds_since(eval_start);
      const vehicle::VehicleState state = m.vehicle->state();
      v1::MetricsSample sample;
      sample.set_sim_time_s(t);
      sample.set_wall_time_s(wall_s());
      sample.set_map_points(static_cast<int64_t>(planner_map.size()));
      sample.set_recall(scores.recall);
      sample.set_precision(scores.precision);
      sample.set_f_score(scores.f_score);
      sample.set_ate_rmse_m(ate_rmse_m);
      sample.set_path_length_m(state.path_length_m);
      sample.set_energy_j(state.energy_j);
      sample.set_phase(phase);
      ToProto(BodyPose(state), sample.mutable_true_pose());
      if (tracked.pose_valid()) ToProto(tracked.T_world_camera * T_camera_body, sample.mutable_estimated_pose());
      sample.set_tracking_state(tracked.state);
      sample.set_real_time_factor(t / std::max(wall_s(), 1e-9));
      sample.set_keyframes(tracked.num_keyframes);
      sample.set_pending_nbvs(m.planner->pending_nbvs());
      *events.Begin(t)->mutable_metrics() = sample;
      events.Send();
      result.metrics.push_back(std::move(sample));
      if (observer != nullptr && observer->WantsMapSnapshots()) {
        snapshot.clear();
        for (const planner::MapPoint& p : planner_map) snapshot.push_back({p.position_m, p.observations});
        observer->OnMapSnapshot(snapshot);
      }
    }

    if (step >= max_steps) {
      if (!settle()) break;
      reason = v1::MAX_SIM_TIME;
      break;
    }
    if (step % steps_per_frame == 0 && wall_s() > spec.limits().max_wall_time_s()) {
      if (!settle()) break;
      final_state = v1::Mission::FAILED;
      reason = v1::MAX_WALL_TIME;
      error = absl::StrFormat("wall time limit of %.0f s reached at sim time %.1f s", spec.limits().max_wall_time_s(), t);
      break;
    }
    const Clock::time_point physics_start = Clock::now();
    m.vehicle->Step(m.planner->SetpointAt(t));
    times.physics_s += seconds_since(physics_start);
    if (!m.vehicle->collisions().empty()) {
      if (!settle()) break;
      const auto& c = m.vehicle->collisions().front();
      final_state = v1::Mission::FAILED;
      reason = v1::COLLISION;
      error = absl::StrFormat("collision with the object at t = %.3f s at (%.3f, %.3f, %.3f) m", c.sim_time_s,
                              c.contact_point_m.x(), c.contact_point_m.y(), c.contact_point_m.z());
      break;
    }
  }

  // What was built, whatever the ending (no frame is in flight after the loop: every break
  // settles it first).
  for (const auto& point : m.slam->MapPoints()) {
    result.cloud.push_back({point.position_world_m.cast<float>(), point.observing_keyframes});
  }
  CropForEvaluation(result.cloud, spec.planner(), &eval_cloud);
  const eval::SurfaceScores scores = m.metrics->Evaluate(eval_cloud);
  const eval::AteResult ate = eval::AbsoluteTrajectoryError(ate_estimated, ate_true);
  const vehicle::VehicleState state = m.vehicle->state();
  v1::MissionSummary& summary = result.summary;
  summary.set_termination_reason(reason);
  summary.set_sim_time_s(t);
  summary.set_wall_time_s(wall_s());
  times.total_s = summary.wall_time_s();
  summary.set_real_time_factor(t / std::max(summary.wall_time_s(), 1e-9));
  summary.set_map_points(static_cast<int64_t>(result.cloud.size()));
  summary.set_recall(scores.recall);
  summary.set_precision(scores.precision);
  summary.set_f_score(scores.f_score);
  auto time_to = [&](double share) {
    for (const auto& sample : result.metrics) if (sample.recall() >= share) return sample.sim_time_s();
    return -1.0;
  };
  summary.set_time_to_recall_90_s(time_to(0.90));
  summary.set_time_to_recall_95_s(time_to(0.95));
  summary.set_time_to_recall_99_s(time_to(0.99));
  summary.set_ate_rmse_m(ate.rmse_raw_m);
  summary.set_ate_rmse_aligned_m(ate.rmse_aligned_m);
  summary.set_path_length_m(state.path_length_m);
  summary.set_energy_j(state.energy_j);
  int nbvs = 0;
  for (const auto& plan : result.nbv_plans) nbvs += plan.views_size();
  summary.set_nbv_count(nbvs);
  for (const auto& c : m.vehicle->collisions()) {
    auto* collision = summary.add_collisions();
    collision->set_sim_time_s(c.sim_time_s);
    collision->mutable_contact_point_m()->set_x(c.contact_point_m.x());
    collision->mutable_contact_point_m()->set_y(c.contact_point_m.y());
    collision->mutable_contact_point_m()->set_z(c.contact_point_m.z());
  }
  summary.set_keyframes(m.slam->num_keyframes());
  summary.set_icp_fitness(-1.0);
  if (!m.reference_cloud.empty() && eval_cloud.size() >= 3) {
    auto icp = eval::CompareClouds(eval_cloud, m.reference_cloud, spec.eval().icp_max_correspondence_m());
    if (icp.ok()) summary.set_icp_fitness(icp->fitness);
  }
  summary.set_peak_resident_bytes(PeakResidentBytes());
  *summary.mutable_numerics() = numerics::DescribeProcessNumerics();
  summary.mutable_numerics()->set_ray_kernels(m.scene->ray_kernels());
  summary.set_message(error.empty() ? absl::StrCat("ended: ", v1::TerminationReason_Name(reason)) : error);
  result.state = final_state;
  result.error = error;

  events.State(t, final_state, phase, summary.message());
  auto* completion = events.Begin(t)->mutable_completion();
  completion->set_state(final_state);
  *completion->mutable_summary() = summary;
  completion->set_error(error);
  events.Send();
  return result;
}

}  // namespace uavrecon::mission
