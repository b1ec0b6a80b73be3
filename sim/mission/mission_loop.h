// The mission loop of RunMission (mission_runner.h) as a type: one object per mission, one
// method per thing the loop does. Internal to sim/mission; docs/architecture.md describes it.
//
//   Create     build the mission from the spec (scene, vehicle, camera, SLAM, planner, metrics)
//   Run        the fixed-step loop on the sim clock, then Summarise:
//     every camera period       OnCameraFrame   render the true pose, SLAM (FramePipeline)
//     every planner period      OnPlannerTick   the planner reads SLAM's map and pose
//     every metrics period      OnMetricsTick   metrics against ground truth, an event
//     every step                OnLimits        sim- and wall-time limits
//     every step                OnPhysicsStep   setpoint -> controller -> Bullet; collisions
//
// Each On... returns false when the mission has ended (End recorded how). SLAM's results are
// applied one frame late in both thread modes (FramePipeline), and the planner reads a copy of
// the map taken while SLAM is idle, so one and two threads give the same bytes and only the
// endings wait for the frame in flight.
#ifndef UAVRECON_SIM_MISSION_MISSION_LOOP_H_
#define UAVRECON_SIM_MISSION_MISSION_LOOP_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "sim/camera/renderer.h"
#include "sim/dense/dense_mapper.h"
#include "sim/eval/surface_metrics.h"
#include "sim/known_model/known_model_plan.h"
#include "sim/mission/frame_pipeline.h"
#include "sim/mission/job_lane.h"
#include "sim/occupancy/occupancy_map.h"
#include "sim/mission/mission_result.h"
#include "sim/mission/mission_runner.h"
#include "sim/planner/planner.h"
#include "sim/slam/stereo_slam.h"
#include "sim/vehicle/hexarotor.h"
#include "sim/world/scene.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::mission::internal {

// Numbers the mission's events from 1 and hands them to the observer (which may be null).
class EventSink {
 public:
  explicit EventSink(MissionObserver* observer) : observer_(observer) {}
  // A new event at `sim_time_s` to fill in, then Send().
  uavrecon::v1::MissionEvent* Begin(double sim_time_s);
  void Send();
  void State(double sim_time_s, uavrecon::v1::Mission::State state, uavrecon::v1::FlightPhase phase,
             const std::string& reason);

 private:
  MissionObserver* observer_;
  uavrecon::v1::MissionEvent event_;
  int64_t sequence_ = 0;
};

class MissionLoop {
 public:
  // Builds every part of the mission from a valid spec (RunMission validates first). NOT_FOUND
  // for a missing file, INVALID_ARGUMENT for what a part refuses, CANCELLED when `cancel`
  // (may be null) was seen set between two set-up stages. `observer` may be null.
  static absl::StatusOr<std::unique_ptr<MissionLoop>> Create(const uavrecon::v1::MissionSpec& spec,
                                                             const RunOptions& options,
                                                             MissionObserver* observer,
                                                             const CancelToken* cancel);
  MissionLoop(const MissionLoop&) = delete;
  MissionLoop& operator=(const MissionLoop&) = delete;

  // Flies the mission to its end and returns what was built. Call once. `cancel` may be null.
  MissionResult Run(const CancelToken* cancel);

 private:
  MissionLoop(const uavrecon::v1::MissionSpec& spec, const RunOptions& options, MissionObserver* observer);
  absl::Status Build(const CancelToken* cancel);

  bool OnCameraFrame(int64_t step, const CancelToken* cancel);
  bool OnPlannerTick();
  bool OnMetricsTick(const CancelToken* cancel);
  bool OnLimits(int64_t step);
  bool OnPhysicsStep();

  // SLAM's result for one frame, in frame order: trajectories, ATE pairs and the SLAM-lost
  // limit. False (and the mission ended) when SLAM has had no pose for too long.
  bool ApplyFrame(const TrackedFrame& frame);
  // Waits for the frame in flight and applies it; false when that ended the mission.
  bool Settle();
  // A new keyframe's stereo depth into the dense model (and COVERAGE_NBV's occupancy map), at
  // SLAM's pose of the frame, through dense_lane_: at once with one thread, beside the frame
  // pipeline with two (the pair copied, as the pipeline renders into its buffer again).
  // (With the pair's depth made ahead, when DepthAhead made it for this frame.)
  void FuseKeyFrame(const TrackedFrame& frame);
  // The pipeline's WhileSlamBusy with two threads and the dense model on: the pair's stereo
  // depth (DenseMapper::StereoDepth, a function of the pair alone) of frame `index`, made on
  // the calling thread while SLAM maps, for FuseKeyFrame should that frame be a keyframe.
  // The same depth the fusion job would make, so the same model; the job then only fuses it.
  void DepthAhead(int64_t index, const camera::StereoFrame& images);
  // The dense model (spec.dense on) and COVERAGE_NBV's occupancy map (null otherwise) with
  // every keyframe given to FuseKeyFrame in them: each waits for dense_lane_ and books the
  // fusion time. Everything but the fusion jobs reads the two through these.
  dense::DenseMapper& FusedDense();
  const occupancy::OccupancyMap* FusedOccupancy();
  // The dense model's final fusion, extraction and scores into result_ (Summarise).
  void FinishDense();
  // The dense model's points inside the crop box scored like the sparse map; `cancelled`
  // (may be empty) stops the scoring early (then the scores are incomplete).
  eval::SurfaceScores ScoreDenseCloud(const std::vector<Eigen::Vector3f>& points_m,
                                      const std::function<bool()>& cancelled);
  // Every dense.metrics_period_s (OnMetricsTick): the model extracted and scored into
  // dense_scores_, which the metrics samples carry until the next time.
  void UpdateDenseScores(const std::function<bool()>& cancelled);
  // With planner.map_source DENSE (OnPlannerTick): the dense model's points into
  // dense_planner_map_ when planner.dense_map_period_s has passed since the last time.
  void RefreshDensePlannerMap();
  // KNOWN_MODEL_COVERAGE (issue 24): the set cover of the ground-truth samples inside the crop
  // box, into known_plan_; CANCELLED (naming the stage) once `cancel` fires while it ray casts.
  absl::Status PlanKnownModelTour(const world::SurfaceSamples& truth, const planner::PlannerCamera& camera,
                                  const Eigen::Vector3d& start_position_m, double start_yaw_rad,
                                  const CancelToken* cancel);
  // The scores of the last metrics sample (zero before the first): a cancelled mission's
  // summary, which is not scored again (against a dense ground truth that takes seconds, and a
  // cancel must not wait for it).
  eval::SurfaceScores LastScores() const;
  void End(uavrecon::v1::Mission::State state, uavrecon::v1::TerminationReason reason, std::string error);
  double WallSeconds() const;
  uavrecon::v1::MetricsSample Sample(const eval::SurfaceScores& scores);
  // The summary, the final cloud and the closing events.
  MissionResult Summarise();

