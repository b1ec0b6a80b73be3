#include "sim/planner/external_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>

#include "sim/planner/coverage_planner.h"
#include "sim/spec/defaults.h"

namespace uavrecon::planner {
namespace {

namespace v1 = ::uavrecon::v1;
using ::testing::HasSubstr;

// A scripted planner process: `answer` decides each answer from the observation.
class FakeLink : public ExternalPlannerLink {
 public:
  absl::StatusOr<std::string> Open(const v1::PlannerSession& session) override {
    session_ = session;
    if (!open_status.ok()) return open_status;
    return std::string("fake");
  }
  absl::StatusOr<v1::PlannerAnswer> Exchange(const v1::PlannerObservation& observation) override {
    observations.push_back(observation);
    if (!exchange_status.ok()) return exchange_status;
    v1::PlannerAnswer answer = respond ? respond(observation) : v1::PlannerAnswer();
    if (!answer.has_tour() && !answer.has_helix() && !answer.has_done() &&
        !answer.has_return_to_start() && !leave_action_unset) {
      answer.mutable_keep_going();
    }
    if (!keep_tick) answer.set_tick(observation.tick());
    return answer;
  }

  std::function<v1::PlannerAnswer(const v1::PlannerObservation&)> respond;
  absl::Status open_status = absl::OkStatus();
  absl::Status exchange_status = absl::OkStatus();
  bool keep_tick = false;           // leave the tick the responder set
  bool leave_action_unset = false;  // send an answer with no action
  std::vector<v1::PlannerObservation> observations;
  v1::PlannerSession session_;
};

// Every outcome the planner reported, in order, and those refused.
std::vector<v1::PlannerViewOutcome> Outcomes(const FakeLink& link) {
  std::vector<v1::PlannerViewOutcome> outcomes;
  for (const auto& o : link.observations)
    outcomes.insert(outcomes.end(), o.view_outcomes().begin(), o.view_outcomes().end());
  return outcomes;
}

std::vector<v1::PlannerViewOutcome> Refused(const FakeLink& link) {
  std::vector<v1::PlannerViewOutcome> refused;
  for (const auto& outcome : Outcomes(link)) {
    if (outcome.kind() == v1::PlannerViewOutcome::REFUSED) refused.push_back(outcome);
  }
  return refused;
}

v1::PlannerSpec Spec() {
  v1::PlannerSpec spec = spec::DefaultMissionSpec().planner();
  spec.set_strategy(v1::EXTERNAL);
  return spec;
}

const Eigen::Vector3d kStart(6.0, 0.0, 0.0);

std::unique_ptr<ExternalPlanner> Make(FakeLink* link, const v1::PlannerSpec& spec = Spec()) {
  ExternalSessionInfo session{"missions/test", 7, spec::DefaultMissionSpec().camera(), 0.4};
  auto planner = ExternalPlanner::Create(spec, kStart, M_PI, 0.0, session, link);
  EXPECT_TRUE(planner.ok()) << planner.status();
  return planner.ok() ? *std::move(planner) : nullptr;
}

// Flies the planner with the vehicle exactly on its setpoint, one Update per second.
void Fly(Planner& planner, double until_s, std::span<const MapPoint> map = {}) {
  for (double t = 1.0; t <= until_s && !planner.done(); t += 1.0) {
    planner.Update({t, map, planner.SetpointAt(t).position_m, nullptr, v1::OK});
  }
}

v1::PlannerAnswer Helix(double rotations, double height_m, double pitch_deg) {
  v1::PlannerAnswer answer;
  answer.mutable_helix()->set_rotations(rotations);
  answer.mutable_helix()->set_height_m(height_m);
  answer.mutable_helix()->set_pitch_deg(pitch_deg);
  return answer;
}

v1::PlannerView View(double x, double y, double z, double yaw_deg, double dwell_s = 0.0) {
  v1::PlannerView view;
  view.mutable_position_m()->set_x(x);
  view.mutable_position_m()->set_y(y);
  view.mutable_position_m()->set_z(z);
  view.set_yaw_deg(yaw_deg);
  view.set_dwell_s(dwell_s);
  return view;
}

TEST(ExternalPlannerTest, TheSessionTellsThePlannerSpecCameraAndStartButNotTheObject) {
  FakeLink link;
  auto planner = Make(&link);
  Fly(*planner, 1.0);
  EXPECT_EQ(link.session_.mission(), "missions/test");
  EXPECT_EQ(link.session_.seed(), 7u);
  EXPECT_EQ(link.session_.planner().strategy(), v1::EXTERNAL);
  EXPECT_EQ(link.session_.camera().width_px(), spec::DefaultMissionSpec().camera().width_px());
  EXPECT_DOUBLE_EQ(link.session_.start().position_m().x(), 6.0);
  EXPECT_EQ(planner->planner_name(), "fake");
}

// The strongest check of the protocol's timing: a helix asked for in WAIT flies exactly the
// built-in HELIX, setpoint for setpoint, and ends at the same tick.
TEST(ExternalPlannerTest, AHelixAnsweredInWaitIsTheBuiltInHelix) {
  v1::PlannerSpec helix_spec = Spec();
  helix_spec.set_strategy(v1::HELIX);
  helix_spec.set_baseline_helix_rotations(1.0);
  auto built_in = CoveragePlanner::Create(helix_spec, kStart, M_PI, 0.0, {});
  ASSERT_TRUE(built_in.ok());
  FakeLink link;
  bool flown = false;
  link.respond = [&flown](const v1::PlannerObservation& o) {
    if (o.phase() != v1::WAIT) return v1::PlannerAnswer();
    if (!flown) {
      flown = true;
      return Helix(1.0, Spec().helix_height_m(), Spec().helix_pitch_deg());
    }
    v1::PlannerAnswer done;
    done.mutable_done()->set_reason("flown");
    return done;
  };
  auto external = Make(&link);
  std::vector<v1::FlightPhase> phases_a, phases_b;
  for (double t = 1.0; t < 200.0 && !((*built_in)->done() && external->done()); t += 1.0) {
    (*built_in)->Update({t, {}, (*built_in)->SetpointAt(t).position_m, nullptr});
    external->Update({t, {}, external->SetpointAt(t).position_m, nullptr});
    phases_a.push_back((*built_in)->phase());
    phases_b.push_back(external->phase());
    for (double s = t - 1.0; s < t; s += 0.01) {
      const geometry::PoseSetpoint a = (*built_in)->SetpointAt(s), b = external->SetpointAt(s);
      ASSERT_EQ(a.position_m, b.position_m) << "at " << s << " s";
      ASSERT_EQ(a.velocity_m_s, b.velocity_m_s) << "at " << s << " s";
      ASSERT_EQ(a.yaw_rad, b.yaw_rad) << "at " << s << " s";
      ASSERT_EQ(a.pitch_rad, b.pitch_rad) << "at " << s << " s";
    }
  }
  EXPECT_EQ(phases_a, phases_b);
  EXPECT_TRUE(external->done());
  EXPECT_EQ(external->termination_reason(), v1::PLANNER_DONE);
  EXPECT_EQ(external->done_reason(), "flown");
}

TEST(ExternalPlannerTest, ATourIsFlownAndEachViewReportedReachedOnce) {
  FakeLink link;
  bool sent = false;
  link.respond = [&sent](const v1::PlannerObservation& o) {
    v1::PlannerAnswer answer;
    if (o.phase() == v1::WAIT && !sent) {
      sent = true;
      *answer.mutable_tour()->add_views() = View(0.0, 4.0, 1.5, -90.0, 3.0);
      *answer.mutable_tour()->add_views() = View(-4.0, 0.0, 2.0, 0.0);
    } else if (o.phase() == v1::WAIT) {
      answer.mutable_done();
    }
    return answer;
  };
  auto planner = Make(&link);
  std::optional<v1::NbvPlan> plan;
  for (double t = 1.0; t < 300.0 && !planner->done(); t += 1.0) {
    planner->Update({t, {}, planner->SetpointAt(t).position_m, nullptr});
    if (auto p = planner->TakeNewPlan()) plan = p;
  }
  ASSERT_TRUE(planner->done());
  ASSERT_TRUE(plan.has_value());
  ASSERT_EQ(plan->views_size(), 2);
  EXPECT_DOUBLE_EQ(plan->views(0).position_m().y(), 4.0);
  const std::vector<v1::PlannerViewOutcome> outcomes = Outcomes(link);
  ASSERT_EQ(outcomes.size(), 2u);
  for (const auto& outcome : outcomes) EXPECT_EQ(outcome.kind(), v1::PlannerViewOutcome::REACHED);
  const geometry::PoseSetpoint end = planner->SetpointAt(1000.0);
  EXPECT_NEAR(end.position_m.x(), -4.0, 1e-9);
  EXPECT_NEAR(end.position_m.z(), 2.0, 1e-9);
}

TEST(ExternalPlannerTest, RefusedViewsAreReportedWithTheRuleAndTheRestFlown) {
  FakeLink link;
  bool sent = false;
  link.respond = [&sent](const v1::PlannerObservation& o) {
    v1::PlannerAnswer answer;
    if (o.phase() == v1::WAIT && !sent) {
      sent = true;
      *answer.mutable_tour()->add_views() = View(0.0, 0.0, 1.0, 0.0);  // through the mapped object
      *answer.mutable_tour()->add_views() = View(4.0, 0.0, 25.0, 180.0);  // above the envelope
      *answer.mutable_tour()->add_views() = View(0.0, 4.0, 1.0, -90.0, 500.0);  // dwells too long
      *answer.mutable_tour()->add_views() = View(0.0, 4.0, 1.0, -90.0);         // fine
    }
    return answer;
  };
  auto planner = Make(&link);
  std::vector<MapPoint> object;  // a post of points at the axis
  for (int i = 0; i < 20; ++i)
    object.push_back({Eigen::Vector3f(0.0f, 0.0f, 0.1f * i + 0.1f), 3});  // confirmed
  Fly(*planner, 40.0, object);
  const std::vector<v1::PlannerViewOutcome> refused = Refused(link);
  ASSERT_EQ(refused.size(), 3u);
  EXPECT_EQ(refused[0].index(), 0);
  EXPECT_THAT(refused[0].reason(), HasSubstr("planner.external.min_standoff_m"));
  EXPECT_EQ(refused[1].index(), 1);
  EXPECT_THAT(refused[1].reason(), HasSubstr("max_z_m"));
  EXPECT_EQ(refused[2].index(), 2);
  EXPECT_THAT(refused[2].reason(), HasSubstr("max_dwell_s"));
  EXPECT_NEAR(planner->SetpointAt(1000.0).position_m.y(), 4.0, 1e-9);
}

TEST(ExternalPlannerTest, ViewsBeyondTheLimitAreRefusedInOneOutcome) {
  v1::PlannerSpec spec = Spec();
  spec.mutable_external()->set_max_views_per_answer(2);
  FakeLink link;
  bool sent = false;
  link.respond = [&sent](const v1::PlannerObservation& o) {
    v1::PlannerAnswer answer;
    if (o.phase() == v1::WAIT && !sent) {
      sent = true;
      for (int i = 0; i < 1000; ++i)
        *answer.mutable_tour()->add_views() = View(4.0, 0.0, 1.0 + 0.001 * i, 180.0);
    }
    return answer;
  };
  auto planner = Make(&link, spec);
  Fly(*planner, 30.0);
  const std::vector<v1::PlannerViewOutcome> refused = Refused(link);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].index(), 2);
  EXPECT_THAT(refused[0].reason(),
              HasSubstr("views 2 to 999 are beyond planner.external.max_views_per_answer 2"));
  EXPECT_NEAR(planner->SetpointAt(1000.0).position_m.z(), 1.001, 1e-9);
}

