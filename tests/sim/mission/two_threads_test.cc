// With two threads the dense model is fused on a lane of its own (mission_loop.h, JobLane), and
// every reader drains it first: COVERAGE_NBV's occupancy map at each planner tick, and the dense
// planner map (planner.map_source DENSE). Each gives the one-thread bytes. (The default
// strategy's case is MissionRunnerTest.TwoThreadsGiveTheSameBytesAsOne.)
#include <gtest/gtest.h>

#include "sim/mission/mission_runner.h"
#include "tests/sim/mission/expect_same_results.h"
#include "tests/sim/mission/short_mission.h"

namespace uavrecon::mission {
namespace {

namespace v1 = uavrecon::v1;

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
  ExpectSameResultFiles(*serial, *pipelined);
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
