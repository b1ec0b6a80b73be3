// Issue 24: the known-model baseline on the reference cylinder (the default spec, 640 x 480), the
// whole mission: its tour, planned from the true mesh before take-off, is flown with SLAM in
// the loop, the result is labelled as the planner's knowing the object, and the dense model is
// complete without a collision. The comparison over seeds and objects is in
// docs/experiments.md ("Issue 24").
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
#include "sim/spec/defaults.h"

namespace uavrecon::mission {
namespace {
namespace v1 = ::uavrecon::v1;

TEST(KnownModelMissionTest, TheTourPlannedFromTheMeshIsFlownAndLabelled) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(v1::KNOWN_MODEL_COVERAGE);
  spec.mutable_dense()->set_metrics_period_s(10.0);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  const v1::MissionSummary& s = result->summary;
  std::printf("known model: %s after %.0f s, path %.1f m, %d views, planned coverage %.4f, dense recall %.4f "
              "precision %.4f, 95%% at %.0f s\n",
              v1::TerminationReason_Name(s.termination_reason()).c_str(), s.sim_time_s(), s.path_length_m(),
              s.nbv_count(), s.planned_coverage(), s.dense_recall(), s.dense_precision(), s.time_to_dense_recall_95_s());
  EXPECT_EQ(result->state, v1::Mission::SUCCEEDED) << result->error;
  EXPECT_EQ(s.termination_reason(), v1::PLANNER_DONE);
  EXPECT_TRUE(s.planner_knew_object());
  EXPECT_GE(s.planned_coverage(), 0.99);
  EXPECT_EQ(s.collisions_size(), 0);
  ASSERT_EQ(result->nbv_plans.size(), 1u);  // one plan, made before take-off
  EXPECT_EQ(result->nbv_plans[0].views_size(), s.nbv_count());
  EXPECT_GE(s.dense_recall(), 0.98);
  EXPECT_GE(s.dense_precision(), 0.95);
  EXPECT_GT(s.time_to_dense_recall_95_s(), 0.0);
}

}  // namespace
}  // namespace uavrecon::mission