TEST(ExternalPlannerTest, AHelixOffThePolarCylinderIsRefused) {
  FakeLink link;
  int step = 0;
  link.respond = [&step](const v1::PlannerObservation& o) {
    v1::PlannerAnswer answer;
    if (o.phase() != v1::WAIT) return answer;
    if (step++ == 0) {
      *answer.mutable_tour()->add_views() = View(3.0, 0.0, 1.0, 180.0);  // inside the cylinder
    } else {
      answer = Helix(1.0, 1.0, 0.0);
    }
    return answer;
  };
  auto planner = Make(&link);
  Fly(*planner, 60.0);
  const std::vector<v1::PlannerViewOutcome> refused = Refused(link);
  ASSERT_FALSE(refused.empty());
  for (const auto& outcome : refused) {
    EXPECT_EQ(outcome.index(), -1);
    EXPECT_THAT(outcome.reason(), HasSubstr("not on the polar cylinder"));
  }
}

TEST(ExternalPlannerTest, TheMapIsSentEveryKthPointWithinTheLimit) {
  v1::PlannerSpec spec = Spec();
  spec.mutable_external()->set_max_map_points(100);
  FakeLink link;
  auto planner = Make(&link, spec);
  std::vector<MapPoint> map(250, MapPoint{Eigen::Vector3f(1.0f, 2.0f, 3.0f), 4});
  planner->Update({1.0, map, kStart, nullptr, v1::LOST});
  ASSERT_EQ(link.observations.size(), 1u);
  const v1::PlannerObservation& o = link.observations[0];
  EXPECT_EQ(o.map_points_total(), 250);
  EXPECT_EQ(o.map_stride(), 3);
  EXPECT_EQ(o.map_xyz_m_size(), 3 * 84);
  EXPECT_EQ(o.map_observations_size(), 84);
  EXPECT_EQ(o.map_observations(0), 4);
  EXPECT_EQ(o.tracking(), v1::LOST);
  EXPECT_EQ(o.tick(), 1);
  EXPECT_EQ(o.phase(), v1::TAKEOFF);
}

