// Issue 19: COVERAGE_NBV on the reference cylinder (the default spec, 640 x 480), the whole
// mission: it plans on the dense model's occupancy map, ends by itself when no view would see
// enough unobserved surface, and leaves a complete dense model without a collision, on a
// shorter path than the 10-rotation helix (251 m). The 5-seed comparison with the helix is in
// docs/experiments.md ("Issue 19").
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
#include "sim/spec/defaults.h"

namespace uavrecon::mission {
namespace {
namespace v1 = ::uavrecon::v1;

TEST(CoverageMissionTest, TheReferenceCylinderIsCoveredAndTheMissionEndsByItself) {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_planner()->set_strategy(v1::COVERAGE_NBV);
  spec.mutable_dense()->set_metrics_period_s(10.0);
  auto result = RunMission(spec, {}, nullptr, nullptr);
  ASSERT_TRUE(result.ok()) << result.status();
  const v1::MissionSummary& s = result->summary;
  std::printf("coverage: %s after %.0f s, path %.1f m, %d views in %zu rounds, dense recall %.4f precision %.4f\n",
              v1::TerminationReason_Name(s.termination_reason()).c_str(), s.sim_time_s(), s.path_length_m(),
              s.nbv_count(), result->nbv_plans.size(), s.dense_recall(), s.dense_precision());
  EXPECT_EQ(result->state, v1::Mission::SUCCEEDED) << result->error;
  EXPECT_EQ(s.termination_reason(), v1::COVERAGE_COMPLETE);
  EXPECT_EQ(s.collisions_size(), 0);
  EXPECT_GE(result->nbv_plans.size(), 1u);
  EXPECT_GE(s.dense_recall(), 0.98);
  EXPECT_GE(s.dense_precision(), 0.95);
  EXPECT_LT(s.path_length_m(), 251.0);
  EXPECT_GT(s.time_to_dense_recall_95_s(), 0.0);
  EXPECT_LT(s.time_to_dense_recall_95_s(), s.sim_time_s());
}

}  // namespace
}  // namespace uavrecon::mission
