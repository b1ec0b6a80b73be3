#include "sim/planner/known_model_planner.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/geometry/pose.h"
#include "sim/spec/defaults.h"
#include "tests/sim/planner/view_helpers.h"

namespace uavrecon::planner {
namespace {
namespace v1 = ::uavrecon::v1;

v1::PlannerSpec Spec() {
  v1::PlannerSpec spec = spec::DefaultMissionSpec().planner();
  spec.set_strategy(v1::KNOWN_MODEL_COVERAGE);
  return spec;
}

using test_views::ViewOn;

// Three wall views and one from the ring above a 4.5 m top.
KnownModelTour Tour() {
  KnownModelTour tour;
  tour.polar_radius_m = 4.0;
  tour.ring_radius_m = 1.75;
  tour.ring_z_m = 5.5;
  tour.views = {ViewOn(4.0, 0.5, 1.0, 0.0, false), ViewOn(4.0, 2.0, 2.5, 0.2, false),
                ViewOn(1.75, 2.0, 5.5, 0.436, true), ViewOn(4.0, 3.5, 3.5, 0.2, false)};
  tour.new_samples = {400, 300, 200, 100};
  tour.new_sample_centroids_m.assign(4, Eigen::Vector3d(0.5, 0.0, 2.0));
  tour.planned_coverage = 0.99;
  return tour;
}

const Eigen::Vector3d kStart_m(4.0, 0.0, 0.0);

TEST(KnownModelPlannerTest, FliesTheWholeTourThenReturnsAndEnds) {
  auto planner = KnownModelPlanner::Create(Spec(), kStart_m, std::numbers::pi, 0.0, Tour());
  ASSERT_TRUE(planner.ok()) << planner.status();
  KnownModelPlanner& p = **planner;
  EXPECT_EQ(p.phase(), v1::TAKEOFF);
  EXPECT_FALSE(p.TakeNewPlan().has_value());
  ASSERT_EQ(p.arrival_s().size(), 4u);
  bool saw_plan = false;
  Eigen::Vector3d previous_m = p.SetpointAt(0.0).position_m;
  for (double t_s = 0.0; t_s < 600.0 && !p.done(); t_s += 0.02) {
    const geometry::PoseSetpoint setpoint = p.SetpointAt(t_s);
    EXPECT_LT((setpoint.position_m - previous_m).norm(), 0.05) << "a jump at " << t_s << " s";
    previous_m = setpoint.position_m;
    if (std::fmod(t_s + 1e-9, 0.5) < 0.02) {
      p.Update({t_s, {}, setpoint.position_m, nullptr});
      if (auto plan = p.TakeNewPlan()) {
        saw_plan = true;
        EXPECT_EQ(p.phase(), v1::INSPECTION);
        ASSERT_EQ(plan->views_size(), 4);
        EXPECT_EQ(plan->views(2).voxel_points(), 200);
        EXPECT_NEAR(plan->views(2).position_m().z(), 5.5, 1e-9);
        EXPECT_EQ(p.pending_nbvs(), 4);
      }
    }
    // Each view is passed at its planned time, within the corner the blends cut (views are
    // flown through, not stopped at, as COVERAGE_NBV's are).
    for (size_t k = 0; k < p.arrival_s().size(); ++k) {
      if (std::abs(t_s - p.arrival_s()[k]) < 0.01) {
        EXPECT_LT((setpoint.position_m - Tour().views[k].view.position_m).norm(), 0.25) << "view " << k;
        EXPECT_NEAR(setpoint.pitch_rad, Tour().views[k].view.pitch_rad, 0.02) << "view " << k;
      }
    }
  }
  EXPECT_TRUE(saw_plan);
  EXPECT_TRUE(p.done());
  EXPECT_EQ(p.termination_reason(), v1::PLANNER_DONE);
  EXPECT_EQ(p.pending_nbvs(), 0);
  EXPECT_LT((p.SetpointAt(1e4).position_m - kStart_m).norm(), 1e-6);  // back at the start
}

TEST(KnownModelPlannerTest, TheTimeLimitStopsTheTourOnTheCylinder) {
  v1::PlannerSpec spec = Spec();
  spec.mutable_termination()->set_max_mission_time_s(20.0);
  auto planner = KnownModelPlanner::Create(spec, kStart_m, std::numbers::pi, 0.0, Tour());
  ASSERT_TRUE(planner.ok());
  KnownModelPlanner& p = **planner;
  for (double t_s = 0.0; t_s < 600.0 && !p.done(); t_s += 0.5) p.Update({t_s, {}, p.SetpointAt(t_s).position_m, nullptr});
  EXPECT_TRUE(p.done());
  EXPECT_EQ(p.termination_reason(), v1::MAX_SIM_TIME);
}

TEST(KnownModelPlannerTest, RefusesBadToursAndOtherStrategies) {
  v1::PlannerSpec helix = Spec();
  helix.set_strategy(v1::HELIX);
  EXPECT_EQ(KnownModelPlanner::Create(helix, kStart_m, 0.0, 0.0, Tour()).status().code(),
            absl::StatusCode::kInvalidArgument);
  KnownModelTour empty = Tour();
  empty.views.clear();
  empty.new_samples.clear();
  empty.new_sample_centroids_m.clear();
  EXPECT_EQ(KnownModelPlanner::Create(Spec(), kStart_m, 0.0, 0.0, empty).status().code(),
            absl::StatusCode::kInvalidArgument);
  KnownModelTour off = Tour();
  off.views[1].view.position_m *= 0.9;  // inside the polar cylinder
  auto refused = KnownModelPlanner::Create(Spec(), kStart_m, 0.0, 0.0, off);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(refused.status().message().find("view 1"), std::string::npos) << refused.status();
  KnownModelTour gains = Tour();
  gains.new_samples.pop_back();
  EXPECT_EQ(KnownModelPlanner::Create(Spec(), kStart_m, 0.0, 0.0, gains).status().code(),
            absl::StatusCode::kInvalidArgument);
  // Through CreatePlanner the tour is required.
  auto missing = CreatePlanner(Spec(), kStart_m, 0.0, 0.0, {}, nullptr);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kInvalidArgument);
  const KnownModelTour tour = Tour();
  EXPECT_TRUE(CreatePlanner(Spec(), kStart_m, 0.0, 0.0, {}, &tour).ok());
}

}  // namespace
}  // namespace uavrecon::planner