TEST(ExternalPlannerTest, LinkFailuresEndThePlannerWithPlannerFailedAndSayWhy) {
  {
    FakeLink link;
    link.open_status = absl::DeadlineExceededError("no planner attached within 60 s");
    auto planner = Make(&link);
    Fly(*planner, 1.0);
    EXPECT_TRUE(planner->done());
    EXPECT_EQ(planner->termination_reason(), v1::PLANNER_FAILED);
    EXPECT_THAT(planner->failure(), HasSubstr("did not attach: no planner attached within 60 s"));
  }
  {
    FakeLink link;
    link.exchange_status = absl::UnavailableError("the planner disconnected");
    auto planner = Make(&link);
    Fly(*planner, 1.0);
    EXPECT_EQ(planner->termination_reason(), v1::PLANNER_FAILED);
    EXPECT_THAT(planner->failure(), HasSubstr("tick 1"));
    EXPECT_THAT(planner->failure(), HasSubstr("the planner disconnected"));
  }
  {
    FakeLink link;
    link.keep_tick = true;
    link.respond = [](const v1::PlannerObservation&) {
      v1::PlannerAnswer answer;
      answer.set_tick(42);
      return answer;
    };
    auto planner = Make(&link);
    Fly(*planner, 1.0);
    EXPECT_EQ(planner->termination_reason(), v1::PLANNER_FAILED);
    EXPECT_THAT(planner->failure(), HasSubstr("answered tick 42 to the observation of tick 1"));
  }
  {
    FakeLink link;
    link.leave_action_unset = true;
    auto planner = Make(&link);
    Fly(*planner, 1.0);
    EXPECT_EQ(planner->termination_reason(), v1::PLANNER_FAILED);
    EXPECT_THAT(planner->failure(), HasSubstr("sets no action"));
  }
}

TEST(ExternalPlannerTest, ACancelledLinkHoldsThePlanForTheMissionToEnd) {
  FakeLink link;
  link.exchange_status = absl::CancelledError("cancelled while waiting for answer");
  auto planner = Make(&link);
  Fly(*planner, 3.0);
  EXPECT_FALSE(planner->done());
  EXPECT_EQ(planner->failure(), "");
}

TEST(ExternalPlannerTest, CreateRefusesOtherStrategiesAndAMissingLink) {
  v1::PlannerSpec helix = Spec();
  helix.set_strategy(v1::HELIX);
  FakeLink link;
  EXPECT_THAT(
      std::string(ExternalPlanner::Create(helix, kStart, 0.0, 0.0, {}, &link).status().message()),
      HasSubstr("must be EXTERNAL, got HELIX"));
  EXPECT_FALSE(ExternalPlanner::Create(Spec(), kStart, 0.0, 0.0, {}, nullptr).ok());
  EXPECT_THAT(std::string(CreatePlanner(Spec(), kStart, 0.0).status().message()),
              HasSubstr("needs a planner link"));
}

}  // namespace
}  // namespace uavrecon::planner
