// KNOWN_MODEL_COVERAGE's flight (issue 24, docs/planner.md "Known-model baseline"): the tour a
// planner that knows the object planned before take-off (sim/known_model), flown with the same
// take-off, tour legs (cylinder and ring, coverage_views.h's BuildCoverageTour) and return as
// COVERAGE_NBV's. This class only flies the tour: it never sees the mesh itself, so the
// planner library keeps knowing nothing of world or ground truth; the mission hands it the
// tour sim/known_model planned from the true mesh.
//
// It is a Planner (planner.h: inputs, outputs, how the mission loop calls it, thread-safety).
#ifndef UAVRECON_SIM_PLANNER_KNOWN_MODEL_PLANNER_H_
#define UAVRECON_SIM_PLANNER_KNOWN_MODEL_PLANNER_H_

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "sim/planner/coverage_views.h"
#include "sim/planner/planner.h"
#include "sim/planner/polar_trajectory.h"
#include "uavrecon/v1/mission.pb.h"

namespace uavrecon::planner {

// A tour planned with the object's model: its views in flight order, on the polar cylinder of
// polar_radius_m or (on_ring) on the ring of ring_radius_m at ring_z_m (their `visible` is not
// read: what each view was planned for is in new_samples and new_sample_centroids_m).
struct KnownModelTour {
  double polar_radius_m = 0.0;
  double ring_radius_m = 0.0;  // 0: no ring views
  double ring_z_m = 0.0;
  std::vector<CoverageView> views;
  std::vector<int> new_samples;  // per view, the samples it adds to those before it (the plan's gains)
  std::vector<Eigen::Vector3d> new_sample_centroids_m;  // per view, the centroid of those samples
  double planned_coverage = 0.0;  // share of the samples the views see
};

class KnownModelPlanner : public Planner {
 public:
  // Validates `spec` (its strategy must be KNOWN_MODEL_COVERAGE) and `tour` (finite, positive
  // radii, at least one view, a gain and a centroid per view, each cylinder view on the cylinder and each ring view on the
  // ring); INVALID_ARGUMENT naming the problem. Plans the whole flight at once: take-off onto
  // the tour's cylinder at the start's bearing (pitch helix_pitch_deg), the tour from there.
  static absl::StatusOr<std::unique_ptr<KnownModelPlanner>> Create(const uavrecon::v1::PlannerSpec& spec,
                                                                   const Eigen::Vector3d& start_position_m,
                                                                   double start_yaw_rad, double start_time_s,
                                                                   KnownModelTour tour);

  geometry::PoseSetpoint SetpointAt(double sim_time_s) const override { return trajectory_.At(sim_time_s); }
  // TAKEOFF until the take-off path ends, then INSPECTION (the plan is published then) until
  // the tour has ended and the vehicle reached its end; then RETURN, DONE at the start with
  // PLANNER_DONE. At termination.max_mission_time_s the tour is stopped on the cylinder (not
  // during a radial move to or from the ring: the stop waits for the cylinder) and the
  // return ends with MAX_SIM_TIME.
  void Update(const PlannerInput& input) override;
  std::optional<uavrecon::v1::NbvPlan> TakeNewPlan() override;
  uavrecon::v1::FlightPhase phase() const override { return phase_; }
  uavrecon::v1::TerminationReason termination_reason() const override { return termination_reason_; }
  int pending_nbvs() const override;

  const KnownModelTour& tour() const { return tour_; }
  // When the vehicle is planned to reach each view (sim time).
  const std::vector<double>& arrival_s() const { return arrival_s_; }
  // When the tour's last path ends as planned (sim time; later if the time limit cut it).
  double planned_tour_end_s() const { return tour_end_s_; }

 private:
  KnownModelPlanner(const uavrecon::v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
                    double start_yaw_rad, double start_time_s, KnownModelTour tour);
  bool Arrived(const PlannerInput& input) const;
  void StartReturn(double now_s, uavrecon::v1::TerminationReason reason);
  uavrecon::v1::NbvPlan MakePlan() const;

  uavrecon::v1::PlannerSpec spec_;
  Eigen::Vector3d start_position_m_;
  double start_yaw_rad_;
  double start_time_s_;
  KnownModelTour tour_;
  MotionLimits limits_;
  Trajectory trajectory_;
  double takeoff_end_s_ = 0.0;
  double tour_end_s_ = 0.0;
  std::vector<double> arrival_s_;
  uavrecon::v1::FlightPhase phase_ = uavrecon::v1::TAKEOFF;
  uavrecon::v1::TerminationReason termination_reason_ = uavrecon::v1::TERMINATION_REASON_UNSPECIFIED;
  std::optional<uavrecon::v1::NbvPlan> new_plan_;
  double last_update_s_ = 0.0;
  bool stop_pending_ = false;
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_KNOWN_MODEL_PLANNER_H_
