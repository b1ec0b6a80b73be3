// The coverage planner (thesis chapter 3, Algorithm 1 and the overall algorithm of 3.7): helix
// baselines (HELIX, DOUBLE_HELIX), the thesis's density-driven NBV method (DENSITY_NBV),
// ours, DENSITY_NBV_PLUS (the thesis's future work, 6.2), and COVERAGE_NBV (issue 19: views by
// unobserved surface over flight time, on the dense model's occupancy map; coverage_views.h).
//
// It is a Planner (planner.h: inputs, outputs, how the mission loop calls it, thread-safety);
// the mission creates it through CreatePlanner.
#ifndef UAVRECON_SIM_PLANNER_COVERAGE_PLANNER_H_
#define UAVRECON_SIM_PLANNER_COVERAGE_PLANNER_H_

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/geometry/setpoint.h"
#include "sim/occupancy/frontier.h"
#include "sim/occupancy/occupancy_map.h"
#include "sim/planner/coverage_views.h"
#include "sim/planner/first_flight.h"
#include "sim/planner/map_point.h"
#include "sim/planner/nbv_pipeline.h"
#include "sim/planner/planner.h"
#include "sim/planner/planner_spec.h"
#include "sim/planner/polar_trajectory.h"
#include "sim/planner/termination.h"
#include "sim/planner/voxel_density.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::planner {

class CoveragePlanner : public Planner {
 public:
  // Validates `spec` (INVALID_ARGUMENT on error) and plans the take-off from the start pose
  // (at rest, pitch 0) at start_time_s: lift to initial_height_m (eq. 3.3), turning to face the
  // axis, then straight onto the polar cylinder if the start is not on it. `camera` is what
  // the size-free first flight needs to know of the camera (planner.h).
  static absl::StatusOr<std::unique_ptr<CoveragePlanner>> Create(
      const uavrecon::v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
      double start_yaw_rad, double start_time_s = 0.0, const PlannerCamera& camera = {});

  // The setpoint at `sim_time_s`: position, velocity and acceleration feed-forward, yaw (facing
  // the axis on the cylinder), yaw rate and pitch. Position and velocity are continuous in
  // time, acceleration too except where the time limit cuts a tour mid-blend; holds the last
  // pose at rest when nothing is planned. Any time may be asked (not only increasing ones).
  // O(log n), no allocation: meant for the physics rate.
  geometry::PoseSetpoint SetpointAt(double sim_time_s) const override { return trajectory_.At(sim_time_s); }

  // Advances the state machine (Algorithm 1) with the current map and vehicle position; call
  // every update_period_s with non-decreasing times. Map reading and NBV planning happen here.
  void Update(const PlannerInput& input) override;

  // DONE after the return for the NBV strategies, at the helix end for the helices.
  uavrecon::v1::FlightPhase phase() const override { return phase_; }
  // Why the planner stopped: PLANNER_DONE (helix finished), POINTS_SATURATED (3.7),
  // NO_NBVS_LEFT (NBV+ (b)), COVERAGE_COMPLETE (COVERAGE_NBV) or MAX_SIM_TIME (planner's max_mission_time_s, counted from
  // start_time_s; a tour in flight is stopped smoothly at the limit). UNSPECIFIED until
  // decided; decided when the return starts. Saturation, NO_NBVS_LEFT and COVERAGE_COMPLETE
  // are checked between tours.
  uavrecon::v1::TerminationReason termination_reason() const override { return termination_reason_; }
  std::optional<uavrecon::v1::NbvPlan> TakeNewPlan() override;
  // NBVs of the current tour not yet reached at the last Update.
  int pending_nbvs() const override;

  // The polar radius and flight envelope top in use (NBV+ (d) adapts them after the helix).
  double polar_radius_m() const { return radius_m_; }
  double flight_top_z_m() const { return flight_top_z_m_; }
  // The size-free first flight's go-around, once the climb found the top (first_flight.h).
  const std::optional<TopLoop>& top_loop() const { return top_loop_; }
  // Visits per density voxel (kept for the density NBV strategies; only NBV+ acts on it;
  // empty for COVERAGE_NBV, which counts views per frontier voxel instead).
  const std::map<VoxelKey, int>& voxel_visits() const { return visits_; }

