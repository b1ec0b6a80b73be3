// With two threads the dense model is fused on a lane of its own (mission_loop.h, JobLane), and
// every reader drains it first: COVERAGE_NBV's occupancy map at each planner tick, and the dense
// planner map (planner.map_source DENSE). Each gives the one-thread bytes. (The default
// strategy's case is MissionRunnerTest.TwoThreadsGiveTheSameBytesAsOne.)
#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
#include "sim/mission/result_files.h"
#include "sim/spec/defaults.h"

namespace uavrecon::mission {
namespace {

namespace v1 = uavrecon::v1;

// The short mission of mission_runner_test.cc: 320x240, a 1.5 m helix, under a minute.
v1::MissionSpec ShortMission() {
  v1::MissionSpec spec = spec::DefaultMissionSpec();
  spec.mutable_camera()->set_width_px(320);
  spec.mutable_camera()->set_height_px(240);
  auto* planner = spec.mutable_planner();
  planner->set_helix_height_m(1.5);
  planner->set_initial_helix_rotations(0.5);
  planner->mutable_termination()->set_max_mission_time_s(45.0);
  spec.mutable_limits()->set_max_sim_time_s(60.0);
  return spec;
}

void ExpectSameBytesWithOneAndTwoThreads(const v1::MissionSpec& spec) {
  RunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto serial = RunMission(spec, one, nullptr, nullptr);
  auto pipelined = RunMission(spec, two, nullptr, nullptr);
  ASSERT_TRUE(serial.ok()) << serial.status();
  ASSERT_TRUE(pipelined.ok()) << pipelined.status();
  ASSERT_GT(serial->summary.dense_keyframes(), 0);
  EXPECT_FALSE(serial->nbv_plans.empty());
  EXPECT_EQ(pipelined->summary.termination_reason(), serial->summary.termination_reason());
  EXPECT_EQ(TumBytes(pipelined->estimated_trajectory), TumBytes(serial->estimated_trajectory));
  EXPECT_EQ(TumBytes(pipelined->true_trajectory), TumBytes(serial->true_trajectory));
  EXPECT_EQ(MetricsCsvBytes(pipelined->metrics), MetricsCsvBytes(serial->metrics));
  EXPECT_EQ(NbvsCsvBytes(pipelined->nbv_plans), NbvsCsvBytes(serial->nbv_plans));
  EXPECT_EQ(PlyBytes(pipelined->cloud), PlyBytes(serial->cloud));
  EXPECT_EQ(DenseCloudPlyBytes(pipelined->dense_cloud), DenseCloudPlyBytes(serial->dense_cloud));
  EXPECT_EQ(MeshPlyBytes(pipelined->dense_mesh), MeshPlyBytes(serial->dense_mesh));
}

TEST(TwoThreadsTest, CoverageReadsTheOccupancyOfEveryKeyFrameFusedSoFar) {
  v1::MissionSpec spec = ShortMission();
  spec.mutable_planner()->set_strategy(v1::COVERAGE_NBV);
  ExpectSameBytesWithOneAndTwoThreads(spec);
}

TEST(TwoThreadsTest, TheDensePlannerMapHoldsEveryKeyFrameFusedSoFar) {
  v1::MissionSpec spec = ShortMission();
  spec.mutable_planner()->set_map_source(v1::DENSE);
  spec.mutable_planner()->set_dense_map_period_s(2.0);
  spec.mutable_dense()->set_metrics_period_s(10.0);  // the dense scores drain it too
  ExpectSameBytesWithOneAndTwoThreads(spec);
}

}  // namespace
}  // namespace uavrecon::mission
