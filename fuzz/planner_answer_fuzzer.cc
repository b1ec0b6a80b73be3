// What an external planner sends (issue 21, docs/planner-api.md): any bytes as a PlannerAnswer,
// answered at a tick of the take-off (queued) and at every WAIT, against a small mapped object.
// The planner must refuse or fly it, never crash, and every setpoint it then gives must be
// finite (the controller flies them at 500 Hz).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/check.h"
#include "sim/planner/external_planner.h"
#include "sim/spec/defaults.h"

namespace {

namespace v1 = ::uavrecon::v1;

class ReplayLink : public uavrecon::planner::ExternalPlannerLink {
 public:
  explicit ReplayLink(const v1::PlannerAnswer& answer) : answer_(answer) {}
  absl::StatusOr<std::string> Open(const v1::PlannerSession&) override {
    return std::string("fuzz");
  }
  absl::StatusOr<v1::PlannerAnswer> Exchange(const v1::PlannerObservation& observation) override {
    v1::PlannerAnswer answer;
    if (observation.tick() == 2 || observation.phase() == v1::WAIT) {
      answer = answer_;
    } else {
      answer.mutable_keep_going();
    }
    answer.set_tick(observation.tick());
    return answer;
  }

 private:
  v1::PlannerAnswer answer_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  v1::PlannerAnswer answer;
  if (!answer.ParseFromArray(data, static_cast<int>(size))) return 0;
  static const v1::MissionSpec defaults = uavrecon::spec::DefaultMissionSpec();
  v1::PlannerSpec spec = defaults.planner();
  spec.set_strategy(v1::EXTERNAL);
  ReplayLink link(answer);
  auto planner = uavrecon::planner::ExternalPlanner::Create(
      spec, Eigen::Vector3d(6, 0, 0), M_PI, 0.0, {"missions/fuzz", 1, defaults.camera(), 0.4},
      &link);
  UAVRECON_CHECK(planner.ok());
  std::vector<uavrecon::planner::MapPoint> map;
  for (int i = 0; i < 30; ++i)
    map.push_back({Eigen::Vector3f(0.5f * std::cos(i), 0.5f * std::sin(i), 0.1f * i), 2});
  for (double t = 1.0; t <= 120.0 && !(*planner)->done(); t += 1.0) {
    (*planner)->Update({t, map, (*planner)->SetpointAt(t).position_m, nullptr, v1::OK});
    (void)(*planner)->TakeNewPlan();
    for (double s = t - 1.0; s < t; s += 0.25) {
      const uavrecon::geometry::PoseSetpoint setpoint = (*planner)->SetpointAt(s);
      UAVRECON_CHECK(setpoint.position_m.allFinite() && setpoint.velocity_m_s.allFinite() &&
                     setpoint.acceleration_m_s2.allFinite() && std::isfinite(setpoint.yaw_rad) &&
                     std::isfinite(setpoint.pitch_rad));
    }
  }
  return 0;
}
