// The SLAM pipeline on rendered sequences, asserted against ground truth.
#include "sim/slam/stereo_slam.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "tests/sim/slam/sequence.h"

namespace uavrecon::slam {
namespace {

using testing::HelixBodyPoses;
using testing::HelixOptions;
using testing::MakeRig;
using testing::RunResult;
using testing::RunSequence;

// The reference helix runs once per test binary and serves several tests (memory only).
const RunResult& ReferenceHelix(const testing::Rig** rig_out = nullptr) {
  static const testing::Rig* rig = new testing::Rig(MakeRig(spec::DefaultMissionSpec()));
  static const RunResult* run = [] {
    HelixOptions o;
    auto* r = new RunResult(RunSequence(*rig, HelixBodyPoses(o), o.rate_hz));
    return r;
  }();
  if (rig_out) *rig_out = rig;
  return *run;
}

TEST(StereoSlamTest, ReferenceHelixAteBelowTwoCentimetres) {
  const RunResult& run = ReferenceHelix();
  ASSERT_EQ(run.frames.size(), 314u);
  int lost = 0;
  double worst = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    if (!run.frames[i].pose_valid()) {
      ++lost;
      continue;
    }
    worst = std::max(worst, (run.frames[i].T_world_camera.translation() -
                             run.true_T_world_camera[i].translation()).norm());
  }
  const double rmse = testing::PositionRmse_m(run);
  std::printf("helix: ATE RMSE %.4f m, worst %.4f m, lost %d, keyframes %zu, points %zu\n", rmse,
              worst, lost, run.keyframes.size(), run.map_points.size());
  EXPECT_EQ(lost, 0);
  EXPECT_LE(rmse, 0.02);
  RecordProperty("ate_rmse_m", std::to_string(rmse));
}

}  // namespace
}  // namespace uavrecon::slam
