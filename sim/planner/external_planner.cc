#include "sim/planner/external_planner.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/utf8.h"
#include "sim/geometry/angles.h"
#include "sim/planner/external_safety.h"
#include "sim/planner/plan_proto.h"
#include "sim/planner/planner_spec.h"
#include "sim/planner/takeoff_return.h"
#include "sim/spec/validate.h"

namespace uavrecon::planner {
namespace {

namespace v1 = ::uavrecon::v1;

// A helix or return must start on the polar cylinder (the take-off, every helix and every
// return end exactly on it; a view tour may not).
constexpr double kOnCylinderTolerance_m = 0.05;
// The reason a planner gave with "done" is kept to this many bytes.
constexpr size_t kMaxReasonBytes = 200;

void SetPose(const geometry::PoseSetpoint& pose, v1::PoseSetting* out) {
  SetVector(pose.position_m, out->mutable_position_m());
  out->set_yaw_deg(geometry::RadToDeg(pose.yaw_rad));
  out->set_pitch_deg(geometry::RadToDeg(pose.pitch_rad));
}

}  // namespace

absl::StatusOr<std::unique_ptr<ExternalPlanner>> ExternalPlanner::Create(
    const v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m, double start_yaw_rad,
    double start_time_s, ExternalSessionInfo session, ExternalPlannerLink* link) {
  if (absl::Status status = spec::ValidatePlannerSpec(spec); !status.ok()) return status;
  if (spec.strategy() != v1::EXTERNAL) {
    return absl::InvalidArgumentError(absl::StrCat("planner.strategy must be EXTERNAL, got ",
                                                   v1::PlannerStrategy_Name(spec.strategy())));
  }
  if (!start_position_m.allFinite() || !std::isfinite(start_yaw_rad) ||
      !std::isfinite(start_time_s)) {
    return absl::InvalidArgumentError("planner start pose and time must be finite");
  }
  if (link == nullptr)
    return absl::InvalidArgumentError("planner.strategy EXTERNAL needs a planner link");
  return std::unique_ptr<ExternalPlanner>(new ExternalPlanner(
      spec, start_position_m, start_yaw_rad, start_time_s, std::move(session), link));
}

ExternalPlanner::ExternalPlanner(const v1::PlannerSpec& spec,
                                 const Eigen::Vector3d& start_position_m, double start_yaw_rad,
                                 double start_time_s, ExternalSessionInfo session,
                                 ExternalPlannerLink* link)
    : spec_(spec),
      start_position_m_(start_position_m),
      start_yaw_rad_(start_yaw_rad),
      session_(std::move(session)),
      link_(link),
      limits_(LimitsForRadius(spec, spec.polar_radius_m())),
      trajectory_(RestAt(start_position_m, start_yaw_rad)) {
  // The take-off every strategy flies (thesis Algorithm 1, U_INIT), as CoveragePlanner's.
  trajectory_.Append(
      TakeOffPath(start_position_m, start_yaw_rad, spec.initial_height_m(), spec.polar_radius_m(),
                  geometry::DegToRad(spec.helix_pitch_deg()), limits_),
      start_time_s);
  schedule_.push_back({start_time_s, v1::TAKEOFF});
}

std::optional<v1::NbvPlan> ExternalPlanner::TakeNewPlan() {
  std::optional<v1::NbvPlan> plan = std::move(new_plan_);
  new_plan_.reset();
  return plan;
}

int ExternalPlanner::pending_nbvs() const {
  return static_cast<int>(std::count_if(views_.begin(), views_.end(), [this](const FlownView& v) {
    return v.arrival_s > last_update_s_;
  }));
}

void ExternalPlanner::Fail(std::string why) {
  failure_ = std::move(why);
  phase_ = v1::DONE;
  termination_reason_ = v1::PLANNER_FAILED;
}

bool ExternalPlanner::Open() {
  v1::PlannerSession session;
  session.set_mission(session_.mission_name);
  session.set_seed(session_.seed);
  *session.mutable_planner() = spec_;
  *session.mutable_camera() = session_.camera;
  session.set_collision_radius_m(session_.collision_radius_m);
  SetPose(RestAt(start_position_m_, start_yaw_rad_), session.mutable_start());
  absl::StatusOr<std::string> name = link_->Open(session);
  if (!name.ok()) {
    if (!absl::IsCancelled(name.status())) {
      Fail(absl::StrCat("the external planner did not attach: ", name.status().message()));
    }
    return false;
  }
  planner_name_ = *name;
  opened_ = true;
  return true;
}

void ExternalPlanner::Update(const PlannerInput& input) {
  last_update_s_ = input.sim_time_s;
  if (phase_ == v1::DONE) return;
  if (!opened_ && !Open()) return;
  if (phase_ != v1::WAIT) phase_ = ScheduledPhase(input.sim_time_s);
  ReportArrivals(input.sim_time_s);
  const v1::PlannerObservation observation = Observe(input);
  absl::StatusOr<v1::PlannerAnswer> answer = link_->Exchange(observation);
  if (!answer.ok()) {
    if (!absl::IsCancelled(answer.status())) {
      Fail(absl::StrCat("the external planner failed at tick ", observation.tick(), " (sim time ",
                        absl::StrFormat("%.1f", input.sim_time_s),
                        " s): ", answer.status().message()));
    }
    return;
  }
  if (answer->tick() != observation.tick()) {
    Fail(absl::StrCat("the external planner answered tick ", answer->tick(),
                      " to the observation of tick ", observation.tick()));
    return;
  }
  const bool planned = Apply(*answer, input);
  if (phase_ == v1::DONE || planned || phase_ == v1::WAIT) return;
  // Algorithm 1: a flown phase ends in U_WAIT, where the planner is asked again.
  if (input.sim_time_s >= hold_until_s_ &&
      TrajectoryFlown(trajectory_, input.sim_time_s, input.vehicle_position_m)) {
    phase_ = v1::WAIT;
  }
}

v1::FlightPhase ExternalPlanner::ScheduledPhase(double now_s) const {
  v1::FlightPhase phase = schedule_.front().phase;
  for (const PhaseStart& entry : schedule_) {
    if (entry.start_s <= now_s) phase = entry.phase;
  }
  return phase;
}

void ExternalPlanner::ReportArrivals(double now_s) {
  for (FlownView& view : views_) {
    if (view.reported || view.arrival_s > now_s) continue;
    view.reported = true;
    v1::PlannerViewOutcome* outcome = &outcomes_.emplace_back();
    outcome->set_answer_tick(view.answer_tick);
    outcome->set_index(view.index);
    outcome->set_kind(v1::PlannerViewOutcome::REACHED);
    outcome->set_sim_time_s(view.arrival_s);
  }
}

v1::PlannerObservation ExternalPlanner::Observe(const PlannerInput& input) {
  v1::PlannerObservation observation;
  observation.set_tick(++tick_);
  observation.set_sim_time_s(input.sim_time_s);
  observation.set_phase(phase_);
  SetVector(input.vehicle_position_m, observation.mutable_estimated_position_m());
  observation.set_tracking(input.tracking);
  const int total = static_cast<int>(input.map.size());
  const int limit = spec_.external().max_map_points();
  observation.set_map_points_total(total);
  if (limit > 0 && total > 0) {
    const int stride = (total + limit - 1) / limit;
    const int sent = (total + stride - 1) / stride;
    observation.set_map_stride(stride);
    observation.mutable_map_xyz_m()->Reserve(3 * sent);
    observation.mutable_map_observations()->Reserve(sent);
    for (int i = 0; i < total; i += stride) {
      const MapPoint& p = input.map[i];
      observation.add_map_xyz_m(p.position_m.x());
      observation.add_map_xyz_m(p.position_m.y());
      observation.add_map_xyz_m(p.position_m.z());
      observation.add_map_observations(p.observations);
    }
  }
  for (v1::PlannerViewOutcome& outcome : outcomes_)
    *observation.add_view_outcomes() = std::move(outcome);
  outcomes_.clear();
  observation.set_planned_until_s(std::max(trajectory_.end_time_s(), hold_until_s_));
  SetPose(trajectory_.EndSetpoint(), observation.mutable_planned_end());
  observation.set_pending_views(pending_nbvs());
  return observation;
}

bool ExternalPlanner::Apply(const v1::PlannerAnswer& answer, const PlannerInput& input) {
  switch (answer.action_case()) {
    case v1::PlannerAnswer::kKeepGoing:
      return false;
    case v1::PlannerAnswer::kTour:
      return ApplyTour(answer, input);
    case v1::PlannerAnswer::kHelix:
      return ApplyHelix(answer.helix(), answer.tick(), input.sim_time_s);
    case v1::PlannerAnswer::kReturnToStart:
      return ApplyReturn(answer.tick(), input.sim_time_s);
    case v1::PlannerAnswer::kDone:
      done_reason_ = base::TruncateUtf8(answer.done().reason(), kMaxReasonBytes);
      phase_ = v1::DONE;
      termination_reason_ = v1::PLANNER_DONE;
      return true;
    default:
      Fail(absl::StrCat("the external planner's answer to tick ", answer.tick(),
                        " sets no action (keep_going, tour, helix, return_to_start or done)"));
      return false;
  }
}

double ExternalPlanner::NextStart_s(double now_s) const { return std::max(now_s, hold_until_s_); }

void ExternalPlanner::Refuse(int64_t tick, int index, std::string reason, double now_s) {
  v1::PlannerViewOutcome* outcome = &outcomes_.emplace_back();
  outcome->set_answer_tick(tick);
  outcome->set_index(index);
  outcome->set_kind(v1::PlannerViewOutcome::REFUSED);
  outcome->set_reason(std::move(reason));
  outcome->set_sim_time_s(now_s);
}

bool ExternalPlanner::ApplyTour(const v1::PlannerAnswer& answer, const PlannerInput& input) {
  const double now_s = input.sim_time_s;
  const v1::ExternalPlannerSpec& rules = spec_.external();
  const std::vector<Eigen::Vector3d> standoff_points = StandoffPoints(input.map, spec_);
  v1::NbvPlan plan;
  double earliest_s = NextStart_s(now_s);
  const int views = answer.tour().views_size();
  if (views >
      rules.max_views_per_answer()) {  // one outcome for them all: the next observation stays small
    Refuse(answer.tick(), rules.max_views_per_answer(),
           absl::StrCat("views ", rules.max_views_per_answer(), " to ", views - 1,
                        " are beyond planner.external.max_views_per_answer ",
                        rules.max_views_per_answer()),
           now_s);
  }
  for (int i = 0; i < std::min(views, rules.max_views_per_answer()); ++i) {
    const v1::PlannerView& view = answer.tour().views(i);
    const geometry::PoseSetpoint from = trajectory_.EndSetpoint();
    if (std::optional<std::string> reason =
            RefuseView(from.position_m, view, standoff_points, rules)) {
      Refuse(answer.tick(), i, *std::move(reason), now_s);
      continue;
    }
    const Eigen::Vector3d to_m(view.position_m().x(), view.position_m().y(), view.position_m().z());
    const LineWaypoint to{to_m, geometry::DegToRad(view.yaw_deg()),
                          geometry::DegToRad(view.pitch_deg())};
    const LinePath path =
        LinePath::Through({{from.position_m, from.yaw_rad, from.pitch_rad}, to}, limits_);
    const double start_s = trajectory_.Append(path, earliest_s);
    const double arrival_s = start_s + path.duration_s();
    views_.push_back({answer.tick(), i, arrival_s});
    hold_until_s_ = arrival_s + view.dwell_s();
    earliest_s = hold_until_s_;
    schedule_.push_back({start_s, v1::INSPECTION});
    AddPlannedView({to_m, to.yaw_rad, to.pitch_rad}, to_m, 0, &plan);
  }
  if (plan.views_size() == 0) return false;
  plan.set_round(++rounds_);
  plan.set_map_points(static_cast<int64_t>(standoff_points.size()));
  new_plan_ = std::move(plan);
  phase_ = ScheduledPhase(now_s);
  return true;
}

bool ExternalPlanner::EndsOnPolarCylinder() const {
  const Eigen::Vector3d& end_m = trajectory_.EndSetpoint().position_m;
  return std::abs(std::hypot(end_m.x(), end_m.y()) - spec_.polar_radius_m()) <=
         kOnCylinderTolerance_m;
}

std::optional<std::string> ExternalPlanner::RefuseOffCylinder(const char* what) const {
  if (EndsOnPolarCylinder()) return std::nullopt;
  const Eigen::Vector3d& end_m = trajectory_.EndSetpoint().position_m;
  return absl::StrFormat(
      "%s: the planned path ends %.3f m from the axis, not on the polar cylinder (radius %g m)",
      what, std::hypot(end_m.x(), end_m.y()), spec_.polar_radius_m());
}

bool ExternalPlanner::ApplyHelix(const v1::HelixMotion& helix, int64_t tick, double now_s) {
  const v1::ExternalPlannerSpec& rules = spec_.external();
  const geometry::PoseSetpoint from = trajectory_.EndSetpoint();
  const double top_z_m = from.position_m.z() + helix.height_m();
  std::optional<std::string> reason = RefuseOffCylinder("helix");
  if (!(helix.rotations() > 0.0 && helix.rotations() <= 100.0)) {
    reason = absl::StrFormat("helix: rotations %g is outside (0, 100]", helix.rotations());
  } else if (!std::isfinite(helix.height_m()) || !(std::abs(helix.pitch_deg()) <= 45.0)) {
    reason = absl::StrFormat("helix: height_m %g must be finite and pitch_deg %g in [-45, 45]",
                             helix.height_m(), helix.pitch_deg());
  } else if (!reason.has_value() && (top_z_m < rules.min_z_m() || top_z_m > rules.max_z_m())) {
    reason = absl::StrFormat(
        "helix: it ends at z %.3f m, outside the envelope [planner.external.min_z_m %g, max_z_m "
        "%g]",
        top_z_m, rules.min_z_m(), rules.max_z_m());
  }
  if (reason.has_value()) {
    Refuse(tick, -1, *std::move(reason), now_s);
    return false;
  }
  const double start_s = trajectory_.Append(
      CylinderPath::Helix(spec_.polar_radius_m(), BearingAbout(from.position_m, 0.0),
                          from.position_m.z(), helix.rotations(), helix.height_m(),
                          geometry::DegToRad(helix.pitch_deg()), limits_),
      NextStart_s(now_s));
  schedule_.push_back({start_s, helix.height_m() >= 0.0 ? v1::HELIX_UP : v1::HELIX_DOWN});
  phase_ = ScheduledPhase(now_s);
  return true;
}

bool ExternalPlanner::ApplyReturn(int64_t tick, double now_s) {
  if (std::optional<std::string> reason = RefuseOffCylinder("return_to_start")) {
    Refuse(tick, -1, *std::move(reason), now_s);
    return false;
  }
  double earliest_s = NextStart_s(now_s);
  bool first = true;
  for (Trajectory::Path& path :
       ReturnPaths(trajectory_.EndSetpoint(), start_position_m_, start_yaw_rad_,
                   spec_.initial_height_m(), spec_.polar_radius_m(), limits_)) {
    const double start_s = trajectory_.Append(std::move(path), earliest_s);
    if (first) schedule_.push_back({start_s, v1::RETURN});
    first = false;
    earliest_s = start_s;
  }
  phase_ = ScheduledPhase(now_s);
  return true;
}

}  // namespace uavrecon::planner
