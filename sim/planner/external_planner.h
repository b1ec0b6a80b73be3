// EXTERNAL's planner (issue 21, docs/planner-api.md): a planner outside uavrecon, reached
// through an ExternalPlannerLink (server/planner_link: a PlannerLink.Connect stream the planner
// process opened). Every Update is one lockstep exchange of proto/uavrecon/v1/planner.proto:
// the observation goes out, and the mission thread waits for the answer, so sim time stands
// still while the planner thinks. The answer is flown by the built-in path generator
// (polar_trajectory.h) under the safety rules of external_safety.h.
//
// It is a Planner (planner.h: inputs, outputs, how the mission loop calls it, thread-safety).
#ifndef UAVRECON_SIM_PLANNER_EXTERNAL_PLANNER_H_
#define UAVRECON_SIM_PLANNER_EXTERNAL_PLANNER_H_

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "sim/planner/planner.h"
#include "sim/planner/polar_trajectory.h"
#include "uavrecon/v1/mission.pb.h"
#include "uavrecon/v1/planner.pb.h"

namespace uavrecon::planner {

// The mission's end of the lockstep protocol. Implementations block the calling (mission)
// thread and must be thread-safe against their transport's threads.
class ExternalPlannerLink {
 public:
  virtual ~ExternalPlannerLink() = default;
  // Waits for the planner to attach (up to planner.external.connect_timeout_s), sends it
  // `session` and returns the name it attached with. DEADLINE_EXCEEDED when none attached in
  // time, CANCELLED when the mission was cancelled meanwhile.
  virtual absl::StatusOr<std::string> Open(const uavrecon::v1::PlannerSession& session) = 0;
  // Sends `observation` and waits for the next answer (up to answer_timeout_s): the answer as
  // received (not checked), UNAVAILABLE when the planner disconnected, DEADLINE_EXCEEDED when
  // it did not answer in time, CANCELLED when the mission was cancelled meanwhile.
  virtual absl::StatusOr<uavrecon::v1::PlannerAnswer> Exchange(
      const uavrecon::v1::PlannerObservation& observation) = 0;
};

// What the planner may know, beyond the planner section: the camera and the vehicle's size.
struct ExternalSessionInfo {
  std::string mission_name;  // "missions/ID" (or the local run's name)
  uint64_t seed = 0;
  uavrecon::v1::CameraSpec camera;
  double collision_radius_m = 0.0;
};

class ExternalPlanner : public Planner {
 public:
  // Validates `spec` (its strategy must be EXTERNAL) and the start; `link` is not owned and
  // must outlive the planner. INVALID_ARGUMENT naming the problem. Plans the take-off at once
  // (takeoff_return.h, as every built-in strategy flies it).
  static absl::StatusOr<std::unique_ptr<ExternalPlanner>> Create(
      const uavrecon::v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
      double start_yaw_rad, double start_time_s, ExternalSessionInfo session,
      ExternalPlannerLink* link);

  geometry::PoseSetpoint SetpointAt(double sim_time_s) const override {
    return trajectory_.At(sim_time_s);
  }
  // One exchange: the observation (phase as of the previous tick, SLAM's position, the map,
  // the outcomes of views since the last one, where the plan ends) out, the answer in and
  // applied; then, if nothing new was planned, a flown motion turns the phase to WAIT (so a
  // planner answering in WAIT starts where the built-in strategies start their next phase).
  // A link failure or a malformed answer ends the planner: phase DONE, PLANNER_FAILED and
  // failure() saying why. A cancelled link holds the plan (the mission ends CANCELLED).
  void Update(const PlannerInput& input) override;
  std::optional<uavrecon::v1::NbvPlan> TakeNewPlan() override;
  uavrecon::v1::FlightPhase phase() const override { return phase_; }
  uavrecon::v1::TerminationReason termination_reason() const override {
    return termination_reason_;
  }
  int pending_nbvs() const override;
  std::string failure() const override { return failure_; }

  // The name the planner attached with and the reason it gave with "done" ("" until then).
  const std::string& planner_name() const { return planner_name_; }
  const std::string& done_reason() const { return done_reason_; }

 private:
  struct PhaseStart {
    double start_s;
    uavrecon::v1::FlightPhase phase;
  };
  struct FlownView {
    int64_t answer_tick;
    int index;
    double arrival_s;
    bool reported = false;
  };

  ExternalPlanner(const uavrecon::v1::PlannerSpec& spec, const Eigen::Vector3d& start_position_m,
                  double start_yaw_rad, double start_time_s, ExternalSessionInfo session,
                  ExternalPlannerLink* link);
  // Sends the session; false when the planner did not attach (failed, or cancelled).
  bool Open();
  // The phase of the motion flown at `now_s` (the last one started by then).
  uavrecon::v1::FlightPhase ScheduledPhase(double now_s) const;
  // REACHED outcomes for the views arrived at by `now_s`.
  void ReportArrivals(double now_s);
  uavrecon::v1::PlannerObservation Observe(const PlannerInput& input);
  // Applies a well-formed answer; false when it planned nothing new.
  bool Apply(const uavrecon::v1::PlannerAnswer& answer, const PlannerInput& input);
  bool ApplyTour(const uavrecon::v1::PlannerAnswer& answer, const PlannerInput& input);
  bool ApplyHelix(const uavrecon::v1::HelixMotion& helix, int64_t tick, double now_s);
  bool ApplyReturn(int64_t tick, double now_s);
  void Refuse(int64_t tick, int index, std::string reason, double now_s);
  void Fail(std::string why);
  // Whether the planned path ends on the polar cylinder (within 5 cm), and the refusal of
  // `what` (a helix, a return) when it does not.
  bool EndsOnPolarCylinder() const;
  std::optional<std::string> RefuseOffCylinder(const char* what) const;
  double NextStart_s(double now_s) const;

  uavrecon::v1::PlannerSpec spec_;
  Eigen::Vector3d start_position_m_;
  double start_yaw_rad_;
  ExternalSessionInfo session_;
  ExternalPlannerLink* link_;
  MotionLimits limits_;
  Trajectory trajectory_;
  double hold_until_s_ = 0.0;  // the last view's dwell ends (the trajectory's end does not hold it)
  uavrecon::v1::FlightPhase phase_ = uavrecon::v1::TAKEOFF;
  uavrecon::v1::TerminationReason termination_reason_ =
      uavrecon::v1::TERMINATION_REASON_UNSPECIFIED;
  std::string failure_;
  std::string planner_name_;
  std::string done_reason_;
  bool opened_ = false;
  int64_t tick_ = 0;
  double last_update_s_ = 0.0;
  std::vector<PhaseStart> schedule_;  // when each motion starts, in order
  int rounds_ = 0;                    // tours published
  std::vector<FlownView> views_;
  std::vector<uavrecon::v1::PlannerViewOutcome> outcomes_;  // since the last observation
  std::optional<uavrecon::v1::NbvPlan> new_plan_;
};

}  // namespace uavrecon::planner

#endif  // UAVRECON_SIM_PLANNER_EXTERNAL_PLANNER_H_