 private:
  CoveragePlanner(const uavrecon::v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
                  double start_yaw_rad, double start_time_s, const PlannerCamera& camera);

  bool plus() const { return spec_.strategy() == uavrecon::v1::DENSITY_NBV_PLUS; }
  bool coverage() const { return spec_.strategy() == uavrecon::v1::COVERAGE_NBV; }
  bool PhaseFinished(const PlannerInput& input) const;
  void LeaveWait(const PlannerInput& input);
  void StartHelix(double now_s, double rotations, double height_m, uavrecon::v1::FlightPhase phase);
  bool size_free() const;
  void WatchClimb(const PlannerInput& input);
  void FlyTopLoop(double now_s, const TopLoop& loop);
  void AdaptGeometry(const PlannerInput& input);
  void InspectOrTerminate(const PlannerInput& input);
  void StartTour(double now_s, std::vector<NbvCandidate> nbvs, int64_t cropped_points);
  // COVERAGE_NBV's round: plans and starts a tour, or returns with COVERAGE_COMPLETE.
  void PlanCoverageTour(const PlannerInput& input);
  // The surface frontier of `grid` up to just above the observed top, less the voxels flown
  // views were meant to see max_views_per_voxel times.
  std::vector<occupancy::FrontierVoxel> CoverageFrontier(const occupancy::OccupancyGrid& grid, double top_z_m) const;
  // Appends the tour's paths, publishes its plan and keeps what each stop was flown for.
  void StartCoverageTour(double now_s, const std::vector<CoverageView>& tour, const std::vector<int>& gains,
                         const CoverageTourFlight& flight, std::span<const occupancy::FrontierVoxel> frontier,
                         double resolution_m);
  void CompleteTour(double now_s);
  void StopTourAtTimeLimit(double now_s);
  void StartReturn(double now_s, uavrecon::v1::TerminationReason reason);
  NbvPipelineOptions PipelineOptions(std::span<const MapPoint> map) const;
  ObservedTop MeasureTop(std::span<const MapPoint> map) const;

  uavrecon::v1::PlannerSpec spec_;
  Eigen::Vector3d start_position_m_;
  double start_yaw_rad_;
  double start_time_s_;
  double radius_m_;
  double crop_radius_m_;
  double flight_top_z_m_;
  MotionLimits limits_;
  Trajectory trajectory_;
  PointGrowthMonitor growth_;
  PlannerCamera camera_;
  std::optional<SizeFreeClimb> climb_;  // watching the climb of the size-free first flight
  std::optional<TopLoop> top_loop_;

  uavrecon::v1::FlightPhase phase_ = uavrecon::v1::TAKEOFF;
  uavrecon::v1::FlightPhase previous_phase_ = uavrecon::v1::FLIGHT_PHASE_UNSPECIFIED;
  uavrecon::v1::TerminationReason termination_reason_ =
      uavrecon::v1::TERMINATION_REASON_UNSPECIFIED;

  struct TourStop {
    VoxelKey key;
    double arrival_s;
  };
  std::vector<TourStop> tour_;  // thesis 3.5: held unchanged until flown
  std::map<VoxelKey, int> visits_;
  // COVERAGE_NBV: per tour stop, the frontier voxels (occupancy grid keys) it was flown for,
  // and how often flown views were meant to see each voxel that is still unknown.
  std::vector<std::vector<VoxelKey>> tour_frontier_;
  std::map<VoxelKey, int> frontier_views_;
  std::optional<uavrecon::v1::NbvPlan> new_plan_;
  int plan_round_ = 0;
  double last_update_s_ = 0.0;
  bool tour_stopped_ = false;
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_COVERAGE_PLANNER_H_
