// What the mission loop asks of a planner (docs/architecture.md, "The mission loop"). Every
// strategy implements it: the built-in ones in CoveragePlanner (coverage_planner.h), and the
// planners the next issues add (a coverage planner on the dense model, external planners).
//
// Inputs are only what a real vehicle has: the SLAM map (points, observation counts) and SLAM's
// estimate of the vehicle's position. Outputs: pose setpoints with feed-forward, the flight
// phase, each new NBV plan once, and the termination reason when done.
//
// Usage by the mission loop (sim/mission/mission_loop.cc):
//   auto planner = CreatePlanner(spec.planner(), start_position_m, start_yaw_rad).value();
//   every physics step:        vehicle->Step(planner->SetpointAt(t));
//   every update_period_s:     planner->Update({t, map_points, estimated_position_m});
//                              if (auto plan = planner->TakeNewPlan()) Publish(*plan);
//                              if (planner->done()) End(planner->termination_reason());
//
// Thread-safety: not thread-safe; call from the mission thread. SetpointAt is const, reads no
// mutable state and may run concurrently with other const calls.
#ifndef UAVRECON_SIM_PLANNER_PLANNER_H_
#define UAVRECON_SIM_PLANNER_PLANNER_H_

#include <memory>
#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "sim/geometry/pose.h"
#include "sim/geometry/setpoint.h"
#include "sim/geometry/stereo_camera_model.h"
#include "sim/occupancy/occupancy_map.h"
#include "sim/planner/map_point.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::planner {

struct PlannerInput {
  double sim_time_s = 0.0;
  std::span<const MapPoint> map;  // the whole current SLAM map; only read during the call
  Eigen::Vector3d vehicle_position_m = Eigen::Vector3d::Zero();  // the SLAM estimate
  // COVERAGE_NBV's view of space: the dense depth maps cast into occupancy at SLAM's poses
  // (sim/occupancy). Null for the other strategies; COVERAGE_NBV without it sees no frontier.
  const occupancy::OccupancyMap* occupancy = nullptr;
  // SLAM's tracking state after the last applied frame (EXTERNAL's observation reports it).
  uavrecon::v1::TrackingState tracking = uavrecon::v1::TRACKING_STATE_UNSPECIFIED;
};

// What a planner knows of the camera it plans views for.
struct PlannerCamera {
  double vertical_half_fov_rad = 0.5621;  // the default camera's (640 x 480, 80 deg across)
  // The left camera and its mount, for the views COVERAGE_NBV scores; a model of width 0 is
  // unknown (COVERAGE_NBV refuses it).
  geometry::StereoCameraModel model;
  Eigen::Isometry3d T_body_camera = Eigen::Isometry3d(geometry::RotationBodyFromOptical());
  // Depth within which SLAM's stereo points count as close (slam.max_depth_baselines times
  // the baseline: 4.4 m for the default camera).
  double close_range_m = 4.4;
};

struct KnownModelTour;  // known_model_planner.h
struct ExternalSessionInfo;  // external_planner.h
class ExternalPlannerLink;

class Planner {
 public:
  virtual ~Planner() = default;

  // The setpoint at `sim_time_s`: position, velocity and acceleration feed-forward, yaw, yaw
  // rate and pitch; holds the last pose at rest when nothing is planned. Any time may be asked
  // (not only increasing ones). Called at the physics rate: no allocation.
  virtual geometry::PoseSetpoint SetpointAt(double sim_time_s) const = 0;

  // Advances the planner with the current map and vehicle position; called every
  // planner.update_period_s with non-decreasing times.
  virtual void Update(const PlannerInput& input) = 0;

  // The newest NBV plan not yet taken (each plan is returned once), views in flight order.
  virtual std::optional<uavrecon::v1::NbvPlan> TakeNewPlan() = 0;

  virtual uavrecon::v1::FlightPhase phase() const = 0;
  // True once the planner has finished (phase DONE): the mission ends with
  // termination_reason().
  bool done() const { return phase() == uavrecon::v1::DONE; }
  // Why the planner stopped; TERMINATION_REASON_UNSPECIFIED until it decides.
  virtual uavrecon::v1::TerminationReason termination_reason() const = 0;
  // Planned views not yet reached (for progress reports).
  virtual int pending_nbvs() const = 0;
  // With termination reason PLANNER_FAILED: why the planner failed (the mission ends FAILED
  // with this as its error); "" otherwise. Only EXTERNAL's planner fails.
  virtual std::string failure() const { return ""; }
};

// The planner of spec.strategy(), starting at rest at the start pose at start_time_s.
// INVALID_ARGUMENT for a spec it cannot fly (every problem named). HELIX, DOUBLE_HELIX,
// DENSITY_NBV, DENSITY_NBV_PLUS and COVERAGE_NBV are CoveragePlanner's; KNOWN_MODEL_COVERAGE is
// KnownModelPlanner's and needs `known_tour`, the tour sim/known_model planned from the true
// mesh (copied; ignored by the other strategies). EXTERNAL is ExternalPlanner's and needs
// `external_link` (not owned, must outlive the planner) and `external_session` (copied).
absl::StatusOr<std::unique_ptr<Planner>> CreatePlanner(const uavrecon::v1::PlannerSpec& spec,
                                                       const Eigen::Vector3d& start_position_m,
                                                       double start_yaw_rad,
                                                       double start_time_s = 0.0,
                                                       const PlannerCamera& camera = {},
                                                       const KnownModelTour* known_tour = nullptr,
                                                       ExternalPlannerLink* external_link = nullptr,
                                                       const ExternalSessionInfo* external_session = nullptr);

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_PLANNER_H_
