// Stereo matching against the renderer's true depth.
#include "sim/slam/stereo_matcher.h"

#include <algorithm>
#include <cmath>

#include "gtest/gtest.h"
#include "sim/spec/defaults.h"
#include "tests/sim/slam/sequence.h"

namespace uavrecon::slam {
namespace {

TEST(StereoMatcherTest, DisparityMatchesTrueDepth) {
  testing::Rig rig;
  ASSERT_NO_FATAL_FAILURE(testing::MakeRig(spec::DefaultMissionSpec(), &rig));
  const auto poses = testing::HelixBodyPoses({.frames = 1, .z_start_m = 1.5});
  camera::StereoFrame frame;
  rig.renderer->RenderStereo(poses[0], 0, 0, true, &frame);
  const OrbExtractor extractor(OrbExtractorOptions{});
  const OrbFeatures left = extractor.Extract(frame.left);
  const OrbFeatures right = extractor.Extract(frame.right);
  const StereoMatches m = MatchStereo(left, right, extractor.scales(), rig.camera);

  std::vector<double> disparity_errors;
  double level_sum[8] = {0}, level_signed[8] = {0};
  int level_n[8] = {0};
  int wrong = 0;
  for (size_t i = 0; i < left.keypoints.size(); ++i) {
    if (m.depth_m[i] <= 0) continue;
    const auto& k = left.keypoints[i];
    const int x = static_cast<int>(std::lround(k.pt.x)), y = static_cast<int>(std::lround(k.pt.y));
    // True disparity from the depth at the nearest pixel; skip depth discontinuities.
    float lo = 1e9f, hi = 0;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const float z = frame.left_depth_m.at<float>(std::clamp(y + dy, 0, 479), std::clamp(x + dx, 0, 639));
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
    }
    if (!std::isfinite(hi) || hi > 1.05f * lo) continue;
    const double true_disparity = rig.camera.bf() / frame.left_depth_m.at<float>(y, x);
    const double error = std::abs((k.pt.x - m.u_right[i]) - true_disparity);
    if (error > 1.0) ++wrong;
    if (k.octave == 0) disparity_errors.push_back(error);
    level_sum[k.octave] += error;
    level_signed[k.octave] += (k.pt.x - m.u_right[i]) - true_disparity;
    level_n[k.octave] += 1;
  }
  for (int l = 0; l < 8; ++l) {
    std::printf("level %d: n %d mean abs %.3f mean signed %.3f px\n", l, level_n[l],
                level_sum[l] / std::max(1, level_n[l]), level_signed[l] / std::max(1, level_n[l]));
  }
  EXPECT_GT(m.num_matched, 400);
  ASSERT_GT(disparity_errors.size(), 100u);
  std::sort(disparity_errors.begin(), disparity_errors.end());
  const double median = disparity_errors[disparity_errors.size() / 2];
  const double p90 = disparity_errors[disparity_errors.size() * 9 / 10];
  EXPECT_LT(median, 0.15);
  EXPECT_LT(p90, 0.5);
  EXPECT_LT(static_cast<double>(wrong) / m.num_matched, 0.03);
  RecordProperty("median_disparity_error_px", std::to_string(median));
  std::printf("stereo: matched %d, level-0 median disparity error %.3f px, p90 %.3f, wrong %d\n",
              m.num_matched, median, p90, wrong);
}

}  // namespace
}  // namespace uavrecon::slam