  const uavrecon::v1::MissionSpec spec_;
  const RunOptions options_;
  MissionObserver* const observer_;
  EventSink events_;

  // The mission's parts (Build), in the order they are made and the reverse of destruction.
  std::unique_ptr<world::Scene> scene_;
  std::unique_ptr<vehicle::Hexarotor> vehicle_;
  std::unique_ptr<camera::StereoRenderer> renderer_;
  std::unique_ptr<slam::StereoSlam> slam_;
  std::unique_ptr<dense::DenseMapper> dense_;  // null when spec.dense is off; read via FusedDense()
  // COVERAGE_NBV's occupancy map, fed with each fused keyframe's depth; null otherwise.
  std::unique_ptr<occupancy::OccupancyMap> occupancy_;  // read via FusedOccupancy()
  cv::Mat keyframe_depth_m_;  // the last fused keyframe's whole depth map (reused buffer)
  // Runs FuseKeyFrame's jobs, on a thread of its own with RunOptions::threads = 2; after
  // dense_, occupancy_ and keyframe_depth_m_, which its jobs write: destroyed before them.
  std::unique_ptr<JobLane> dense_lane_;
  double dense_fusion_s_ = 0;  // fusion time not yet booked (written by dense_lane_'s jobs)
  struct DepthMadeAhead {
    int64_t index = -1;  // the frame's
    absl::StatusOr<cv::Mat> depth_m;
  };
  std::optional<DepthMadeAhead> depth_ahead_;  // DepthAhead's last, until FuseKeyFrame takes it
  double depth_ahead_s_ = 0;  // DepthAhead's time not yet booked (the calling thread's)
  // KNOWN_MODEL_COVERAGE's plan, made from the true mesh before the planner; empty otherwise.
  std::optional<known_model::KnownModelPlan> known_plan_;
  std::unique_ptr<planner::Planner> planner_;
  std::unique_ptr<eval::SurfaceMetrics> metrics_;
  std::vector<Eigen::Vector3f> reference_cloud_;
  std::unique_ptr<FramePipeline> pipeline_;  // after slam_ and renderer_: destroyed first
  const ApplyTracking apply_frame_ = [this](const TrackedFrame& frame) { return ApplyFrame(frame); };

  // The clock: physics steps per camera frame, planner tick and metrics tick.
  double dt_s_ = 0;
  int64_t steps_per_frame_ = 1, steps_per_plan_ = 1, steps_per_metrics_ = 1, max_steps_ = 0;
  double t_s_ = 0;
  int64_t frame_index_ = 0;
  std::chrono::steady_clock::time_point wall_start_;

  // What the autonomy stack knows, and what the evaluation keeps.
  MissionResult result_;
  uavrecon::v1::FlightPhase phase_ = uavrecon::v1::FLIGHT_PHASE_UNSPECIFIED;
  slam::FrameResult tracked_;  // the newest applied frame
  Eigen::Vector3d estimated_body_position_m_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_camera_body_ = Eigen::Isometry3d::Identity();
  double without_pose_s_ = 0;
  slam::FrameResult first_without_pose_;  // the first frame of the current run without a pose
  double first_without_pose_z_m_ = 0;      // where the camera truly was then (for the message)
  std::vector<Eigen::Vector3d> ate_estimated_, ate_true_;
  std::vector<planner::MapPoint> planner_map_;      // the last planner tick's map
  std::vector<planner::MapPoint> map_for_planner_;  // copied for the next tick (OnCameraFrame)
  std::vector<Eigen::Vector3f> eval_cloud_;
  std::vector<CloudPoint> snapshot_;
  eval::SurfaceScores dense_scores_;  // the latest UpdateDenseScores
  double next_dense_scores_s_ = 0;
  std::vector<planner::MapPoint> dense_planner_map_;  // what the planner reads with map_source DENSE
  double next_dense_planner_map_s_ = 0;

  // How it ended.
  bool ended_ = false;  // End was called: a later SLAM loss does not change the ending
  uavrecon::v1::Mission::State final_state_ = uavrecon::v1::Mission::SUCCEEDED;
  uavrecon::v1::TerminationReason reason_ = uavrecon::v1::TERMINATION_REASON_UNSPECIFIED;
  std::string error_;
};

}  // namespace uavrecon::mission::internal

#endif  // UAVRECON_SIM_MISSION_MISSION_LOOP_H_
