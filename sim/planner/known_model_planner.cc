#include "sim/planner/known_model_planner.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "absl/strings/str_format.h"
#include "sim/geometry/angles.h"
#include "sim/planner/plan_proto.h"
#include "sim/planner/planner_spec.h"
#include "sim/planner/takeoff_return.h"
#include "sim/spec/validate.h"

namespace uavrecon::planner {
namespace {

absl::Status ValidateTour(const KnownModelTour& tour) {
  if (!(std::isfinite(tour.polar_radius_m) && tour.polar_radius_m > 0.0)) {
    return absl::InvalidArgumentError(absl::StrFormat("known-model tour polar_radius_m must be > 0, got %g", tour.polar_radius_m));
  }
  if (tour.views.empty()) return absl::InvalidArgumentError("known-model tour has no views");
  if (tour.new_samples.size() != tour.views.size() || tour.new_sample_centroids_m.size() != tour.views.size()) {
    return absl::InvalidArgumentError(absl::StrFormat("known-model tour has %d views but %d gains and %d centroids",
                                                      tour.views.size(), tour.new_samples.size(),
                                                      tour.new_sample_centroids_m.size()));
  }
  for (size_t k = 0; k < tour.views.size(); ++k) {
    const CoverageView& view = tour.views[k];
    const double radius_m = view.on_ring ? tour.ring_radius_m : tour.polar_radius_m;
    const double off_m = std::abs(view.view.position_m.head<2>().norm() - radius_m);
    const bool off_ring_height = view.on_ring && std::abs(view.view.position_m.z() - tour.ring_z_m) > 1e-6;
    if (!view.view.position_m.allFinite() || !(radius_m > 0.0) || off_m > 1e-6 * std::max(1.0, radius_m) ||
        off_ring_height) {
      return absl::InvalidArgumentError(absl::StrFormat("known-model tour view %d is not on its %s", k,
                                                        view.on_ring ? "ring" : "polar cylinder"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<KnownModelPlanner>> KnownModelPlanner::Create(const uavrecon::v1::PlannerSpec& spec,
                                                                              const Eigen::Vector3d& start_position_m,
                                                                              double start_yaw_rad, double start_time_s,
                                                                              KnownModelTour tour) {
  if (absl::Status status = spec::ValidatePlannerSpec(spec); !status.ok()) return status;
  if (spec.strategy() != uavrecon::v1::KNOWN_MODEL_COVERAGE) {
    return absl::InvalidArgumentError(absl::StrCat("KnownModelPlanner flies KNOWN_MODEL_COVERAGE, got planner.strategy ",
                                                   uavrecon::v1::PlannerStrategy_Name(spec.strategy())));
  }
  if (!start_position_m.allFinite() || !std::isfinite(start_yaw_rad) || !std::isfinite(start_time_s)) {
    return absl::InvalidArgumentError("planner start pose and time must be finite");
  }
  if (absl::Status status = ValidateTour(tour); !status.ok()) return status;
  return std::unique_ptr<KnownModelPlanner>(
      new KnownModelPlanner(spec, start_position_m, start_yaw_rad, start_time_s, std::move(tour)));
}

KnownModelPlanner::KnownModelPlanner(const uavrecon::v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
                                     double start_yaw_rad, double start_time_s, KnownModelTour tour)
    : spec_(spec),
      start_position_m_(start_position_m),
      start_yaw_rad_(start_yaw_rad),
      start_time_s_(start_time_s),
      tour_(std::move(tour)),
      limits_(LimitsForRadius(spec, tour_.polar_radius_m)),
      trajectory_([&] {
        geometry::PoseSetpoint hold;
        hold.position_m = start_position_m;
        hold.yaw_rad = geometry::WrapToPi(start_yaw_rad);
        return hold;
      }()) {
  trajectory_.Append(TakeOffPath(start_position_m, start_yaw_rad, spec.initial_height_m(), tour_.polar_radius_m,
                                 geometry::DegToRad(spec.helix_pitch_deg()), limits_),
                     start_time_s);
  takeoff_end_s_ = trajectory_.end_time_s();
  CoverageSelectionOptions legs;
  legs.limits = limits_;
  legs.polar_radius_m = tour_.polar_radius_m;
  legs.ring_radius_m = tour_.ring_radius_m;
  legs.ring_z_m = tour_.ring_z_m;
  const CoverageTourFlight flight = BuildCoverageTour(trajectory_.EndSetpoint(), tour_.views, legs,
                                                      LimitsForRadius(spec, std::max(tour_.ring_radius_m, 0.1)));
  for (const double arrival_s : flight.arrival_s) arrival_s_.push_back(takeoff_end_s_ + arrival_s);
  for (const Trajectory::Path& path : flight.paths) trajectory_.Append(path, start_time_s);
  tour_end_s_ = trajectory_.end_time_s();
}

std::optional<uavrecon::v1::NbvPlan> KnownModelPlanner::TakeNewPlan() {
  std::optional<uavrecon::v1::NbvPlan> plan = std::move(new_plan_);
  new_plan_.reset();
  return plan;
}

int KnownModelPlanner::pending_nbvs() const {
  if (phase_ != uavrecon::v1::INSPECTION && phase_ != uavrecon::v1::TAKEOFF) return 0;
  return static_cast<int>(std::count_if(arrival_s_.begin(), arrival_s_.end(),
                                        [this](double arrival_s) { return arrival_s > last_update_s_; }));
}

bool KnownModelPlanner::Arrived(const PlannerInput& input) const {
  return TrajectoryFlown(trajectory_, input.sim_time_s, input.vehicle_position_m);
}

void KnownModelPlanner::Update(const PlannerInput& input) {
  const double now_s = input.sim_time_s;
  last_update_s_ = now_s;
  switch (phase_) {
    case uavrecon::v1::TAKEOFF:
      if (now_s < takeoff_end_s_) return;
      phase_ = uavrecon::v1::INSPECTION;
      new_plan_ = MakePlan();
      [[fallthrough]];
    case uavrecon::v1::INSPECTION: {
      const bool over_time = now_s - start_time_s_ >= spec_.termination().max_mission_time_s();
      if (over_time && !stop_pending_ && now_s < trajectory_.end_time_s()) {
        const geometry::PoseSetpoint at = trajectory_.At(now_s);
        if (std::abs(at.position_m.head<2>().norm() - tour_.polar_radius_m) > 1e-6) return;  // to or from the ring
        trajectory_.ReplaceFrom(now_s, CylinderPath::StopFrom(tour_.polar_radius_m, at, limits_));
        stop_pending_ = true;
      }
      if (Arrived(input)) StartReturn(now_s, stop_pending_ ? uavrecon::v1::MAX_SIM_TIME : uavrecon::v1::PLANNER_DONE);
      return;
    }
    case uavrecon::v1::RETURN:
      if (Arrived(input)) phase_ = uavrecon::v1::DONE;
      return;
    default:
      return;
  }
}

void KnownModelPlanner::StartReturn(double now_s, uavrecon::v1::TerminationReason reason) {
  termination_reason_ = reason;
  phase_ = uavrecon::v1::RETURN;
  for (Trajectory::Path& path : ReturnPaths(trajectory_.EndSetpoint(), start_position_m_, start_yaw_rad_,
                                            spec_.initial_height_m(), tour_.polar_radius_m, limits_)) {
    trajectory_.Append(std::move(path), now_s);
  }
}

uavrecon::v1::NbvPlan KnownModelPlanner::MakePlan() const {
  uavrecon::v1::NbvPlan plan;
  plan.set_round(1);
  plan.set_map_points(0);  // planned from the true mesh, not from a map
  for (size_t k = 0; k < tour_.views.size(); ++k) {
    AddPlannedView(tour_.views[k].view, tour_.new_sample_centroids_m[k], tour_.new_samples[k], &plan);
  }
  return plan;
}

}  // namespace uavrecon::planner
