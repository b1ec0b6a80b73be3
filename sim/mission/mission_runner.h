// One reconstruction mission: the fixed-step loop of docs/architecture.md ("The mission
// loop"; sim/mission/mission_loop.h holds it).
//
//   every physics step (vehicle.physics_rate_hz): planner setpoint -> controller -> Bullet
//   every camera period: render the true pose -> stereo SLAM
//   every planner.update_period_s: planner update from the SLAM map and SLAM's pose estimate
//   every eval.metrics_period_s: metrics against ground truth -> MetricsSample event
//
// Ends on: the planner's termination (SUCCEEDED), limits.max_sim_time_s (SUCCEEDED, reason
// MAX_SIM_TIME), limits.max_wall_time_s (FAILED), cancellation (CANCELLED), a collision with
// the object (FAILED, with where and when), or SLAM without a pose for longer than
// limits.max_slam_lost_s (FAILED, SLAM_LOST). A failure still returns what was built.
//
// Deterministic: given the same spec (and seed), the cloud, trajectories, NBVs and metrics
// other than wall-clock fields are the same bytes on the same build. The wall clock is read
// only for the wall-time limit and the reported wall time / real-time factor.
// Thread-safe: several missions may run at once in one process (no globals, no shared RNG).
#ifndef UAVRECON_SIM_MISSION_MISSION_RUNNER_H_
#define UAVRECON_SIM_MISSION_MISSION_RUNNER_H_

#include <filesystem>
#include <functional>
#include <string>

#include "absl/status/statusor.h"
#include "sim/camera/renderer.h"
#include "sim/mission/mission_result.h"
#include "sim/planner/planner.h"
#include "sim/spec/cost.h"
#include "sim/vehicle/hexarotor.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/planner.pb.h"

namespace uavrecon::mission {

// Receives every rendered stereo frame before SLAM sees it, with the vehicle's true state and
// the left camera's true pose (for dataset export). Called on the mission's thread.
using FrameSink = std::function<void(const camera::StereoFrame& frame, const vehicle::VehicleState& state,
                                     const Eigen::Isometry3d& T_world_camera)>;

struct RunOptions {
  // Relative paths in the spec (meshes, textures, reference cloud) resolve against this.
  std::filesystem::path base_dir;
  // Optional; see FrameSink.
  FrameSink frame_sink;
  // 1: every stage on the calling thread. 2: a pipeline over two cores: frame k+1 is
  // rendered while SLAM tracks and maps frame k, and the two images' ORB features are
  // extracted at once. SLAM consumers (planner updates, metrics, the end of the mission) wait
  // for the frame in flight, so the results are the same bytes as with 1, with one exception:
  // a SLAM_LOST failure is acted on when the next frame is rendered, so the vehicle has flown
  // one camera period more (path length, energy). Other values are INVALID_ARGUMENT.
  int threads = 1;
  // Specs estimated to cost more are refused with INVALID_ARGUMENT (sim/spec/cost.h).
  spec::CostLimits cost_limits;
  // planner.strategy EXTERNAL: the link to the planner process (not owned; must outlive the
  // run; server/planner_link), and the name the planner is told ("missions/ID", or the local
  // run's). Without a link an EXTERNAL spec is INVALID_ARGUMENT.
  planner::ExternalPlannerLink* external_planner = nullptr;
  std::string mission_name;
};

// Runs the mission to its end. Returns INVALID_ARGUMENT (every problem of the spec) or
// NOT_FOUND (a file) when it cannot start; otherwise the result, whose `state` says how it
// ended. `observer` and `cancel` may be null. A cancel is seen between set-up stages (scene,
// ground truth) and at every camera frame; cancelled during set-up, the result is CANCELLED
// with nothing flown and `error` naming the stage.
absl::StatusOr<MissionResult> RunMission(const uavrecon::v1::MissionSpec& spec,
                                         const RunOptions& options, MissionObserver* observer,
                                         const CancelToken* cancel);

// What an external planner is told when its mission ends (planner.proto's PlannerClosing): the
// result's state, termination reason and error, or FAILED with INTERNAL_ERROR and the status's
// message when the mission could not start.
uavrecon::v1::PlannerClosing PlannerClosingOf(const absl::StatusOr<MissionResult>& result);

}  // namespace uavrecon::mission

#endif  // UAVRECON_SIM_MISSION_MISSION_RUNNER_H_
